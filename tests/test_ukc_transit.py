"""A transit over the tide: water levels, route geometry, one departure and the tidal window
against a brute-force check at every point and departure."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import utide

from solver.constants import KNOT_M_S
from solver.errors import InputError, PhysicsError
from solver.hull import library_hull
from solver.ukc import Policy, Site, UkcCase, UkcShip, check_ukc
from solver.ukc.tide import Constituent, HarmonicTide, WaterLevelSeries
from solver.ukc.transit import (
    RoutePoint,
    Transit,
    evaluate_departure,
    route_from_waypoints,
    tidal_window,
)

T0 = 1798243200.0  # 2026-12-26T00:00Z
TIDE = HarmonicTide((Constituent("M2", 1.6, 40.0), Constituent("S2", 0.5, 80.0),
                     Constituent("K1", 0.1, 200.0)), mean_level_m=2.0, latitude_deg=51.0)
HULL = library_hull("gourlay_containership")


def base_case() -> UkcCase:
    ship = UkcShip(hull=HULL, speed_m_s=10 * KNOT_M_S, draft_aft_m=12.2, draft_fwd_m=12.0)
    return UkcCase(ship=ship, site=Site(depth_m=20.0),
                   policy=Policy(net_ukc_m=0.5, net_ukc_percent_of_draft=10.0))


def route(n=12, shallow=11.8) -> tuple[RoutePoint, ...]:
    rng = np.random.default_rng(7)
    depths = shallow + rng.uniform(0.0, 2.5, n)
    speeds = rng.uniform(7.0, 11.0, n) * KNOT_M_S
    return tuple(RoutePoint(chainage_m=3000.0 * i, charted_depth_m=float(d), speed_m_s=float(v),
                            name=f"P{i}") for i, (d, v) in enumerate(zip(depths, speeds,
                                                                          strict=True)))


def exact_point(transit: Transit, j: int, depth: float):
    p = transit.points[j]
    base = transit.base
    case = replace(base, ship=replace(base.ship, speed_m_s=p.speed_m_s),
                   site=replace(base.site, depth_m=depth))
    return check_ukc(case)


# --- water levels -------------------------------------------------------------------------------

def test_the_harmonic_prediction_is_recovered_by_a_harmonic_analysis():
    times = T0 + np.arange(0.0, 40 * 86400.0, 1800.0)
    levels = TIDE.level_at(times)
    fit = utide.solve(times / 86400.0, levels, lat=51.0, epoch="1970-01-01",
                      constit=["M2", "S2", "K1"], nodal=True, trend=False, method="ols",
                      conf_int="none", verbose=False)
    by_name = dict(zip(fit.name, zip(fit.A, fit.g, strict=True), strict=True))
    for c in TIDE.constituents:
        amplitude, phase = by_name[c.name]
        assert amplitude == pytest.approx(c.amplitude_m, abs=1e-3)
        assert (phase - c.phase_deg + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=0.1)
    assert fit.mean == pytest.approx(2.0, abs=1e-3)


def test_a_semidiurnal_tide_repeats_every_12_42_hours():
    m2 = HarmonicTide((Constituent("M2", 1.0, 0.0),), 0.0, 51.0)
    t = T0 + np.arange(0.0, 3 * 86400.0, 30.0)
    h = m2.level_at(t)
    highs = t[1:-1][(h[1:-1] > h[:-2]) & (h[1:-1] >= h[2:])]
    assert np.diff(highs).mean() / 3600.0 == pytest.approx(12.4206, abs=0.01)
    assert 2 * 0.95 < h.max() - h.min() < 2 * 1.05  # the nodal factor of M2 is 0.96-1.04


def test_a_series_that_does_not_cover_the_transit_is_refused():
    series = WaterLevelSeries(times_s=[T0, T0 + 3600.0], levels_m=[1.0, 1.5])
    assert series.level_at([T0 + 1800.0])[0] == pytest.approx(1.25)
    with pytest.raises(InputError) as refused:
        series.level_at([T0 + 7200.0])
    assert refused.value.field == "water_level.series" and "does not cover" in refused.value.reason


# --- the route ---------------------------------------------------------------------------------

def test_geodesic_chainage_and_courses():
    chainage, course = route_from_waypoints([0.0, 0.0, 1.0], [0.0, 1.0, 1.0])
    assert chainage[1] == pytest.approx(6378137.0 * math.pi / 180.0, rel=1e-9)  # the equator
    assert course[0] == pytest.approx(90.0) and course[1] == pytest.approx(0.0, abs=1e-6)
    assert chainage[2] - chainage[1] == pytest.approx(110574.4, abs=1.0)  # 1 deg of meridian


def test_legs_that_do_not_join_are_refused():
    points = route(3)
    bad = (points[0], replace(points[1], chainage_m=-5.0), points[2])
    with pytest.raises(InputError) as refused:
        Transit(base_case(), bad, TIDE)
    assert refused.value.field == "route.points[1].chainage_m"


# --- a departure and the window against brute force --------------------------------------------

def test_one_departure_agrees_with_a_check_at_every_point():
    transit = Transit(base_case(), route(), TIDE)
    answer = evaluate_departure(transit, T0 + 5 * 3600.0)
    offsets = transit.arrival_offsets_s
    for j, point in enumerate(answer.points):
        assert point.time_s == pytest.approx(T0 + 5 * 3600.0 + offsets[j])
        depth = transit.points[j].charted_depth_m + float(TIDE.predict([point.time_s])[0])
        assert point.depth_m == pytest.approx(depth, abs=1e-3)
        exact = exact_point(transit, j, point.depth_m)
        assert point.net_ukc_m == pytest.approx(min(p.net_ukc_m for p in exact.points),
                                                abs=2e-3)
        assert point.margin_m == pytest.approx(exact.margin_m, abs=2e-3)
    assert answer.margin_m == pytest.approx(min(p.margin_m for p in answer.points))


def test_the_tidal_window_agrees_with_a_brute_force_evaluation_of_every_departure():
    transit = Transit(base_case(), route(8), TIDE)
    window = tidal_window(transit, T0, T0 + 86400.0, 1800.0)
    offsets = transit.arrival_offsets_s
    assert window.passes.any() and not window.passes.all()
    for t0, margin, passes in zip(window.departures_s, window.margins_m, window.passes,
                                  strict=True):
        margins, aground = [], False
        for j, point in enumerate(transit.points):
            depth = point.charted_depth_m + float(TIDE.predict([t0 + offsets[j]])[0])
            try:
                margins.append(exact_point(transit, j, depth).margin_m)
            except PhysicsError:
                aground = True  # the brute force refuses: no clearance at that point
        if aground:
            assert margin < 0.0 and not passes
            continue
        assert margin == pytest.approx(min(margins), abs=3e-3)
        if abs(min(margins)) > 3e-3:
            assert passes == (min(margins) >= 0.0)
    assert window.latest_departure_s == window.departures_s[window.passes][-1]
    for start, end in window.open:
        inside = (window.departures_s >= start) & (window.departures_s <= end)
        assert window.passes[inside].all()


def test_touching_bottom_at_low_water_is_a_no_go_not_a_refusal():
    points = tuple(replace(p, charted_depth_m=11.0) for p in route(4))
    transit = Transit(base_case(), points, TIDE)
    window = tidal_window(transit, T0, T0 + 86400.0, 1800.0)
    assert not window.passes.all() and window.passes.any()  # afloat only near high water
    assert np.isfinite(window.margins_m).all()
    low = window.departures_s[np.argmin(window.margins_m)]
    answer = evaluate_departure(transit, float(low))
    assert answer.verdict == "no_go" and math.isfinite(answer.margin_m)
    aground = [p for p in answer.points if p.limiting_term == "depth"]
    assert aground and all(p.margin_m < 0.0 and "aground" in p.note for p in aground)
