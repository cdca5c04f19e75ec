"""A transit over the tide: the UKC at every route point at the time the ship passes it, for one
departure, and the tidal window over many.

The ship passes route point ``j`` at ``t_0 + tau_j``, with ``tau_j`` the sum of the leg
distances over the leg speeds before it; there the water depth is
``h_j(t) = d_j + eta(t_0 + tau_j)`` (charted depth plus water level).  Every allowance
depends on the water level only through ``h_j``: the check is evaluated at three depths
spanning the levels the sweep meets at that point and each keel point's net UKC is
interpolated in depth (quadratic), so a window of any number of departures costs three checks
per route point and one vectorised interpolation.  Where a node depth cannot be checked (the
ship would be aground or transcritical there), the point falls back to an exact check at every
departure, and a depth she cannot float or steam in counts as a no-go, not a refusal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from solver.constants import m_s_to_knots
from solver.errors import InputError, PhysicsError
from solver.squat import DredgedChannel, OpenWater
from solver.ukc.check import UkcCase, UkcResult, check_ukc
from solver.validation import finite_number, positive

DEPTH_NODES = 3
MIN_LEG_SPEED_M_S = 0.1
"""Slowest leg speed of a transit, m/s (0.19 kn): slower, the passage has no useful time."""
MAX_EVALUATIONS = 5_000_000
"""Largest departures x route points of one window."""


@dataclass(frozen=True)
class RoutePoint:
    """A point of the route and the leg that starts there.

    Parameters
    ----------
    chainage_m : float
        Distance along the route from its first point, m.
    charted_depth_m : float
        Controlling charted depth here, m below chart datum.
    speed_m_s : float
        Speed on the leg from here to the next point (at the last point: the speed she passes
        it at), m/s.
    heading_deg : float
        Course on that leg, degrees true.
    channel : OpenWater | Canal | DredgedChannel
        A dredged channel's ``outer_depth_m`` is charted (below chart datum), like
        ``charted_depth_m``: the water level adds to both.
    waves : SeaState, optional
        The sea here (``None``: calm).
    name : str
    """

    chainage_m: float
    charted_depth_m: float
    speed_m_s: float
    heading_deg: float = 0.0
    channel: object = field(default_factory=OpenWater)
    waves: object | None = None
    name: str = ""


@dataclass(frozen=True)
class Transit:
    """The ship, her policy and allowances (``base``), the route and the water level."""

    base: UkcCase
    points: tuple[RoutePoint, ...]
    water_level: object

    def __post_init__(self):
        if len(self.points) < 2:
            raise InputError("route.points", "a route needs at least two points")
        chain = np.array([p.chainage_m for p in self.points])
        steps = np.flatnonzero(np.diff(chain) <= 0.0)
        if steps.size:
            raise InputError(f"route.points[{steps[0] + 1}].chainage_m",
                             "chainages must increase along the route (the legs must join "
                             "end to end)")
        for i, p in enumerate(self.points[:-1]):
            if not positive(p.speed_m_s, f"route.points[{i}].speed_kn") >= MIN_LEG_SPEED_M_S:
                raise InputError(f"route.points[{i}].speed_kn", "a leg needs a speed of at "
                                 f"least {m_s_to_knots(MIN_LEG_SPEED_M_S):.2f} kn to be sailed")

    @property
    def arrival_offsets_s(self) -> np.ndarray:
        """Time from departure to each point, s."""
        chain = np.array([p.chainage_m for p in self.points])
        speeds = np.array([p.speed_m_s for p in self.points[:-1]])
        return np.concatenate([[0.0], np.cumsum(np.diff(chain) / speeds)])


def route_from_waypoints(lat_deg, lon_deg) -> tuple[np.ndarray, np.ndarray]:
    """Chainage (m, geodesic on WGS84) and course of each leg (degrees true) of a route given
    by waypoints; the last point keeps the last leg's course."""
    from pyproj import Geod

    lat = np.asarray(lat_deg, dtype=float)
    lon = np.asarray(lon_deg, dtype=float)
    azimuth, _, distance = Geod(ellps="WGS84").inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    azimuth, distance = np.atleast_1d(azimuth), np.atleast_1d(distance)
    zero = np.flatnonzero(distance <= 0.0)
    if zero.size:
        raise InputError(f"route.points[{zero[0] + 1}]", "repeats the previous waypoint: a "
                         "leg must have a length")
    chainage = np.concatenate([[0.0], np.cumsum(distance)])
    course = np.mod(np.concatenate([azimuth, azimuth[-1:]]), 360.0)
    return chainage, course


DEPTH_BETWEEN = ("least", "linear")


def profile_depths(start_depth_m: float, depths_m, next_depth_m: float,
                   between: str = "least") -> np.ndarray:
    """The depths a leg with a depth profile is evaluated at: its own point's, then each
    sample's.

    Parameters
    ----------
    start_depth_m : float
        Charted depth at the leg's own point, m.
    depths_m : array_like
        Charted depths of the profile's samples, in chainage order, m.
    next_depth_m : float
        Charted depth at the next route point (where the leg ends), m.
    between : {"least", "linear"}
        How the depth runs between two consecutive samples (the leg's point, the samples,
        the next route point).  ``"linear"``: linearly, as between soundings; the net UKC
        then varies between its values at the two ends (it is monotone in the depth, and the
        water level hardly moves while the ship sails one segment), so each sample is taken
        at its own depth.  ``"least"`` (conservative): the bottom between two samples is not
        known, and a shoal may lie anywhere between them, so each segment is taken as
        shallow as its shallower end; a sample (and the leg's own point) is then evaluated
        at the least depth of the segments beside it -- ``min(d[k-1], d[k], d[k+1])``, the
        leg's point with the segment after it only (the one before it belongs to the
        previous leg).

    Returns
    -------
    ndarray
        ``1 + len(depths_m)`` depths, m: the leg's point's, then each sample's.
    """
    if between not in DEPTH_BETWEEN:
        raise InputError("route.depth_between", f"must be one of {', '.join(DEPTH_BETWEEN)} "
                         f"(got {between!r})")
    d = np.concatenate([[float(start_depth_m)], np.asarray(depths_m, dtype=float),
                        [float(next_depth_m)]])
    if between == "linear":
        return d[:-1].copy()
    left = np.concatenate([[d[0]], d[:-2]])  # the leg's point has no left segment here
    return np.minimum(np.minimum(left, d[:-1]), d[1:])


@dataclass(frozen=True)
class PointAnswer:
    """One route point at one departure."""

    index: int
    name: str
    chainage_m: float
    time_s: float
    water_level_m: float
    depth_m: float
    net_ukc_m: float
    margin_m: float
    keel_point: str
    limiting_term: str
    allowances_m: dict[str, float]
    verdict: str
    note: str = ""


@dataclass(frozen=True)
class DepartureAnswer:
    departure_s: float
    verdict: str
    margin_m: float
    limiting_index: int
    points: tuple[PointAnswer, ...]
    warnings: tuple[str, ...]


@dataclass(frozen=True)
class WindowAnswer:
    departures_s: np.ndarray
    margins_m: np.ndarray
    passes: np.ndarray
    limiting_index: np.ndarray
    open: tuple[tuple[float, float], ...]
    latest_departure_s: float | None
    earliest_departure_s: float | None
    best: DepartureAnswer
    warnings: tuple[str, ...]


class _PointModel:
    """The check at one route point as a function of the water depth there."""

    def __init__(self, transit: Transit, index: int, depths: np.ndarray):
        self.transit, self.index = transit, index
        p = transit.points[index]
        base = transit.base
        self.case = replace(
            base, ship=replace(base.ship, speed_m_s=p.speed_m_s, heading_deg=p.heading_deg),
            waves=p.waves, site=replace(base.site, channel=p.channel,
                                        charted_depth_m=p.charted_depth_m))
        # one re-flotation cache for every point (the ship's drafts do not change)
        object.__setattr__(self.case.ship, "floated", base.ship.floated)
        lo, hi = float(depths.min()), float(depths.max())
        self.nodes = np.array([lo]) if hi - lo < 1e-3 else np.linspace(lo, hi, DEPTH_NODES)
        self.results: list[UkcResult | None] = [self.exact(h) for h in self.nodes]
        self.fallback = any(r is None for r in self.results)
        self._exact_cache: dict[float, UkcResult | None] = {}

    def exact(self, depth_m: float) -> UkcResult | None:
        case = replace(self.case, site=replace(self.case.site, depth_m=float(depth_m),
                                               channel=self.channel_at(depth_m)))
        try:
            return check_ukc(case)
        except PhysicsError as exc:
            self.last_refusal = exc.reason
            return None

    def channel_at(self, depth_m: float):
        """The point's channel with the water level: the depth beside a dredged trench is
        charted too, and the level raises it as it raises the trench."""
        channel = self.transit.points[self.index].channel
        if isinstance(channel, DredgedChannel):
            rise = float(depth_m) - self.transit.points[self.index].charted_depth_m
            return DredgedChannel(channel.width_m, channel.outer_depth_m + rise)
        return channel

    def nets(self, depths: np.ndarray) -> np.ndarray:
        """Net UKC at each keel point for each depth: shape (n, 5)."""
        if not self.fallback:
            table = np.array([[q.net_ukc_m for q in r.points] for r in self.results])
            if self.nodes.size == 1:
                return np.repeat(table, depths.size, axis=0) + (depths - self.nodes[0])[:, None]
            return _lagrange(self.nodes, table, depths)
        out = np.empty((depths.size, 5))
        for i, h in enumerate(depths):
            key = round(float(h), 4)
            if key not in self._exact_cache:
                self._exact_cache[key] = self.exact(h)
            r = self._exact_cache[key]
            out[i] = [q.net_ukc_m for q in r.points] if r is not None else math.nan
        return out

    def nearest(self, depth_m: float) -> UkcResult | None:
        if self.fallback:
            key = round(float(depth_m), 4)
            if key not in self._exact_cache:
                self._exact_cache[key] = self.exact(depth_m)
            return self._exact_cache[key]
        return self.results[int(np.argmin(np.abs(self.nodes - depth_m)))]


def _lagrange(nodes: np.ndarray, values: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Quadratic (or linear) Lagrange interpolation of ``values`` (nodes x k) at ``x``."""
    out = np.zeros((x.size, values.shape[1]))
    for i, xi in enumerate(nodes):
        weight = np.ones(x.size)
        for j, xj in enumerate(nodes):
            if j != i:
                weight *= (x - xj) / (xi - xj)
        out += weight[:, None] * values[i][None, :]
    return out


def _models(transit: Transit, departures_s: np.ndarray, progress=None
            ) -> tuple[list[_PointModel], np.ndarray, np.ndarray]:
    offsets = transit.arrival_offsets_s
    times = departures_s[:, None] + offsets[None, :]
    level = transit.water_level
    level.covers(float(times.min()), float(times.max()))
    levels = np.asarray(level.level_at(times), dtype=float)
    charted = np.array([p.charted_depth_m for p in transit.points])
    depths = charted[None, :] + levels
    dry = np.argwhere(depths <= 0.0)
    if dry.size:
        i = int(dry[0][1])
        raise InputError(f"route.points[{i}].charted_depth_m", "the water level falls below "
                         "the bottom there (no water at all): check the datum of the levels")
    models = []
    for j in range(len(transit.points)):
        models.append(_PointModel(transit, j, depths[:, j]))
        if progress is not None:
            progress(j + 1, len(transit.points))
    return models, times, levels


def _required(model: _PointModel) -> float | None:
    r = next((r for r in model.results if r is not None), None)
    return None if r is None else r.required_net_ukc_m


def _margins(transit: Transit, models: list[_PointModel], levels: np.ndarray):
    """Margins (departures x points), and each point's nets (departures x points x 5)."""
    charted = np.array([p.charted_depth_m for p in transit.points])
    depths = charted[None, :] + levels
    n_dep, n_pts = depths.shape
    nets = np.empty((n_dep, n_pts, 5))
    margins = np.empty((n_dep, n_pts))
    policy = transit.base.policy
    for j, model in enumerate(models):
        nets[:, j, :] = model.nets(depths[:, j])
        result = next((r for r in model.results if r is not None), None)
        if result is None:
            result = model.nearest(float(depths[:, j].max()))
        required = result.required_net_ukc_m if result is not None else 0.0
        static = result.static_draft_m if result is not None else math.inf
        margin = nets[:, j, :].min(axis=1) - required
        refused = np.isnan(margin)
        if refused.any():
            # aground or unable to steam at that depth: no clearance counts, and an aground
            # ship's deficit is the depth short of her draft
            deepest = max(transit.base.ship.drafts())
            margin[refused] = np.minimum(depths[refused, j] - deepest - required, -required)
            nets[refused, j, :] = np.minimum(depths[refused, j] - deepest, 0.0)[:, None]
        if policy.gross_ukc_ratio is not None and result is not None:
            gross = (depths[:, j] / static - policy.gross_ukc_ratio) * static
            no_net = policy.net_ukc_m is None and policy.net_ukc_percent_of_draft is None
            margin = gross if no_net else np.minimum(margin, gross)
        margins[:, j] = margin
    return margins, nets, depths


def _departure(transit: Transit, models, departure_s: float, times, levels, nets, margins,
               depths) -> DepartureAnswer:
    answers = []
    names = ("bow", "stern", "bilge_port", "bilge_starboard", "least")
    for j, p in enumerate(transit.points):
        model = models[j]
        result = model.nearest(float(depths[j]))
        k = int(np.argmin(nets[j]))
        if result is None:
            reason = getattr(model, "last_refusal", "the ship cannot float or steam here")
            answers.append(PointAnswer(j, p.name, p.chainage_m, float(times[j]),
                                       float(levels[j]), float(depths[j]), float(nets[j, k]),
                                       float(margins[j]), "keel", "depth", {}, "no_go",
                                       reason))
            continue
        keel = result.points[k]
        term = max(keel.allowances_m, key=lambda t: keel.allowances_m[t])
        answers.append(PointAnswer(
            j, p.name, p.chainage_m, float(times[j]), float(levels[j]), float(depths[j]),
            float(nets[j, k]), float(margins[j]), names[k], term, dict(keel.allowances_m),
            "go" if margins[j] >= 0.0 else "no_go"))
    worst = int(np.argmin(margins))
    where: dict[str, list[int]] = {}
    for model in models:
        r = next((r for r in model.results if r is not None), None)
        for w in (r.warnings if r is not None else ()):
            where.setdefault(w, []).append(model.index)
    warnings = [(f"every point: {w}" if len(at) == len(models) else
                 f"point{'s' if len(at) > 1 else ''} {', '.join(map(str, at))}: {w}")
                for w, at in where.items()]
    return DepartureAnswer(departure_s, "go" if margins.min() >= 0.0 else "no_go",
                           float(margins.min()), worst, tuple(answers),
                           tuple(dict.fromkeys(warnings)))


def evaluate_departure(transit: Transit, departure_s: float, progress=None) -> DepartureAnswer:
    """The UKC at every route point for one departure time (POSIX s).

    ``progress``, if given, is called as ``progress(done, total)`` after each route point's
    checks (it may raise to stop the evaluation).
    """
    t0 = finite_number(departure_s, "departure")
    models, times, levels = _models(transit, np.array([t0]), progress)
    margins, nets, depths = _margins(transit, models, levels)
    return _departure(transit, models, t0, times[0], levels[0], nets[0], margins[0], depths[0])


def window_departures(start_s: float, end_s: float, step_s: float) -> int:
    """How many departures a window from ``start_s`` to ``end_s`` every ``step_s`` holds (both
    ends when the span is a whole number of steps)."""
    step = positive(step_s, "window.step_s")
    if not end_s >= start_s:
        raise InputError("window.to", "must not be before window.from")
    return int(math.floor((end_s - start_s) / step + 1e-9)) + 1


def tidal_window(transit: Transit, start_s: float, end_s: float, step_s: float,
                 progress=None) -> WindowAnswer:
    """Departures from ``start_s`` to ``end_s`` every ``step_s``: which pass, the open
    intervals (from the first to the last passing departure of each run), the latest safe
    departure, and the departure with the largest margin in detail.

    ``progress``, if given, is called as ``progress(done, total)`` after each route point's
    checks (it may raise to stop the evaluation)."""
    n = window_departures(start_s, end_s, step_s)
    step = float(step_s)
    if n * len(transit.points) > MAX_EVALUATIONS:
        raise InputError("window.step_s", f"{n} departures x {len(transit.points)} points is "
                         f"more than {MAX_EVALUATIONS:,} evaluations: take a longer step")
    departures = start_s + step * np.arange(n)
    models, times, levels = _models(transit, departures, progress)
    margins, nets, depths = _margins(transit, models, levels)
    overall = margins.min(axis=1)
    passes = overall >= 0.0
    runs = []
    i = 0
    while i < n:
        if passes[i]:
            j = i
            while j + 1 < n and passes[j + 1]:
                j += 1
            runs.append((float(departures[i]), float(departures[j])))
            i = j + 1
        else:
            i += 1
    best = int(np.argmax(overall))
    detail = _departure(transit, models, float(departures[best]), times[best], levels[best],
                        nets[best], margins[best], depths[best])
    return WindowAnswer(
        departures_s=departures, margins_m=overall, passes=passes,
        limiting_index=np.argmin(margins, axis=1), open=tuple(runs),
        latest_departure_s=float(departures[passes][-1]) if passes.any() else None,
        earliest_departure_s=float(departures[passes][0]) if passes.any() else None,
        best=detail, warnings=detail.warnings)


__all__ = ["DEPTH_BETWEEN", "DepartureAnswer", "PointAnswer", "RoutePoint", "Transit",
           "WindowAnswer", "profile_depths",
           "evaluate_departure", "route_from_waypoints", "tidal_window", "window_departures"]
