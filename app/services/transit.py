"""A transit request: the route, the water level and the ship as a solver :class:`Transit`;
one departure or a tidal window; stored, served from the cache, as CSV and plots."""

from __future__ import annotations

import csv
import io
import time
from datetime import UTC, datetime

import numpy as np

from app.models import DEFAULT_TENANT
from app.schemas.transit import TransitRequest, TransitResponse
from app.schemas.ukc import UkcCheckRequest
from app.services.canonical import canonical_hull, rounded
from app.services.squat import build_channel
from app.services.ukc import build_case, list_results, sea_state, stored_result, through_cache
from solver.constants import knots_to_m_s, m_s_to_knots
from solver.errors import InputError
from solver.ukc.tide import Constituent, HarmonicTide, WaterLevelSeries
from solver.ukc.transit import (
    MIN_LEG_SPEED_M_S,
    RoutePoint,
    Transit,
    evaluate_departure,
    route_from_waypoints,
    tidal_window,
)

MODEL_VERSION = "ukc-transit/1"


def _posix(moment: datetime) -> float:
    return moment.timestamp()


def _iso(posix_s: float) -> str:
    return datetime.fromtimestamp(posix_s, UTC).isoformat().replace("+00:00", "Z")


def build_transit(request: TransitRequest) -> Transit:
    """The solver's transit of a resolved request."""
    first = request.route.points[0]
    check = UkcCheckRequest(
        ship=request.ship, water={"charted_depth_m": first.charted_depth_m, "water_level_m": 0.0,
                                  "density_kg_m3": request.density_kg_m3,
                                  "nautical_bottom_offset_m": request.nautical_bottom_offset_m},
        heel=request.heel, allowances_m=request.allowances_m, policy=request.policy,
        methods=request.methods)
    base, _ = build_case(check)
    points = request.route.points
    if points[0].chainage_m is not None:
        chainage = np.array([p.chainage_m for p in points])
        course = np.full(len(points), request.ship.heading_deg)
    else:
        chainage, course = route_from_waypoints([p.lat_deg for p in points],
                                                [p.lon_deg for p in points])
    route = []
    for i, p in enumerate(points):
        waves = p.waves or request.waves
        speed = p.speed_kn
        if speed is None:  # the ship's speed; at the last point, the last leg's
            last_leg = route[-1].speed_m_s / knots_to_m_s(1.0) if route else None
            speed = last_leg if i == len(points) - 1 and last_leg else request.ship.speed_kn
        try:
            channel = build_channel(p.channel)
        except InputError as exc:
            raise InputError(f"route.points[{i}].channel.{exc.field}", exc.reason) from exc
        if getattr(channel, "outer_depth_m", 0.0) >= p.charted_depth_m:
            raise InputError(f"route.points[{i}].channel.outer_depth_m", "the charted depth "
                             "beside the trench must be less than the trench's")
        if knots_to_m_s(speed) < MIN_LEG_SPEED_M_S and i < len(points) - 1:
            field = f"route.points[{i}].speed_kn" if p.speed_kn is not None else "ship.speed_kn"
            raise InputError(field, f"a leg needs a speed of at least "
                             f"{m_s_to_knots(MIN_LEG_SPEED_M_S):.2f} kn to be sailed")
        sea = None
        if waves is not None and any(c.significant_height_m > 0 for c in waves.all_components()):
            sea = sea_state(waves, p.charted_depth_m)
        route.append(RoutePoint(chainage_m=float(chainage[i]), charted_depth_m=p.charted_depth_m,
                                speed_m_s=knots_to_m_s(speed),
                                heading_deg=float(p.heading_deg if p.heading_deg is not None
                                                  else course[i]),
                                channel=channel, waves=sea, name=p.name or f"point {i}"))
    level = request.water_level
    if level.series is not None:
        water = WaterLevelSeries(times_s=[_posix(s.time) for s in level.series],
                                 levels_m=[s.water_level_m for s in level.series],
                                 residual_m=level.residual_m)
    else:
        latitude = level.latitude_deg if level.latitude_deg is not None else (
            points[0].lat_deg if points[0].lat_deg is not None else None)
        if latitude is None:
            raise InputError("water_level.latitude_deg", "is needed for the nodal corrections "
                             "when the route is given by chainage")
        water = HarmonicTide(tuple(Constituent(c.name, c.amplitude_m, c.phase_deg)
                                   for c in level.constituents), level.mean_level_m, latitude,
                             level.residual_m)
    return Transit(base=base, points=tuple(route), water_level=water)


def _departure_out(answer, transit: Transit) -> dict:
    worst = answer.points[answer.limiting_index]
    return {
        "departure": _iso(answer.departure_s), "verdict": answer.verdict,
        "margin_m": answer.margin_m,
        "limiting": {"index": worst.index, "name": worst.name, "chainage_m": worst.chainage_m,
                     "keel_point": worst.keel_point, "term": worst.limiting_term},
        "points": [{"index": p.index, "name": p.name, "chainage_m": p.chainage_m,
                    "time": _iso(p.time_s), "water_level_m": p.water_level_m,
                    "depth_m": p.depth_m, "net_ukc_m": p.net_ukc_m, "margin_m": p.margin_m,
                    "keel_point": p.keel_point, "limiting_term": p.limiting_term,
                    "allowances": p.allowances_m, "verdict": p.verdict,
                    **({"note": p.note} if p.note else {})} for p in answer.points]}


def compute_transit(request: TransitRequest) -> dict:
    """The answer to a resolved ``POST /v1/transits`` (without ``id``/``cached``)."""
    start = time.perf_counter()
    transit = build_transit(request)
    built = time.perf_counter()
    window_out = None
    if request.departure is not None:
        answer = evaluate_departure(transit, _posix(request.departure))
        kind, verdict, warnings = "departure", answer.verdict, answer.warnings
    else:
        w = request.window
        window = tidal_window(transit, _posix(w.from_), _posix(w.to), w.step_s)
        answer, kind, warnings = window.best, "window", window.warnings
        verdict = "go" if window.passes.any() else "no_go"
        window_out = {
            "open": [{"from": _iso(a), "to": _iso(b)} for a, b in window.open],
            "step_s": w.step_s,
            "departures": [{"time": _iso(t), "margin_m": float(m),
                            "verdict": "go" if ok else "no_go", "limiting_index": int(i)}
                           for t, m, ok, i in zip(window.departures_s, window.margins_m,
                                                  window.passes, window.limiting_index,
                                                  strict=True)]}
        if window.latest_departure_s is not None:
            window_out["latest_departure"] = _iso(window.latest_departure_s)
            window_out["earliest_departure"] = _iso(window.earliest_departure_s)
    afloat = [p for p in answer.points if not p.note] or answer.points
    result = TransitResponse(
        id="", cached=False, ship_name=request.ship.name, kind=kind, verdict=verdict,
        required_net_ukc_m=float(afloat[0].net_ukc_m - afloat[0].margin_m),
        policy=transit.base.policy.describe(),
        route_length_m=transit.points[-1].chainage_m - transit.points[0].chainage_m,
        passage_s=float(transit.arrival_offsets_s[-1]),
        departure=_departure_out(answer, transit), window=window_out, warnings=list(warnings),
        timings={"build_ms": round((built - start) * 1e3, 3),
                 "solve_ms": round((time.perf_counter() - built) * 1e3, 3)})
    return result.model_dump(mode="json", exclude_none=True)


def canonical_transit(request: TransitRequest) -> dict:
    data = request.model_dump(mode="json", exclude_none=True, by_alias=True)
    data["ship"].pop("name", None)
    data["ship"]["hull"] = canonical_hull(request.ship.hull)
    return {"model": MODEL_VERSION, "problem": "transit", **rounded(data)}


def transit_through_cache(session_factory, request: TransitRequest,
                          api_key_id: str | None = None, tenant: str = DEFAULT_TENANT,
                          ships_of: str | None = None) -> tuple[dict, bool]:
    """``POST /v1/transits`` through the cache (:func:`app.services.ukc.through_cache`)."""
    return through_cache(session_factory, request, "transit", canonical_transit,
                         compute_transit, ("ship",), api_key_id, tenant=tenant,
                         ships_of=ships_of)


def stored_transit(session, transit_id: str, tenant: str | None = None) -> dict:
    return stored_result(session, transit_id, "transit", tenant)


def list_transits(session, limit: int, offset: int, ship: str | None,
                  tenant: str | None = None) -> dict:
    return list_results(session, "transit", limit, offset, ship, tenant=tenant)


def transit_csv(answer: dict) -> str:
    """The route points of the departure (and, for a window, the departures after them)."""
    out = io.StringIO()
    writer = csv.writer(out)
    writer.writerow(["index", "name", "chainage_m", "time", "water_level_m", "depth_m",
                     "net_ukc_m", "margin_m", "keel_point", "limiting_term", "verdict"])
    for p in answer["departure"]["points"]:
        writer.writerow([p["index"], p.get("name", ""), f"{p['chainage_m']:.1f}", p["time"],
                         f"{p['water_level_m']:.3f}", f"{p['depth_m']:.3f}",
                         f"{p['net_ukc_m']:.3f}", f"{p['margin_m']:.3f}", p["keel_point"],
                         p["limiting_term"], p["verdict"]])
    if "window" in answer:
        writer.writerow([])
        writer.writerow(["departure", "margin_m", "verdict", "limiting_index"])
        for d in answer["window"]["departures"]:
            writer.writerow([d["time"], f"{d['margin_m']:.3f}", d["verdict"],
                             d["limiting_index"]])
    return out.getvalue()
