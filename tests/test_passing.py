"""Two ships passing (Gourlay 2009): symmetries, limits, the paper's sample case and eq 21-27."""

import math

import numpy as np
import pytest

from solver.constants import knots_to_m_s
from solver.errors import InputError, PhysicsError
from solver.hull import SectionHull, library_hull, wigley_hull
from solver.passing import EncounterShip, encounter, f_bow, f_lcf, f_stern
from solver.passing.interaction import cross_force_moment
from solver.squat import Canal, DredgedChannel, Water, source_distribution

WIGLEY = wigley_hull(100.0, 10.0, 6.25, n_stations=51)
CONTAINERSHIP = library_hull("gourlay_containership")
BULK_CARRIER = library_hull("gourlay_bulk_carrier")


def _asymmetric(length=120.0):
    x = np.linspace(0.0, length, 41)
    xi = 2 * x / length - 1
    return SectionHull(x_m=x, area_m2=110 * (1 - xi ** 2) * (1 - 0.3 * xi),
                       beam_m=16 * (1 - xi ** 4), lpp_m=length, draft_m=7.5)


def test_identical_ships_head_on_have_identical_time_symmetric_histories():
    result = encounter(EncounterShip(WIGLEY, 4.0), EncounterShip(WIGLEY, 4.0), Water(10.0),
                       "head_on", 100.0)
    a, b = result.ships
    np.testing.assert_allclose(a.sinkage_lcf_m, b.sinkage_lcf_m, rtol=1e-12)
    np.testing.assert_allclose(a.trim_rad, b.trim_rad, rtol=1e-12, atol=1e-16)
    # fore-aft symmetric hulls: sinkage even and trim odd in time
    scale = np.ptp(a.sinkage_lcf_m)
    assert np.max(np.abs(a.sinkage_lcf_m - a.sinkage_lcf_m[::-1])) < 1e-9 * scale
    assert np.max(np.abs(a.trim_rad + a.trim_rad[::-1])) < 1e-9 * np.ptp(a.trim_rad)
    np.testing.assert_allclose(result.time_s, -result.time_s[::-1], atol=1e-9)


def test_swapping_the_roles_swaps_the_results():
    hull_a, hull_b = _asymmetric(), WIGLEY

    def pair(kind, first, second):
        return encounter(EncounterShip(*first), EncounterShip(*second), Water(11.0), kind,
                         150.0)

    one = pair("head_on", (hull_a, 4.5), (hull_b, 3.0))
    two = pair("head_on", (hull_b, 3.0), (hull_a, 4.5))
    np.testing.assert_allclose(one.ships[0].sinkage_lcf_m, two.ships[1].sinkage_lcf_m,
                               rtol=1e-12)
    np.testing.assert_allclose(one.ships[1].trim_rad, two.ships[0].trim_rad, rtol=1e-10,
                               atol=1e-15)
    over_1 = pair("overtaking", (hull_a, 4.5), (hull_b, 3.0))
    over_2 = pair("overtaking", (hull_b, 3.0), (hull_a, 4.5))
    np.testing.assert_allclose(over_1.ships[0].bow_sinkage_m, over_2.ships[1].bow_sinkage_m,
                               rtol=1e-12)


def test_far_apart_the_histories_return_to_the_steady_values():
    result = encounter(EncounterShip(CONTAINERSHIP, knots_to_m_s(15)),
                       EncounterShip(BULK_CARRIER, knots_to_m_s(10)), Water(15.0), "head_on",
                       300.0)
    for ship in result.ships:
        rise = ship.peak_sinkage_lcf.value - ship.steady.sinkage_lcf_m
        for end in (0, -1):
            assert abs(ship.sinkage_lcf_m[end] - ship.steady.sinkage_lcf_m) < 1e-3 * rise
    # and the interaction itself vanishes as the separation along track grows
    dists = [source_distribution(h, spacing=0.5) for h in (CONTAINERSHIP, BULK_CARRIER)]
    d = np.array([1e3, 1e4, 1e5])
    force, _ = cross_force_moment(dists[0], dists[1], 5.0, Water(15.0), -1, d, 0.0, 300.0)
    assert abs(force[2]) < 1e-3 * abs(force[0])


def test_cross_term_against_direct_double_sum():
    # The lag-collapse (one correlation + one kernel matrix) equals the plain double sum.
    hull_a, hull_b = _asymmetric(), WIGLEY
    da, db = (source_distribution(h, spacing=1.0) for h in (hull_a, hull_b))
    d = np.array([-150.0, -20.0, 35.0, 210.0])
    beta, dy = math.sqrt(1 - (4.0 / math.sqrt(9.80665 * 11.0)) ** 2), 90.0
    for sigma in (-1, 1):
        z, m = cross_force_moment(da, db, 4.0, Water(11.0), sigma, d, 0.0, dy)
        x_src = db.midships + sigma * (da.x[None, :, None] - da.midships - d[:, None, None])
        a = x_src - db.cell_mid[None, None, :]
        kernel = a / (a ** 2 + (beta * dy) ** 2)
        sums = np.einsum("tij,j->ti", kernel, db.d_area)
        scale = 1025.0 * 16.0 / (2 * math.pi * 11.0 * beta)
        np.testing.assert_allclose(z, -scale * sums @ (da.weights * da.beam), rtol=1e-10)
        np.testing.assert_allclose(m, scale * sums @ (da.weights * da.beam * da.lever),
                                   rtol=1e-10)


def test_cross_term_converges_with_stations():
    d = np.linspace(-300, 300, 31)
    results = []
    for spacing in (2.0, 1.0, 0.5):
        da, db = (source_distribution(h, spacing=spacing) for h in (_asymmetric(), WIGLEY))
        results.append(cross_force_moment(da, db, 4.0, Water(11.0), -1, d, 0.0, 60.0)[1])
    e1 = np.max(np.abs(results[0] - results[2]))
    e2 = np.max(np.abs(results[1] - results[2]))
    assert e2 < 0.4 * e1  # second order: about 1/3 against the finest
    assert e2 < 1e-3 * np.max(np.abs(results[2]))


def test_positions_converge():
    kwargs = dict(water=Water(15.0), kind="head_on", separation_m=200.0)
    coarse = encounter(EncounterShip(CONTAINERSHIP, 7.7), EncounterShip(BULK_CARRIER, 5.1),
                       n_positions=151, **kwargs)
    fine = encounter(EncounterShip(CONTAINERSHIP, 7.7), EncounterShip(BULK_CARRIER, 5.1),
                     n_positions=1201, **kwargs)
    for c, f in zip(coarse.ships, fine.ships, strict=True):
        assert c.peak_bow_sinkage.value == pytest.approx(f.peak_bow_sinkage.value, rel=2e-3)
        assert c.peak_trim_bow_down.value == pytest.approx(f.peak_trim_bow_down.value, rel=5e-3)
        assert c.peak_bow_sinkage.x_cc_m == pytest.approx(f.peak_bow_sinkage.x_cc_m, abs=2.0)


def test_paper_sample_case_shapes_and_dynamics_close_to_quasi_steady():
    # Gourlay 2009 s. 3: two containerships of Table 1, 15 kn each, h = 15 m, y_p = 200 m.
    speed = knots_to_m_s(15.0)
    quasi = encounter(EncounterShip(CONTAINERSHIP, speed), EncounterShip(CONTAINERSHIP, speed),
                      Water(15.0), "head_on", 200.0)
    dynamic = encounter(EncounterShip(CONTAINERSHIP, speed),
                        EncounterShip(CONTAINERSHIP, speed), Water(15.0), "head_on", 200.0,
                        dynamic=True)
    q, d = quasi.ships[0], dynamic.ships[0]
    x = quasi.x_cc_m
    # The paper's Fig. 3-5: sinkage first decreases (bows approaching), rises most with the
    # midships abeam; bow-down trim with the forward shoulders in line, stern-down after.
    approach = (x > 150) & (x < 400)
    assert np.min(q.sinkage_lcf_m[approach]) < q.steady.sinkage_lcf_m
    assert abs(q.peak_sinkage_lcf.x_cc_m) < 0.2 * 228.2
    assert 0 < q.peak_trim_bow_down.x_cc_m < 228.2
    assert -228.2 < q.peak_trim_stern_down.x_cc_m < 0
    assert q.peak_bow_sinkage.time_s < q.peak_stern_sinkage.time_s
    # Dynamic heave/pitch stay close: natural periods ~9 s against ~30 s of encounter.
    assert 6.0 < d.coefficients.heave_period_s < 12.0
    rise = q.peak_sinkage_lcf.value - q.steady.sinkage_lcf_m
    assert abs(d.peak_sinkage_lcf.value - q.peak_sinkage_lcf.value) < 0.15 * rise
    assert abs(d.peak_bow_sinkage.value - q.peak_bow_sinkage.value) < 0.15 * (
        q.peak_bow_sinkage.value - q.steady.bow_sinkage_m)


def test_dynamic_response_is_quasi_steady_for_slow_forcing():
    # Slow encounter (overtaking at a small speed difference): dynamic -> quasi-steady.
    result = encounter(EncounterShip(CONTAINERSHIP, 4.0), EncounterShip(CONTAINERSHIP, 3.0),
                       Water(15.0), "overtaking", 250.0, dynamic=True)
    ship = result.ships[0]
    rise = np.ptp(ship.quasi_steady_sinkage_lcf_m)
    assert np.max(np.abs(ship.sinkage_lcf_m - ship.quasi_steady_sinkage_lcf_m)) < 0.02 * rise


def test_overtaking_and_head_on_peaks_are_similar():
    # Gourlay 2009 s. 7: maximum trim and LCF sinkage similar for overtaking and head-on.
    u_fast, u_slow = knots_to_m_s(15), knots_to_m_s(10)
    head_on = encounter(EncounterShip(CONTAINERSHIP, u_fast), EncounterShip(BULK_CARRIER, u_slow),
                        Water(15.0), "head_on", 200.0)
    overtaking = encounter(EncounterShip(CONTAINERSHIP, u_fast),
                           EncounterShip(BULK_CARRIER, u_slow), Water(15.0), "overtaking", 200.0)
    for h, o in zip(head_on.ships, overtaking.ships, strict=True):
        rise_h = h.peak_sinkage_lcf.value - h.steady.sinkage_lcf_m
        rise_o = o.peak_sinkage_lcf.value - o.steady.sinkage_lcf_m
        assert rise_o == pytest.approx(rise_h, rel=0.35)
        assert o.steady.sinkage_lcf_m == h.steady.sinkage_lcf_m


@pytest.mark.parametrize("hull", [CONTAINERSHIP, BULK_CARRIER], ids=["container", "bulk"])
def test_dimensionless_collapse_of_section_8(hull):
    # f_LCF = eps / speed factor is independent of the passing speed and close to eq 24.
    base_speed = knots_to_m_s(10.0)
    length = hull.submerged_length_m
    water = Water(15.0)
    g_h = math.sqrt(9.80665 * 15.0)
    for eta_target in (0.5, 1.0, 2.0, 3.0):
        values = {"lcf": [], "bow": [], "stern": []}
        for knots in (5.0, 10.0, 15.0):
            speed = knots_to_m_s(knots)
            f_p, f_h = speed / g_h, base_speed / g_h
            separation = eta_target * length / math.sqrt(1 - f_p ** 2)
            result = encounter(EncounterShip(hull, base_speed), EncounterShip(hull, speed),
                               water, "head_on", separation)
            ship = result.ships[0]
            factor = (speed ** 2 * math.sqrt(1 - f_h ** 2)
                      / (base_speed ** 2 * math.sqrt(1 - f_p ** 2)))
            steady = ship.steady
            values["lcf"].append((ship.peak_sinkage_lcf.value / steady.sinkage_lcf_m - 1) / factor)
            values["bow"].append((ship.peak_bow_sinkage.value - steady.bow_sinkage_m)
                                 / steady.sinkage_lcf_m / factor)
            values["stern"].append((ship.peak_stern_sinkage.value - steady.stern_sinkage_m)
                                   / steady.sinkage_lcf_m / factor)
        for key, fit in (("lcf", f_lcf), ("bow", f_bow), ("stern", f_stern)):
            spread = np.ptp(values[key]) / np.mean(values[key])
            assert spread < 1e-4, (key, eta_target, values[key])  # independent of the speed
            # within 10 % of the paper's fitted curves (measured: -8 % ... +8 %)
            assert np.mean(values[key]) == pytest.approx(fit(eta_target), rel=0.10), key


def test_simplified_estimate_reported_for_identical_hulls_only():
    speed = knots_to_m_s(12)
    same = encounter(EncounterShip(CONTAINERSHIP, speed), EncounterShip(CONTAINERSHIP, speed),
                     Water(15.0), "head_on", 250.0)
    assert same.ships[0].simplified is not None
    est = same.ships[0].simplified
    assert est.max_sinkage_lcf_m == pytest.approx(same.ships[0].peak_sinkage_lcf.value,
                                                  rel=0.05)
    different = encounter(EncounterShip(CONTAINERSHIP, speed), EncounterShip(BULK_CARRIER, speed),
                          Water(15.0), "head_on", 250.0)
    assert different.ships[0].simplified is None


def test_moored_ship_feels_the_passing_ship_and_makes_no_field():
    result = encounter(EncounterShip(WIGLEY, 0.0), EncounterShip(WIGLEY, 4.0), Water(10.0),
                       "head_on", 60.0)
    moored, passing = result.ships
    assert moored.steady.sinkage_lcf_m == 0.0
    assert moored.peak_sinkage_lcf.value > 0.0
    assert moored.peak_trim_bow_down.value > 0 > moored.peak_trim_stern_down.value
    np.testing.assert_allclose(passing.sinkage_lcf_m, passing.steady.sinkage_lcf_m)


def test_channel_images_tend_to_open_water_and_raise_squat():
    open_water = encounter(EncounterShip(WIGLEY, 4.0), EncounterShip(WIGLEY, 3.0), Water(10.0),
                           "head_on", 100.0)
    wide = encounter(EncounterShip(WIGLEY, 4.0, track_offset_m=-50.0),
                     EncounterShip(WIGLEY, 3.0), Water(10.0, channel=Canal(1e5)), "head_on",
                     100.0)
    np.testing.assert_allclose(wide.ships[0].sinkage_lcf_m, open_water.ships[0].sinkage_lcf_m,
                               rtol=1e-3)
    canal = encounter(EncounterShip(WIGLEY, 4.0, track_offset_m=-50.0),
                      EncounterShip(WIGLEY, 3.0), Water(10.0, channel=Canal(300.0)), "head_on",
                      100.0)
    dredged = encounter(EncounterShip(WIGLEY, 4.0, track_offset_m=-50.0),
                        EncounterShip(WIGLEY, 3.0),
                        Water(10.0, channel=DredgedChannel(300.0, 6.0)), "head_on", 100.0)
    for c, d, o in zip(canal.ships, dredged.ships, open_water.ships, strict=True):
        assert c.peak_sinkage_lcf.value > d.peak_sinkage_lcf.value > o.peak_sinkage_lcf.value


def test_canal_cross_kernel_against_explicit_image_sum():
    from solver.passing.interaction import canal_far_field_kernel

    beta, width, ye, ys = 0.8, 120.0, -25.0, 30.0
    a = np.linspace(-400, 400, 81)
    n = np.arange(-4000, 4001)
    images = np.concatenate((ys + 2 * n * width, width - ys + 2 * n * width))
    explicit = np.sum(a[:, None] / (a[:, None] ** 2 + beta ** 2 * (ye - images) ** 2), axis=1)
    np.testing.assert_allclose(canal_far_field_kernel(beta, width, ye, ys)(a), explicit,
                               rtol=1e-3, atol=1e-9)


def test_overlapping_ships_and_bad_kinds_are_refused():
    with pytest.raises(PhysicsError) as info:
        encounter(EncounterShip(WIGLEY, 4.0), EncounterShip(WIGLEY, 4.0), Water(10.0),
                  "head_on", 9.0)
    assert info.value.field == "separation_m" and "overlap" in info.value.reason
    with pytest.raises(InputError) as info:
        encounter(EncounterShip(WIGLEY, 4.0), EncounterShip(WIGLEY, 4.0), Water(10.0),
                  "sideways", 100.0)
    assert info.value.field == "kind"
    with pytest.raises(PhysicsError) as info:
        encounter(EncounterShip(WIGLEY, 4.0), EncounterShip(WIGLEY, 4.0), Water(10.0),
                  "overtaking", 100.0)
    assert info.value.field == "other.speed_kn"
    with pytest.raises(PhysicsError) as info:
        encounter(EncounterShip(WIGLEY, 4.0), EncounterShip(WIGLEY, 9.5), Water(10.0),
                  "head_on", 100.0)
    assert info.value.field == "other.speed_kn" and "transcritical" in info.value.reason
    with pytest.raises(PhysicsError) as info:
        encounter(EncounterShip(WIGLEY, 4.0), EncounterShip(WIGLEY, 3.0),
                  Water(10.0, channel=Canal(100.0)), "head_on", 95.0)
    assert info.value.field == "other.track_offset_m"


def test_theory_warnings():
    result = encounter(EncounterShip(WIGLEY, 4.0), EncounterShip(WIGLEY.scaled(2.2), 3.0),
                       Water(16.0), "head_on", 40.0)
    text = " ".join(result.warnings)
    assert "far-field" in text and "lengths differ" in text


def test_the_peak_parabola_is_the_least_squares_one_through_three_points():
    """The closed-form parabola of the peak refinement against numpy's fit of the same three
    points (unequal spacing, as on the sinh position grid)."""
    from solver.passing.encounter import parabola_through

    rng = np.random.default_rng(7)
    for _ in range(200):
        u0, u2 = -rng.uniform(0.1, 50.0), rng.uniform(0.1, 50.0)
        ys = rng.normal(size=3)
        fitted = np.polyfit([u0, 0.0, u2], ys, 2)
        np.testing.assert_allclose(parabola_through(u0, u2, *ys), fitted, rtol=1e-9,
                                   atol=1e-12 * np.abs(ys).max())
