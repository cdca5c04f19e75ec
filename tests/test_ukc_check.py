"""The UKC check, term by term against independent values, and as a whole against its
invariants (monotone in speed, draft, depth and allowances) and brute-force searches."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solver.constants import GRAVITY_M_S2, KNOT_M_S
from solver.errors import InputError, PhysicsError
from solver.hull import SectionHull, library_hull
from solver.panel.radiation import finite_depth_wavenumber
from solver.ukc import (
    HeelInput,
    Methods,
    PassingInput,
    Policy,
    Site,
    UkcCase,
    UkcShip,
    bilge_drop_m,
    check_ukc,
    fresh_water_sinkage_m,
    heel_in_turn_rad,
    max_draft,
    max_speed,
    refloat_wall_sided,
)
from solver.ukc.check import SPEED_STEP_KN, dvk_wave_allowance_m

NMI_M = 1852.0


def box_hull(length=200.0, beam=30.0, draft=10.0, n=41) -> SectionHull:
    """A wall-sided box with closed ends (sections taper linearly over the last 10 %)."""
    x = np.linspace(0.0, length, n)
    taper = np.clip(np.minimum(x, length - x) / (0.1 * length), 0.0, 1.0)
    return SectionHull(x_m=x, area_m2=beam * draft * taper, beam_m=beam * np.maximum(taper, 0.0),
                       lpp_m=length, draft_m=draft, name="box")


CONTAINERSHIP = library_hull("gourlay_containership")


def case(speed_kn=10.0, depth=15.5, drafts=(12.0, 11.8), density=1025.0, policy=None,
         allowances=(), heel=None, methods=None, passing=None) -> UkcCase:
    ship = UkcShip(hull=CONTAINERSHIP, speed_m_s=speed_kn * KNOT_M_S, draft_aft_m=drafts[0],
                   draft_fwd_m=drafts[1], gm_m=1.5)
    return UkcCase(ship=ship, site=Site(depth_m=depth, density_kg_m3=density),
                   policy=policy or Policy(net_ukc_m=0.5, net_ukc_percent_of_draft=10.0),
                   allowances_m=tuple(allowances), heel=heel, passing=passing,
                   methods=methods or Methods())


# --- the fresh-water allowance ----------------------------------------------------------------

def test_fresh_water_allowance_is_the_classical_delta_over_4_tpc():
    volume, area = 49_210.0, 4_925.7
    displacement_t = 1.025 * volume
    tpc = area * 1.025 / 100.0  # tonnes per cm immersion
    fwa_mm = displacement_t / (4.0 * tpc)
    assert fresh_water_sinkage_m(volume, area, 1025.0, 1000.0) == pytest.approx(fwa_mm / 1e3,
                                                                                 rel=1e-12)
    assert fresh_water_sinkage_m(volume, area, 1025.0, 1025.0) == 0.0
    assert fresh_water_sinkage_m(volume, area, 1000.0, 1025.0) < 0.0  # rises in salt water


def test_a_wall_sided_box_keeps_its_mass_when_refloated_by_the_fresh_water_allowance():
    hull = box_hull()
    hydro = hull.hydrostatics
    sink = fresh_water_sinkage_m(hydro.displacement_m3, hydro.waterplane_area_m2, 1025.0, 1000.0)
    deeper = refloat_wall_sided(hull, 10.0 + sink, 10.0 + sink)
    assert deeper.hydrostatics.displacement_m3 * 1000.0 == pytest.approx(
        hydro.displacement_m3 * 1025.0, rel=1e-9)


def test_the_check_in_fresh_water_loses_exactly_the_fresh_water_allowance():
    salt, fresh = check_ukc(case(density=1025.0)), check_ukc(case(density=1000.0))
    hydro = refloat_wall_sided(CONTAINERSHIP, 12.0, 11.8).hydrostatics
    fwa = fresh_water_sinkage_m(hydro.displacement_m3, hydro.waterplane_area_m2, 1025.0, 1000.0)
    for a, b in zip(salt.points, fresh.points, strict=True):
        assert a.net_ukc_m - b.net_ukc_m == pytest.approx(fwa, abs=1e-9)
    assert fresh.points[0].allowances_m["fresh_water"] == pytest.approx(fwa, rel=1e-12)


# --- heel ---------------------------------------------------------------------------------------

def test_heel_in_a_turn_matches_the_finnish_calculator():
    """finnishtransportagency/dvk, squat/src/utils/calculations.test.tsx, 'calculates correct
    heel value during turn': 15 kn, R = 0.75 nmi, KG 5 m, GM 2 m, KB 10 m -> 0.63 deg."""
    phi = heel_in_turn_rad(15 * KNOT_M_S, 0.75 * NMI_M, kg_m=5.0, kb_m=10.0, gm_m=2.0)
    assert round(math.degrees(phi), 2) == 0.63


def test_draught_during_turn_matches_the_finnish_calculator():
    """Same file, 'calculates correct draught value during turn': B 20, T 20, 0.63 deg ->
    20.11 m (sharp bilge)."""
    assert round(20.0 + bilge_drop_m(math.radians(0.63), 10.0, 20.0, 0.0), 2) == 20.11


@pytest.mark.parametrize("radius", [0.0, 1.0, 3.0])
@pytest.mark.parametrize("heel_deg", [0.5, 3.0, 10.0])
def test_bilge_drop_matches_the_rotated_section_geometry(radius, heel_deg):
    """The lowest point of a flat-bottomed section with round bilges, rotated about the
    waterline on the centreline, found by brute force on its outline."""
    half_beam, draft = 16.0, 12.0
    t = np.linspace(0.0, 0.5 * math.pi, 20001)
    arc_y = half_beam - radius + radius * np.sin(t)
    arc_z = -draft + radius - radius * np.cos(t)  # z up from the waterline
    bottom_y = np.linspace(-half_beam + radius, half_beam - radius, 2001)
    y = np.concatenate([bottom_y, arc_y, -arc_y])
    z = np.concatenate([np.full(bottom_y.shape, -draft), arc_z, arc_z])
    phi = math.radians(heel_deg)
    z_rot = y * math.sin(-phi) + z * math.cos(phi)  # starboard (y < 0) goes down
    lowest = -z_rot.min()
    assert bilge_drop_m(phi, half_beam, draft, radius) == pytest.approx(lowest - draft, abs=2e-6)


# --- the wave allowance of the Finnish calculator -----------------------------------------------

def test_wavelengths_match_the_finnish_calculator():
    """calculations.test.tsx 'calculates correct wave length properties': T = 30 s, h = 18 m
    -> 393.13 m (its Hunt approximation of the dispersion relation) and 1404.7 m deep."""
    omega = 2.0 * math.pi / 30.0
    assert 2.0 * math.pi / finite_depth_wavenumber(omega, 18.0) == pytest.approx(393.13,
                                                                                 rel=1e-3)
    assert 2.0 * math.pi * GRAVITY_M_S2 / omega ** 2 == pytest.approx(1404.7, abs=0.05)


@pytest.mark.parametrize(("wavelength", "expected"), [(500.0, 1.25), (200.0, 1.08)])
def test_regular_wave_allowance_matches_the_finnish_calculator(wavelength, expected):
    """calculations.test.tsx 'calculates correct wave amplitude properties': L = 200 m,
    H = 2 m, lambda 500 m -> 1.25 m, lambda 200 m -> 1.08 m (deep water here)."""
    period = math.sqrt(2.0 * math.pi * wavelength / GRAVITY_M_S2)
    allowance = dvk_wave_allowance_m(2.0, period, 5000.0, 200.0)
    assert round(allowance, 2) == expected


# --- the policy ---------------------------------------------------------------------------------

def test_policy_rules():
    assert Policy(net_ukc_m=1.5, net_ukc_percent_of_draft=15.0).required_net_ukc_m(12.0) == \
        pytest.approx(1.8)
    assert Policy(net_ukc_m=1.5, net_ukc_percent_of_draft=15.0).required_net_ukc_m(8.0) == 1.5
    assert Policy(net_ukc_m=1.5, net_ukc_percent_of_draft=15.0,
                  rule="min").required_net_ukc_m(8.0) == pytest.approx(1.2)
    with pytest.raises(InputError, match="at least one criterion"):
        Policy()


def test_gross_ratio_decides_when_it_is_not_met():
    result = check_ukc(case(depth=13.0, policy=Policy(gross_ukc_ratio=1.15)))
    assert result.verdict == "no_go" and result.limiting_term == "gross_ukc_ratio"
    assert result.margin_m == pytest.approx((13.0 / result.static_draft_m - 1.15)
                                            * result.static_draft_m)


# --- the whole check ----------------------------------------------------------------------------

def test_net_ukc_is_depth_minus_draft_minus_every_term():
    result = check_ukc(case(allowances=(("survey", 0.2), ("siltation", 0.1)),
                            heel=HeelInput(angle_deg=2.0)))
    for point in result.points:
        assert point.net_ukc_m == pytest.approx(
            result.available_depth_m - point.static_keel_depth_m
            - sum(point.allowances_m.values()), abs=1e-12)
    bilge = next(p for p in result.points if p.name == "bilge_port")
    assert bilge.allowances_m["heel"] > 0.0
    assert next(p for p in result.points if p.name == "bow").allowances_m["heel"] == 0.0
    assert result.margin_m == pytest.approx(result.least_net_ukc_m - result.required_net_ukc_m)


def test_at_rest_in_salt_water_only_the_fixed_allowances_count():
    result = check_ukc(case(speed_kn=0.0, allowances=(("survey", 0.3),)))
    bow = result.points[0]
    assert bow.allowances_m["squat"] == 0.0 and bow.allowances_m["fresh_water"] == 0.0
    assert bow.net_ukc_m == pytest.approx(15.5 - 11.8 - 0.3, abs=1e-9)


def test_a_passing_ship_takes_at_least_the_steady_squat():
    alone = check_ukc(case())
    other = PassingInput(hull=library_hull("gourlay_bulk_carrier"), speed_m_s=8 * KNOT_M_S,
                         separation_m=150.0)
    passing = check_ukc(case(passing=other))
    for a, b in zip(alone.points, passing.points, strict=True):
        assert b.allowances_m["squat"] >= a.allowances_m["squat"] - 1e-9
    assert passing.least_net_ukc_m < alone.least_net_ukc_m


def test_the_envelope_is_at_least_slender_body_theory_at_every_point():
    slender = check_ukc(case())
    envelope = check_ukc(case(methods=Methods(squat="envelope")))
    for a, b in zip(slender.points, envelope.points, strict=True):
        assert b.allowances_m["squat"] >= a.allowances_m["squat"] - 1e-12


def test_aground_is_refused_naming_the_depth():
    with pytest.raises(PhysicsError) as refused:
        check_ukc(case(depth=11.5))
    assert refused.value.field == "water.depth_m"


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(speed=st.floats(0.0, 14.0), extra_speed=st.floats(0.05, 3.0),
       depth=st.floats(14.0, 22.0), shallower=st.floats(0.05, 1.5),
       draft=st.floats(10.0, 12.5), deeper=st.floats(0.01, 0.5),
       heel=st.floats(0.0, 5.0), more_heel=st.floats(0.1, 3.0))
def test_the_check_is_monotone(speed, extra_speed, depth, shallower, draft, deeper, heel,
                               more_heel):
    """More speed, more draft, less water, more heel: never more clearance."""
    def least(**kwargs):
        base = dict(speed_kn=speed, depth=depth, drafts=(draft, draft),
                    heel=HeelInput(angle_deg=heel))
        base.update(kwargs)
        try:
            return check_ukc(case(**base)).least_net_ukc_m
        except PhysicsError:
            return -math.inf  # aground or transcritical: no clearance at all
    reference = least()
    assert least(speed_kn=speed + extra_speed) <= reference + 1e-12
    assert least(depth=depth - shallower) <= reference + 1e-12
    assert least(drafts=(draft + deeper, draft + deeper)) <= reference + 1e-12
    assert least(heel=HeelInput(angle_deg=heel + more_heel)) <= reference + 1e-12


def test_max_speed_agrees_with_a_brute_force_scan():
    tight = case(speed_kn=12.0, depth=14.6)
    found = max_speed(tight)
    grid = np.arange(0, int(round(found / SPEED_STEP_KN)) + 30) * SPEED_STEP_KN
    passes = []
    for kn in grid:
        try:
            passes.append(check_ukc(tight, kn * KNOT_M_S).passes)
        except PhysicsError:
            passes.append(False)
    first_failure = grid[passes.index(False)]
    assert found == pytest.approx(first_failure - SPEED_STEP_KN)
    assert all(passes[:passes.index(False)])
    assert 3.0 < found < 0.9 * math.sqrt(GRAVITY_M_S2 * 14.6) / KNOT_M_S - 1.0


def test_max_draft_agrees_with_a_brute_force_scan():
    tight = case(speed_kn=10.0, depth=14.6, drafts=(11.9, 11.9))
    found = max_draft(tight)
    drafts = np.round(np.arange(found - 0.3, found + 0.31, 0.01), 2)
    passes = []
    for d in drafts:
        try:
            passes.append(check_ukc(tight, drafts=(d, d)).passes)
        except PhysicsError:
            passes.append(False)
    boundary = drafts[passes.index(False)]
    assert found == pytest.approx(boundary - 0.01, abs=1e-9)
    assert all(passes[:passes.index(False)]) and not any(passes[passes.index(False):])


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(height=st.floats(0.1, 2.5), higher=st.floats(0.05, 1.0), period=st.floats(5.0, 14.0),
       direction=st.floats(0.0, 360.0), speed=st.floats(0.0, 12.0))
def test_higher_waves_never_give_more_clearance(height, higher, period, direction, speed):
    from solver.seakeeping import SeaState, WaveComponent

    def least(hs):
        sea = SeaState(components=(WaveComponent(hs, period, direction),), depth_m=16.0)
        c = case(speed_kn=speed, depth=16.0)
        return check_ukc(UkcCase(ship=c.ship, site=c.site, policy=c.policy,
                                 waves=sea)).least_net_ukc_m
    assert least(height + higher) <= least(height) + 1e-12
