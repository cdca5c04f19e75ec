"""The bundled Yuan, Incecik & Day 2014 section 5 hulls and wave cases against the paper's
Tables 1-3."""

import dataclasses
import math

import numpy as np
import pytest

from solver.errors import InputError
from solver.hull.hydrostatics import quadrature_nodes
from solver.hull.library import HULL_LIBRARY, library_hull
from solver.panel.cases import (
    WAVE_CASES,
    SetupCorrections,
    ShipCase,
    place_ship,
    setup_matrices,
    wave_case,
    wave_case_names,
)
from solver.panel.mesh import RIGID_BODY_DOFS, hull_mesh

G = 9.80665
SEA, FRESH = 1025.0, 1000.0

# Tables 1 and 2 of Yuan, Incecik & Day 2014, typed in from the paper: Lpp, B, T, displacement (t),
# C_B, C_WP, X_G, Z_G, r44, r55, r66.
TABLE = {
    "yuan_supply_ship": (180.0, 30.633, 8.5, 28223.3, 0.588, None, -1.688, 3.925,
                         8.047, 45.0, 45.0),
    "yuan_frigate": (122.0, 14.78, 4.5, 4023.7, 0.484, 0.75, 3.284, 2.049, 4.921, 30.5, 30.5),
    "ronaess_tanker": (3.76, 0.625, 0.232, 0.4355, 0.83, 0.90, 0.086, -0.052,
                       0.175, 1.008, 1.008),
    "ronaess_lng_carrier": (2.28, 0.387, 0.124, 0.074, 0.68, 0.79, -0.01, 0.012,
                            0.103, 0.604, 0.604),
}
DENSITY = {"yuan_supply_ship": SEA, "yuan_frigate": SEA, "ronaess_tanker": FRESH,
           "ronaess_lng_carrier": FRESH}
MODEL1, MODEL2 = "yuan_model1_supply_frigate", "yuan_model2_tanker_lng"


def _ship(hull_name):
    for case in WAVE_CASES.values():
        for ship in case.ships:
            if ship.hull == hull_name:
                return case, ship
    raise KeyError(hull_name)


def _metacentric_height(hull, z_g, n_length=60, n_girth=16):
    """GM_T = z_B + I_T / V - z_G, with z_B from the panel mesh and I_T = int B^3/12 dx."""
    z_b = hull_mesh(hull, n_length, n_girth).center_of_buoyancy[2]
    nodes, weights = quadrature_nodes(hull.x_m)
    inertia = float(weights @ (hull.beam_at(nodes) ** 3 / 12.0))
    return z_b + inertia / hull.hydrostatics.displacement_m3 - z_g


def _roll_resonance_wavelength_ratio(gm, r44, speed, length):
    """lambda / L of the head wave met at the natural roll frequency: omega + omega^2 u / g =
    sqrt(g GM) / r44 (deep water), solved as a quadratic in omega."""
    omega_n = math.sqrt(G * gm) / r44
    a = speed / G
    omega = (-1.0 + math.sqrt(1.0 + 4.0 * a * omega_n)) / (2.0 * a)
    return 2.0 * math.pi * G / omega ** 2 / length


# ------------------------------------------------------------------------------- hulls
@pytest.mark.parametrize("name", list(TABLE))
def test_library_hull_reproduces_its_table(name):
    lpp, beam, draft, _, cb, cwp, x_g, *_ = TABLE[name]
    hull = library_hull(name)
    h = hull.hydrostatics
    assert h.lpp_m == pytest.approx(lpp, rel=1e-12)
    assert h.beam_m == pytest.approx(beam, rel=1e-9)
    assert h.draft_m == pytest.approx(draft, rel=1e-12)
    assert h.block_coefficient == pytest.approx(cb, abs=1e-6)
    assert h.displacement_m3 == pytest.approx(cb * lpp * beam * draft, rel=1e-6)
    if cwp is not None:
        assert h.waterplane_coefficient == pytest.approx(cwp, abs=1e-6)
    assert (h.lcb_m - (0.5 * lpp + x_g)) / lpp == pytest.approx(0.0, abs=1e-6)  # LCB = LCG
    entry = HULL_LIBRARY[name]
    assert "not public" in entry.description and "Yuan, Incecik & Day (2014)" in entry.source


@pytest.mark.parametrize("name, tolerance", [("yuan_supply_ship", 1e-3), ("yuan_frigate", 1e-3),
                                             ("ronaess_lng_carrier", 6e-3)])
def test_consistent_tables_displacement(name, tolerance):
    lpp, beam, draft, tonnes, cb, *_ = TABLE[name]
    hull_mass = DENSITY[name] * library_hull(name).hydrostatics.displacement_m3
    assert hull_mass / (1000.0 * tonnes) == pytest.approx(1.0, abs=tolerance)


def test_tanker_table_is_inconsistent_and_the_hull_follows_the_block_coefficient():
    # 0.83 x 3.76 x 0.625 x 0.232 = 0.45252 m^3 against 0.4355 m^3 of fresh water: 3.9 %
    volume = library_hull("ronaess_tanker").hydrostatics.displacement_m3
    assert volume == pytest.approx(0.452516, rel=1e-5)
    assert FRESH * volume / 435.5 - 1.0 == pytest.approx(0.0391, abs=5e-4)
    # the displacement alone would mean C_B = 0.799 (fresh water)
    assert 0.4355 / (3.76 * 0.625 * 0.232) == pytest.approx(0.7988, abs=1e-4)


# ------------------------------------------------------------------------------- ships
@pytest.mark.parametrize("name", list(TABLE))
def test_ship_mass_properties_are_the_tables(name):
    lpp, _, _, tonnes, _, _, x_g, z_g, r44, r55, r66 = TABLE[name]
    _, ship = _ship(name)
    assert ship.lpp_m == lpp == library_hull(name).lpp_m
    assert ship.mass_kg == pytest.approx(1000.0 * tonnes, rel=1e-12)
    assert ship.radii_of_gyration_m == (r44, r55, r66)
    assert np.allclose(ship.center_of_gravity_m, [0.5 * lpp + x_g, 0.0, z_g], atol=1e-12)
    assert np.allclose(ship.inertia_kg_m2, 1000.0 * tonnes * np.array([r44, r55, r66]) ** 2)


def test_restraints_damping_and_roll_centres_are_the_papers():
    m1, m2 = wave_case(MODEL1), wave_case(MODEL2)
    # section 5.1: both held in surge, sway and yaw; section 5.2: Ship_a in surge and sway only
    assert m1.ship_a.free_dofs == m1.ship_b.free_dofs == ("heave", "roll", "pitch")
    assert m2.ship_a.free_dofs == ("heave", "roll", "pitch", "yaw")
    assert m2.ship_b.free_dofs == ("heave", "roll", "pitch")
    assert m1.restrained_dofs() == tuple(f"{s}__{d}" for s in ("supply_ship", "frigate")
                                         for d in ("surge", "sway", "yaw"))
    # eq 42 / Fig. 10: kappa_a = 0.2, kappa_b = 0.6; Model 2 gives B44v = r B44 instead
    assert m1.roll_damping_fractions() == {"supply_ship": 0.2, "frigate": 0.6}
    assert m2.roll_damping_fractions() == {}
    assert (m2.ship_a.viscous_roll_damping_ratio, m2.ship_a.viscous_roll_damping_ratio_zero_speed,
            m2.ship_b.viscous_roll_damping_ratio,
            m2.ship_b.viscous_roll_damping_ratio_zero_speed) == (2.0, 1.0, 1.0, 4.0)
    # forced roll centres: 0.032 m below (tanker), 0.104 m above (LNG) the mean water level
    assert (m2.ship_a.roll_centre_z_m, m2.ship_b.roll_centre_z_m) == (-0.032, 0.104)
    assert m1.ship_a.roll_centre_z_m is None and m1.ship_a.setup_corrections is None
    assert m2.ship_a.setup_corrections is None and m2.ship_b.setup_corrections is not None


def test_vertical_centre_of_gravity_reading_is_the_stable_one():
    """z_G = +Z_G (signed, z up): every ship whose waterplane is known stays upright, and the
    opposite reading capsizes the tanker."""
    for name in ("ronaess_tanker", "ronaess_lng_carrier", "yuan_supply_ship", "yuan_frigate"):
        _, ship = _ship(name)
        assert _metacentric_height(library_hull(name), ship.vcg_m) > 0.0, name
    tanker = library_hull("ronaess_tanker")
    gm = _metacentric_height(tanker, -0.052)
    assert 0.05 < gm < 0.12                                 # KG 0.18 m, GM about 0.08 m
    assert _metacentric_height(tanker, +0.052) < 0.0


def test_frigate_roll_resonance_supports_the_above_waterline_reading():
    """With a frigate-like waterplane (C_WP 0.75, not in Table 1), KG = T + Z_G gives a GM of
    about 1 m and a roll resonance at 6.18 m/s in head seas in the long waves (lambda/L_a > 1,
    where section 5.1 reports Ship_b's roll growing beyond 30 deg); KG = T - Z_G would give a
    stiff ship resonating in waves shorter than the supply ship."""
    hull = library_hull("yuan_frigate")   # built with C_WP 0.75
    above, below = (_metacentric_height(hull, z) for z in (2.049, -2.049))
    assert 0.5 < above < 1.5 and below > 3.0
    ratio_above = _roll_resonance_wavelength_ratio(above, 4.921, 6.18, 180.0)
    ratio_below = _roll_resonance_wavelength_ratio(below, 4.921, 6.18, 180.0)
    assert 1.0 < ratio_above < 2.5 and ratio_below < 0.7


# ------------------------------------------------------------------------------- set-up
def test_setup_matrices_against_a_hand_computation():
    case = wave_case(MODEL2)
    lng = case.ship_b
    rho, volume, length = 1000.0, 0.074, 2.28
    area = 0.79 * 2.28 * 0.387                       # C_WP L B of Table 2
    rate = math.sqrt(G / length)
    inertia, damping, restoring = setup_matrices(lng, rho, G)
    hand = {
        "inertia": (0.16 * 74.0, 0.055 * 74.0 * 2.28 ** 2, -7.2e-4 * 74.0 * 2.28),
        "damping": (5.2e-3 * 74.0 * rate, 1.6e-3 * 74.0 * 2.28 ** 2 * rate,
                    -2.6e-3 * 74.0 * 2.28 * rate),
        "restoring": (4.8e-4 * rho * G * area, 1.5e-4 * rho * G * area * 2.28 ** 2,
                      -2.1e-6 * rho * G * area * 2.28),
    }
    assert hand["inertia"][0] == pytest.approx(11.84) and volume * rho == 74.0
    h, p = RIGID_BODY_DOFS.index("heave"), RIGID_BODY_DOFS.index("pitch")
    for matrix, (v33, v55, v35) in zip((inertia, damping, restoring), hand.values(),
                                       strict=True):
        assert matrix.shape == (6, 6)
        assert matrix[h, h] == pytest.approx(v33, rel=1e-9)
        assert matrix[p, p] == pytest.approx(v55, rel=1e-9)
        assert matrix[h, p] == matrix[p, h] == pytest.approx(v35, rel=1e-9)
        others = matrix.copy()
        others[np.ix_([h, p], [h, p])] = 0.0
        assert not others.any()
    # the case's own mapping uses its fresh water and gravity
    mapped = case.setup_matrices()
    assert list(mapped) == ["lng_carrier"]
    assert all(np.array_equal(a, b) for a, b in zip(mapped["lng_carrier"],
                                                    (inertia, damping, restoring), strict=True))


def test_setup_corrections_scale_with_units():
    corrections = SetupCorrections((1.0, 2.0, 3.0), (4.0, 5.0, 6.0), (7.0, 8.0, 9.0))
    unit = corrections.dimensional(1.0, 1.0, 1.0, 1.0, 1.0)
    assert [m[2, 2] for m in unit] == [1.0, 4.0, 7.0] and [m[4, 2] for m in unit] == [3, 6, 9]
    # doubling L: I55 x 4, I35 x 2, B33 x 2^-1/2, B55 x 4 / sqrt 2, C55 x 4
    scaled = corrections.dimensional(1.0, 1.0, 1.0, 2.0, 1.0)
    assert scaled[0][4, 4] == 8.0 and scaled[0][2, 4] == 6.0
    assert scaled[1][2, 2] == pytest.approx(4.0 / math.sqrt(2.0))
    assert scaled[1][4, 4] == pytest.approx(5.0 * 4.0 / math.sqrt(2.0))
    assert scaled[2][4, 4] == 32.0 and scaled[2][2, 2] == 7.0
    ships = wave_case(MODEL1).ships
    assert all(not m.any() for s in ships for m in setup_matrices(s, SEA))
    with pytest.raises(InputError) as err:
        corrections.dimensional(1.0, 1.0, -1.0, 1.0, 1.0)
    assert err.value.field == "volume_m3"


# ------------------------------------------------------------------------------- pairs
def test_pair_geometry_speed_and_water():
    m1, m2 = wave_case(MODEL1), wave_case(MODEL2)
    assert (m1.transverse_distance_m, m1.longitudinal_distance_m) == (52.702, 0.0)
    assert (m2.transverse_distance_m, m2.longitudinal_distance_m) == (1.25, 0.09)
    assert m1.heading_deg == m2.heading_deg == 180.0 and m1.depth_m is m2.depth_m is None
    assert (m1.rho_kg_m3, m2.rho_kg_m3) == (SEA, FRESH)
    # section 5.2: F_n = u / sqrt(g L_a) = 0.15; section 5.1's 6.18 m/s is F_n 0.147
    assert m2.froude_number == pytest.approx(0.912 / math.sqrt(G * 3.76), rel=1e-12)
    assert m2.froude_number == pytest.approx(0.15, abs=5e-4)
    assert m1.froude_number == pytest.approx(0.147, abs=5e-4)
    a1, b1 = m1.placements()
    assert np.allclose(a1.center_of_gravity_m, [0.0, 0.0, 3.925])
    assert np.allclose(b1.center_of_gravity_m, [0.0, 52.702, 2.049])           # Gs abreast
    assert b1.midships_m[0] - a1.midships_m[0] == pytest.approx(-(3.284 + 1.688))
    a2, b2 = m2.placements()
    assert a2.center_of_gravity_m[0] - b2.center_of_gravity_m[0] == pytest.approx(0.09)
    assert abs(a2.midships_m[0] - b2.midships_m[0]) < 0.01    # "approximately the same"
    assert b2.midships_m[1] - a2.midships_m[1] == pytest.approx(1.25)
    assert np.allclose(b2.roll_centre_m, [b2.center_of_gravity_m[0], 1.25, 0.104])
    assert np.allclose(a2.body_origin_m, 0.0)


def test_place_ship_moves_the_hull_mesh_onto_its_centre_of_gravity():
    _, ship = _ship("ronaess_lng_carrier")
    placed = place_ship(ship, 5.0, -2.0)
    mesh = hull_mesh(library_hull(ship.hull), 24, 6).translated(placed.mesh_offset_m)
    centre = mesh.center_of_buoyancy
    assert centre[0] == pytest.approx(placed.center_of_gravity_m[0], abs=2e-3 * ship.lpp_m)
    # (within the spread of the faceted mesh's volume components, which scales with y)
    assert centre[1] == pytest.approx(-2.0, rel=2e-3)
    assert np.allclose(placed.center_of_gravity_m, [5.0 - 0.01, -2.0, 0.012])
    assert np.allclose(placed.body_origin_m, [4.99, -2.0, 0.0])
    with pytest.raises(InputError):
        place_ship(ship, math.nan)


def test_free_surface_panels_and_wavelengths():
    m1, m2 = wave_case(MODEL1), wave_case(MODEL2)
    f1, f2 = m1.free_surface, m2.free_surface
    assert (f1.upstream_m, f1.downstream_m, f1.beside_a_m, f1.beside_b_m) == (180, 360, 180, 122)
    assert np.allclose((f2.upstream_m, f2.downstream_m, f2.beside_a_m, f2.beside_b_m),
                       (1.05 * 3.76, 1.84 * 3.76, 1.05 * 3.76, 1.3 * 2.28))
    assert (m1.ship_a.n_body_panels, f1.n_free_surface_panels, f1.n_control_surface_panels,
            m1.ship_b.n_body_panels) == (378, 5400, 2432, 414)
    assert (m2.ship_a.n_body_panels, f2.n_free_surface_panels, f2.n_control_surface_panels,
            m2.ship_b.n_body_panels) == (420, 9020, 2464, 420)
    for case in (m1, m2):
        low, high = case.wavelength_ratio_range
        assert low <= min(case.named_wavelength_ratios) and max(case.named_wavelength_ratios) < high
        wavelengths = case.wavelengths_m(5)
        assert wavelengths[0] == pytest.approx(low * case.ship_a.lpp_m)
        omega = case.wave_frequencies(wavelengths)
        assert np.allclose(omega ** 2, G * 2.0 * np.pi / wavelengths)         # deep water
        assert np.allclose(case.encounter_frequencies(wavelengths),          # head seas
                           omega + 2.0 * np.pi / wavelengths * case.forward_speed_m_s)


def test_wave_pattern_cases_match_their_tau():
    """Figs 13-20 (Model 2): tau = u omega_e / g with F_n on L_a and lambda on L_b; the
    paper's values hold within 2 %, except Figs 15-16 (tau 0.2 printed, 0.179 computed)."""
    case = wave_case(MODEL2)
    for pattern in case.wave_pattern_cases:
        speed = pattern.froude_number * math.sqrt(G * 3.76)
        k = 2.0 * math.pi / (pattern.wavelength_ratio_b * 2.28)
        hand = speed * (math.sqrt(G * k) + k * speed) / G
        at_speed = dataclasses.replace(case, forward_speed_m_s=speed)
        assert float(at_speed.tau(pattern.wavelength_ratio_b * 2.28)) == pytest.approx(hand)
        if pattern.froude_number == 0.05:
            assert hand == pytest.approx(0.179, abs=1e-3)
        else:
            assert hand == pytest.approx(pattern.tau, rel=0.02)


def test_cases_by_name_and_refusals():
    assert wave_case_names() == [MODEL1, MODEL2]
    assert wave_case(MODEL1) is WAVE_CASES[MODEL1]
    for bad in ("yuan_model3", "", None):
        with pytest.raises(InputError) as err:
            wave_case(bad)
        assert err.value.field == "case"
    for case in WAVE_CASES.values():
        for ship in case.ships:
            assert ship.hull in HULL_LIBRARY
    ship = wave_case(MODEL1).ship_a
    with pytest.raises(dataclasses.FrozenInstanceError):
        ship.mass_kg = 1.0
    with pytest.raises(InputError) as err:
        dataclasses.replace(ship, restrained=("heave", "twist"))
    assert err.value.field == "restrained"
    with pytest.raises(InputError) as err:
        dataclasses.replace(wave_case(MODEL1), ship_b_side=0)
    assert err.value.field == "ship_b_side"
    assert isinstance(ship, ShipCase)
