"""Hull forms generated from principal particulars (solver.hull.particulars).

Oracles:
- Gourlay's (2009) two sample ships (Tables 1 and 3): a containership (S-175 scaled by 1.268)
  and a bulk carrier (JSRI 1704B), each with its displacement, LCB, LCF and submerged extremities;
  their block coefficients are checked against the published S-175 value (ITTC 1987: 0.572).
- The Series 60 parents (Todd 1963, DTMB report 1712; the section-area ratios and design
  waterline half-breadths of the C_B 0.60 and 0.80 parents are tabulated below): the published
  LCB of the parents, and their own curves, against which the generated forms must look alike.
- Closed-form invariants: geometric similarity, fore-and-aft symmetry, convergence with the
  number of stations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver.errors import InputError
from solver.hull.particulars import (
    Particulars,
    hull_from_particulars,
    kerlen_midship_coefficient,
    series60_lcb_m,
    series60_lcf_m,
    series60_waterplane_coefficient,
)
from solver.hull.sections import SectionHull

# ----------------------------------------------------------------------------- sample ships
# Gourlay, "Sinkage and trim of two ships passing each other on parallel courses", Table 1.
CONTAINERSHIP = dict(lpp_m=221.9, forward_extremity_m=2.2, aft_extremity_m=4.1, beam_m=32.20,
                     draft_m=12.05, displacement_m3=49_210.0,
                     lcb_m=221.9 * (0.5 - 0.014), lcf_m=221.9 * (0.5 - 0.040))
CONTAINERSHIP_SUBMERGED_LENGTH_M = 228.2
# Table 3 (JSRI 1704B bulk carrier at full load).
BULK_CARRIER = dict(lpp_m=240.0, forward_extremity_m=6.2, aft_extremity_m=6.0, beam_m=36.92,
                    draft_m=13.36, displacement_m3=94_980.0,
                    lcb_m=240.0 * (0.5 + 0.026), lcf_m=240.0 * (0.5 - 0.003))
BULK_CARRIER_SUBMERGED_LENGTH_M = 252.2
S175_BLOCK_COEFFICIENT = 0.572  # ITTC (1987) S-175; Gourlay's ship is the S-175 x 1.268

# Series 60 parents (Todd 1963): station (0 = FP, 20 = AP), section area / midship area,
# design-waterline half-breadth / (B/2).  The C_B 0.80 parent's station-20 area reads 0.1 in
# the table, which its own offsets contradict (about 0.02, see the data README): 0.02 is used.
SERIES60_CB060 = [
    (0, 0, 0), (0.5, 0.042, 0.051), (1, 0.085, 0.102), (1.5, 0.135, 0.16), (2, 0.192, 0.228),
    (3, 0.323, 0.391), (4, 0.475, 0.562), (5, 0.63, 0.718), (6, 0.771, 0.841), (7, 0.88, 0.926),
    (8, 0.955, 0.979), (9, 0.99, 1), (10, 1, 1), (11, 0.996, 1), (12, 0.977, 1),
    (13, 0.938, 0.994), (14, 0.863, 0.975), (15, 0.75, 0.937), (16, 0.609, 0.857),
    (17, 0.445, 0.725), (18, 0.268, 0.536), (18.5, 0.187, 0.425), (19, 0.109, 0.308),
    (19.5, 0.04, 0.193), (20, 0.004, 0.082)]
SERIES60_CB080 = [
    (0, 0, 0), (0.5, 0.243, 0.28), (1, 0.458, 0.522), (1.5, 0.62, 0.7), (2, 0.746, 0.83),
    (3, 0.901, 0.964), (4, 0.975, 0.999), (5, 0.997, 1), (6, 1, 1), (7, 1, 1), (8, 1, 1),
    (9, 1, 1), (10, 1, 1), (11, 1, 1), (12, 0.999, 1), (13, 0.995, 1), (14, 0.974, 1),
    (15, 0.915, 0.988), (16, 0.806, 0.941), (17, 0.649, 0.851), (18, 0.449, 0.712),
    (18.5, 0.336, 0.617), (19, 0.212, 0.503), (19.5, 0.079, 0.353), (20, 0.02, 0.16)]
# The five parents: C_B, and LCB in % Lpp forward of midships as published by Todd (1963).
SERIES60_PUBLISHED_LCB = {0.60: -1.5, 0.65: -0.5, 0.70: 0.5, 0.75: 1.5, 0.80: 2.5}
# Their prismatic coefficient (from the section-area ratios), waterplane coefficient and LCF
# (% Lpp forward of midships), integrated from Todd's tables (shape-preserving cubic through the
# stations) -- the data behind the Series 60 estimates, computed independently of the module.
SERIES60_INTEGRATED = {  # C_B: (C_P, C_WP, LCF %)
    0.60: (0.613, 0.707, -3.82), 0.65: (0.661, 0.746, -2.68), 0.70: (0.710, 0.786, -1.60),
    0.75: (0.756, 0.829, -0.56), 0.80: (0.806, 0.874, 0.47)}


def _percent(x_m: float, lpp_m: float) -> float:
    return 100.0 * (x_m / lpp_m - 0.5)


def _assert_reproduces(hull: SectionHull, p: Particulars, *, cb=None, cm=None, cwp=None):
    """The hull's hydrostatics give every given particular: coefficients within 1 %, LCB and
    LCF within 0.5 % Lpp."""
    h = hull.hydrostatics
    lpp = p.lpp_m
    assert h.lpp_m == pytest.approx(lpp)
    assert h.beam_m == pytest.approx(p.beam_m, rel=1e-12)
    assert h.draft_m == pytest.approx(p.draft_m, rel=1e-12)
    if p.displacement_m3 is not None:
        assert h.displacement_m3 == pytest.approx(p.displacement_m3, rel=0.01)
    for value, got in ((cb or p.block_coefficient, h.block_coefficient),
                       (cm or p.midship_coefficient, h.midship_coefficient),
                       (cwp or p.waterplane_coefficient, h.waterplane_coefficient)):
        if value is not None:
            assert got == pytest.approx(value, rel=0.01)
    if p.lcb_m is not None:
        assert abs(h.lcb_m - p.lcb_m) <= 0.005 * lpp
    if p.lcf_m is not None:
        assert abs(h.lcf_m - p.lcf_m) <= 0.005 * lpp
    assert h.x_aft_m == pytest.approx(-p.aft_extremity_m, abs=1e-9)
    assert h.x_fwd_m == pytest.approx(lpp + p.forward_extremity_m, abs=1e-9)


def _curvature_sign_changes(x: np.ndarray, y: np.ndarray) -> int:
    """Sign changes of the second divided difference, ignoring values below 0.1 % of the largest
    (straight or parallel portions, where only round-off is left)."""
    slope = np.diff(y) / np.diff(x)
    second = np.diff(slope) / np.diff(0.5 * (x[1:] + x[:-1]))
    significant = second[np.abs(second) > 1e-3 * np.abs(second).max()]
    signs = np.sign(significant)
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


def _assert_realistic_curves(hull: SectionHull, p: Particulars):
    """Non-negative, smooth (few curvature reversals), closed where the hull closes, largest at
    midships, and no section fuller than its circumscribing rectangle away from the bulb."""
    area, beam, x = hull.area_m2, hull.beam_m, hull.x_m
    assert np.all(area >= 0.0) and np.all(beam >= 0.0)
    assert _curvature_sign_changes(x, area) <= 4
    assert _curvature_sign_changes(x, beam) <= 3
    assert area[-1] == 0.0 and beam[-1] == 0.0  # the bow (or the bulb's nose) closes
    assert np.all(beam[x >= p.lpp_m] == 0.0)  # no waterplane ahead of the FP
    if p.transom_area_fraction == 0.0:
        assert area[0] == 0.0 and beam[0] == 0.0
    else:
        midship_area = area.max()
        assert area[0] == pytest.approx(p.transom_area_fraction * midship_area, rel=1e-9)
        assert beam[0] > 0.0
    dense = np.linspace(hull.x_aft_m, hull.x_fwd_m, 4001)
    s, b = hull.area_at(dense), hull.beam_at(dense)
    mid = 0.5 * p.lpp_m
    assert hull.beam_at(mid) == pytest.approx(p.beam_m, rel=1e-12) == beam.max() >= b.max()
    assert hull.area_at(mid) == pytest.approx(area.max(), rel=1e-12)
    assert area.max() >= s.max()
    away_from_bulb = (b > 0.05 * p.beam_m) & (dense <= p.lpp_m - 5.0 * p.forward_extremity_m)
    section_coefficient = s[away_from_bulb] / (b[away_from_bulb] * p.draft_m)
    assert section_coefficient.max() <= 1.0 + 1e-9


# ----------------------------------------------------------------------------- Gourlay's ships
def test_gourlay_containership_is_reproduced():
    p = Particulars(**CONTAINERSHIP)
    hull = hull_from_particulars(p)
    _assert_reproduces(hull, p)
    _assert_realistic_curves(hull, p)
    h = hull.hydrostatics
    # the particulars themselves are the S-175's: C_B 0.572, length overall submerged 228.2 m
    assert h.block_coefficient == pytest.approx(S175_BLOCK_COEFFICIENT, abs=0.001)
    assert h.submerged_length_m == pytest.approx(CONTAINERSHIP_SUBMERGED_LENGTH_M, abs=0.05)
    assert _percent(h.lcb_m, p.lpp_m) == pytest.approx(-1.4, abs=0.01)
    assert _percent(h.lcf_m, p.lpp_m) == pytest.approx(-4.0, abs=0.01)
    assert "displacement 49210 m^3" in hull.description
    assert "C_M" in hull.description.split("Estimated:")[1]
    assert "C_WP" in hull.description.split("Estimated:")[1]


def test_gourlay_bulk_carrier_is_reproduced():
    p = Particulars(**BULK_CARRIER)
    hull = hull_from_particulars(p)
    _assert_reproduces(hull, p)
    _assert_realistic_curves(hull, p)
    h = hull.hydrostatics
    assert h.submerged_length_m == pytest.approx(BULK_CARRIER_SUBMERGED_LENGTH_M, abs=0.05)
    assert h.block_coefficient == pytest.approx(94_980.0 / (240.0 * 36.92 * 13.36), rel=1e-6)
    assert _percent(h.lcb_m, p.lpp_m) == pytest.approx(2.6, abs=0.01)
    assert _percent(h.lcf_m, p.lpp_m) == pytest.approx(-0.3, abs=0.01)
    # a full form: a parallel middle body, and a bulb with area at the FP but no waterline
    assert hull.area_at(p.lpp_m) > 0.05 * hull.area_m2.max()
    assert hull.beam_at(p.lpp_m) == 0.0
    assert "parallel middle body 0.0 m" not in hull.description


def test_s175_with_its_midship_and_waterplane_coefficients():
    # C_M 0.970 and C_WP 0.695 are the S-175 values quoted in the task brief (not verified
    # here); whatever their provenance the form must reproduce them with the Table 1 data.
    p = Particulars(**CONTAINERSHIP, midship_coefficient=0.970, waterplane_coefficient=0.695)
    hull = hull_from_particulars(p)
    _assert_reproduces(hull, p)
    _assert_realistic_curves(hull, p)
    h = hull.hydrostatics
    assert h.midship_coefficient == pytest.approx(0.970, rel=1e-9)
    assert h.waterplane_coefficient == pytest.approx(0.695, rel=1e-6)
    assert h.prismatic_coefficient == pytest.approx(h.block_coefficient / 0.970, rel=1e-9)
    assert "Estimated: none" in hull.description


# ----------------------------------------------------------------------------- a grid of ships
ENDS = {  # forward extremity / Lpp, aft extremity / Lpp, transom area fraction
    "closed": (0.0, 0.0, 0.0),
    "bulb and counter": (0.015, 0.02, 0.0),
    "bulb and transom": (0.02, 0.015, 0.04),
    "transom at the AP": (0.0, 0.0, 0.08),
}


def _given_everything(cb: float, lpp: float) -> dict:
    """A consistent set of optional particulars near (not at) the module's estimates."""
    cm = min(0.995, kerlen_midship_coefficient(cb) + 0.004)
    cp = cb / cm
    lcb = series60_lcb_m(lpp, cb) + 0.004 * lpp
    return dict(midship_coefficient=cm,
                waterplane_coefficient=min(0.97, series60_waterplane_coefficient(cp) + 0.01),
                lcb_m=lcb, lcf_m=lcb - 0.025 * lpp)


@pytest.mark.parametrize("ends", list(ENDS))
@pytest.mark.parametrize("optional", ["none", "all"])
@pytest.mark.parametrize("cb", [0.50, 0.575, 0.65, 0.72, 0.80, 0.85])
def test_grid_of_forms_reproduces_particulars(cb, optional, ends):
    lpp, beam, draft = 180.0, 28.0, 10.5
    fwd, aft, transom = ENDS[ends]
    extra = _given_everything(cb, lpp) if optional == "all" else {}
    p = Particulars(lpp, beam, draft, block_coefficient=cb, forward_extremity_m=fwd * lpp,
                    aft_extremity_m=aft * lpp, transom_area_fraction=transom, **extra)
    hull = hull_from_particulars(p)
    _assert_reproduces(hull, p)
    _assert_realistic_curves(hull, p)
    h = hull.hydrostatics
    # exact by construction (to the solver's tolerance), not just within 1 %
    assert h.block_coefficient == pytest.approx(cb, rel=1e-8)
    cm = extra.get("midship_coefficient", kerlen_midship_coefficient(cb))
    assert h.midship_coefficient == pytest.approx(cm, rel=1e-12)
    if optional == "all":
        assert h.waterplane_coefficient == pytest.approx(p.waterplane_coefficient, rel=1e-8)
        assert abs(h.lcb_m - p.lcb_m) < 1e-6 * lpp and abs(h.lcf_m - p.lcf_m) < 1e-6 * lpp
        assert "Estimated: none" in hull.description
    else:
        estimated = hull.description.split("Estimated:")[1]
        for label in ("C_M", "C_WP", "LCB", "LCF"):
            assert label in estimated


@pytest.mark.parametrize("cb", [0.45, 0.88])
@pytest.mark.parametrize("lcb_percent", [-4.0, 4.0])
def test_extremes_of_fullness_and_lcb(cb, lcb_percent):
    lpp = 200.0
    p = Particulars(lpp, 32.0, 11.0, block_coefficient=cb, lcb_m=lpp * (0.5 + lcb_percent / 100),
                    forward_extremity_m=3.0, aft_extremity_m=3.0)
    hull = hull_from_particulars(p)
    _assert_reproduces(hull, p)
    _assert_realistic_curves(hull, p)


# ----------------------------------------------------------------------------- estimates
@pytest.mark.parametrize("cb", sorted(SERIES60_INTEGRATED))
def test_estimates_match_the_series60_parents(cb):
    cp, cwp, lcf_percent = SERIES60_INTEGRATED[cb]
    lpp = 100.0
    assert kerlen_midship_coefficient(cb) == pytest.approx(cb / cp, abs=0.01)
    assert series60_waterplane_coefficient(cp) == pytest.approx(cwp, abs=0.01)
    lcb = series60_lcb_m(lpp, cb)
    assert _percent(lcb, lpp) == pytest.approx(SERIES60_PUBLISHED_LCB[cb], abs=0.05)
    assert _percent(series60_lcf_m(lpp, lcb), lpp) == pytest.approx(lcf_percent, abs=0.3)


def test_kerlen_midship_coefficient_limits():
    assert kerlen_midship_coefficient(0.572) == pytest.approx(0.965, abs=0.001)
    assert kerlen_midship_coefficient(0.94) <= 0.998
    cbs = np.linspace(0.35, 0.9, 23)
    values = [kerlen_midship_coefficient(c) for c in cbs]
    assert np.all(np.diff(values) >= 0.0)  # fuller ships have fuller midship sections


@pytest.mark.parametrize("table", [SERIES60_CB060, SERIES60_CB080], ids=["cb060", "cb080"])
def test_generated_form_looks_like_the_series60_parent(table):
    """Given the coefficients and centroids of a Series 60 parent, the form resembles it."""
    station, area_ratio, half_breadth = (np.array(c, dtype=float) for c in zip(*table,
                                                                                strict=True))
    lpp, beam, draft = 120.0, 16.0, 6.4
    x = (20.0 - station[::-1]) / 20.0 * lpp
    parent = SectionHull(x_m=x, area_m2=area_ratio[::-1] * beam * draft,
                         beam_m=half_breadth[::-1] * beam, lpp_m=lpp, draft_m=draft)
    ph = parent.hydrostatics  # integrated independently of the generator
    cm = 0.98
    p = Particulars(lpp, beam, draft, block_coefficient=ph.prismatic_coefficient * cm,
                    midship_coefficient=cm, waterplane_coefficient=ph.waterplane_coefficient,
                    lcb_m=ph.lcb_m, lcf_m=ph.lcf_m)
    hull = hull_from_particulars(p)
    _assert_reproduces(hull, p)
    inner = (station >= 0.5) & (station <= 19.0)  # the parent's waterline runs on behind the AP
    xs = (20.0 - station[inner]) / 20.0 * lpp
    area_shape = hull.area_at(xs) / hull.area_m2.max()
    beam_shape = hull.beam_at(xs) / beam
    assert np.abs(area_shape - area_ratio[inner]).max() < 0.08
    assert np.abs(beam_shape - half_breadth[inner]).max() < 0.10


def test_estimated_particulars_are_reported_and_used():
    lpp, cb = 150.0, 0.70
    p = Particulars(lpp, 24.0, 9.0, block_coefficient=cb)
    hull = hull_from_particulars(p)
    h = hull.hydrostatics
    cm = kerlen_midship_coefficient(cb)
    assert h.midship_coefficient == pytest.approx(cm, rel=1e-12)
    assert h.waterplane_coefficient == pytest.approx(
        series60_waterplane_coefficient(cb / cm), rel=1e-8)
    assert h.lcb_m == pytest.approx(series60_lcb_m(lpp, cb), abs=1e-6 * lpp)
    assert h.lcf_m == pytest.approx(series60_lcf_m(lpp, h.lcb_m), abs=1e-6 * lpp)
    given, estimated = hull.description.split("Given:")[1].split("Estimated:")
    assert "C_B 0.7000" in given
    assert "Kerlen" in estimated and "Series 60" in estimated


def test_displacement_alone_gives_the_block_coefficient():
    lpp, beam, draft, volume = 160.0, 25.0, 9.0, 23_000.0
    hull = hull_from_particulars(Particulars(lpp, beam, draft, displacement_m3=volume))
    assert hull.hydrostatics.displacement_m3 == pytest.approx(volume, rel=1e-8)
    assert hull.hydrostatics.block_coefficient == pytest.approx(
        volume / (lpp * beam * draft), rel=1e-8)


def test_displacement_and_block_coefficient_within_one_percent_are_accepted():
    lpp, beam, draft, cb = 160.0, 25.0, 9.0, 0.65
    volume = 1.008 * cb * lpp * beam * draft
    hull = hull_from_particulars(Particulars(lpp, beam, draft, block_coefficient=cb,
                                             displacement_m3=volume))
    assert hull.hydrostatics.displacement_m3 == pytest.approx(volume, rel=1e-8)


# ----------------------------------------------------------------------------- invariants
def test_geometric_similarity():
    p = Particulars(**BULK_CARRIER)
    scale = 1.0 / 40.0
    model = Particulars(**{k: (v * scale if k.endswith("_m") else v * scale ** 3)
                           for k, v in BULK_CARRIER.items()})
    ship, small = hull_from_particulars(p), hull_from_particulars(model)
    np.testing.assert_allclose(small.x_m, ship.x_m * scale, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(small.area_m2, ship.area_m2 * scale ** 2, rtol=1e-7,
                               atol=1e-9 * ship.area_m2.max() * scale ** 2)
    np.testing.assert_allclose(small.beam_m, ship.beam_m * scale, rtol=1e-7,
                               atol=1e-9 * ship.beam_m.max() * scale)


def test_fore_and_aft_symmetric_form_for_centred_particulars():
    lpp = 120.0
    p = Particulars(lpp, 18.0, 7.0, block_coefficient=0.62, lcb_m=0.5 * lpp, lcf_m=0.5 * lpp)
    hull = hull_from_particulars(p, n_stations=81)
    # stations are symmetric about midships, so are the curves
    np.testing.assert_allclose(hull.x_m, lpp - hull.x_m[::-1], atol=1e-9)
    np.testing.assert_allclose(hull.area_m2, hull.area_m2[::-1], atol=1e-7 * hull.area_m2.max())
    np.testing.assert_allclose(hull.beam_m, hull.beam_m[::-1], atol=1e-7 * 18.0)


def test_form_converges_with_the_number_of_stations():
    p = Particulars(**CONTAINERSHIP)
    reference = hull_from_particulars(p, n_stations=641)
    x = np.linspace(reference.x_aft_m, reference.x_fwd_m, 3001)
    errors = []
    for n in (41, 81, 161):
        hull = hull_from_particulars(p, n_stations=n)
        assert hull.n_stations == n
        _assert_reproduces(hull, p)
        errors.append(np.abs(hull.area_at(x) - reference.area_at(x)).max()
                      / reference.area_m2.max())
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] < 0.01


def test_midships_and_perpendiculars_are_stations():
    p = Particulars(**CONTAINERSHIP)
    hull = hull_from_particulars(p, n_stations=61, name="box ship")
    for x in (0.0, 0.5 * p.lpp_m, p.lpp_m):
        assert np.min(np.abs(hull.x_m - x)) < 1e-9
    assert hull.name == "box ship"
    assert hull.n_stations == 61


# ----------------------------------------------------------------------------- bad input
GOOD = dict(lpp_m=150.0, beam_m=24.0, draft_m=9.0, block_coefficient=0.7)


@pytest.mark.parametrize("changes, field", [
    ({"lpp_m": math.nan}, "lpp_m"),
    ({"lpp_m": -150.0}, "lpp_m"),
    ({"beam_m": 0.0}, "beam_m"),
    ({"draft_m": "deep"}, "draft_m"),
    ({"block_coefficient": math.inf}, "block_coefficient"),
    ({"block_coefficient": 0.25}, "block_coefficient"),
    ({"block_coefficient": 0.97}, "block_coefficient"),
    ({"block_coefficient": True}, "block_coefficient"),
    ({"block_coefficient": None}, "block_coefficient"),
    ({"midship_coefficient": 0.68}, "midship_coefficient"),  # C_B > C_M
    ({"midship_coefficient": 1.02}, "midship_coefficient"),
    ({"waterplane_coefficient": 0.66}, "waterplane_coefficient"),  # C_WP < C_B
    ({"waterplane_coefficient": math.nan}, "waterplane_coefficient"),
    ({"displacement_m3": 0.7 * 150 * 24 * 9 * 1.02}, "displacement_m3"),
    ({"displacement_m3": -1.0}, "displacement_m3"),
    ({"lcb_m": 170.0}, "lcb_m"),  # off the hull
    ({"lcf_m": math.nan}, "lcf_m"),
    ({"aft_extremity_m": -1.0}, "aft_extremity_m"),
    ({"forward_extremity_m": 20.0}, "forward_extremity_m"),
    ({"transom_area_fraction": 0.5}, "transom_area_fraction"),
    ({"transom_area_fraction": -0.1}, "transom_area_fraction"),
])
def test_bad_particulars_are_refused_naming_the_field(changes, field):
    with pytest.raises(InputError) as info:
        hull_from_particulars(Particulars(**{**GOOD, **changes}))
    assert info.value.field == field
    assert info.value.reason


@pytest.mark.parametrize("changes, field", [
    ({"lcb_m": 150.0 * (0.5 + 0.09)}, "lcb_m"),  # 9 % forward: no merchant ship
    ({"lcb_m": 150.0 * (0.5 - 0.07)}, "lcb_m"),
    ({"lcf_m": 150.0 * (0.5 - 0.10)}, "lcf_m"),
    ({"block_coefficient": 0.88, "lcb_m": 150.0 * (0.5 - 0.055)}, "lcb_m"),  # too full to shift
    ({"waterplane_coefficient": 0.95, "lcf_m": 150.0 * (0.5 + 0.075)}, "lcf_m"),
    ({"waterplane_coefficient": 0.71}, "waterplane_coefficient"),  # sections beyond rectangles
])
def test_particulars_the_form_cannot_reach_are_refused(changes, field):
    with pytest.raises(InputError) as info:
        hull_from_particulars(Particulars(**{**GOOD, **changes}))
    assert info.value.field == field
    assert "reach" in info.value.reason


def test_bad_station_count_is_refused():
    p = Particulars(**GOOD)
    for n in (5, 20, 40.5, True):
        with pytest.raises(InputError) as info:
            hull_from_particulars(p, n_stations=n)
        assert info.value.field == "n_stations"
