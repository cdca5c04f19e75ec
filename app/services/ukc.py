"""The UKC check of a request: build the solver's case, check, search the safe speed and draft,
and shape the answer of the contract; stored and served from the cache."""

from __future__ import annotations

import time

from app.db import repository
from app.models import DEFAULT_TENANT
from app.schemas.ukc import UkcCheckRequest, UkcCheckResponse
from app.schemas.water import WaterSpec
from app.services.canonical import canonical_hull, request_hash, rounded
from app.services.finite import ensure_finite
from app.services.hulls import build_hull
from app.services.ships import NotFound, resolve_stored_ships
from app.services.squat import build_water
from solver.constants import knots_to_m_s
from solver.errors import InputError, SolverError
from solver.hull import OffsetsTable
from solver.ukc import (
    POLICY_PRESETS,
    HeelInput,
    Methods,
    PassingInput,
    Policy,
    Site,
    UkcCase,
    UkcShip,
    check_ukc,
    max_draft,
    max_speed,
    speed_table,
)
from solver.ukc.policy import DEFAULT_EXPOSURE_S

MODEL_VERSION = "ukc-check/1"


def build_policy(spec) -> Policy:
    """The solver's :class:`Policy` of a request's ``policy``."""
    if spec.preset is not None:
        base = POLICY_PRESETS[spec.preset]
    else:
        base = Policy(net_ukc_m=spec.net_ukc_m,
                      net_ukc_percent_of_draft=spec.net_ukc_percent_of_draft, rule=spec.rule,
                      gross_ukc_ratio=spec.gross_ukc_ratio)
    return Policy(net_ukc_m=base.net_ukc_m, net_ukc_percent_of_draft=base.net_ukc_percent_of_draft,
                  rule=base.rule, gross_ukc_ratio=base.gross_ukc_ratio,
                  wave_exceedance_probability=spec.wave_exceedance_probability,
                  exposure_s=spec.exposure_s or DEFAULT_EXPOSURE_S, name=base.name,
                  source=base.source)


def hull_refloater(hull_spec):
    """``hull_at(aft, fwd)`` for an offsets table (exact re-flotation), else ``None``."""
    if hull_spec.kind != "offsets":
        return None
    o = hull_spec.offsets
    table = OffsetsTable(x_m=o.x_m, z_m=o.z_m, half_breadth_m=o.half_breadth_m, lpp_m=o.lpp_m)

    def hull_at(aft: float, fwd: float):
        try:
            return table.at_draft(0.5 * (aft + fwd), fwd - aft)
        except SolverError as exc:
            raise type(exc)("ship.draft_fwd_m", exc.reason) from exc
    return hull_at


def sea_state(waves, depth_m: float):
    """The solver's sea state of a request's ``waves``."""
    from solver.seakeeping import SeaState, WaveComponent

    components = tuple(
        WaveComponent(significant_height_m=c.significant_height_m,
                      peak_period_s=c.peak_period_s, direction_deg=c.direction_deg,
                      spectrum=c.spectrum, gamma=c.gamma)
        for c in waves.all_components())
    return SeaState(components=components, depth_m=depth_m)


def build_case(request: UkcCheckRequest, depth_m: float | None = None,
               wave_runs=None) -> tuple[UkcCase, list]:
    """The solver's case of a resolved request (optionally at another water depth) and the
    defaults the request left to the check; ``wave_runs(run_id, hull, depth_m)`` gives the
    RAO table of a wave run and its notes (``methods.motions`` ``panel``:
    :func:`app.services.panel_runs.wave_run_raos`)."""
    defaults: list[str] = []
    s = request.ship
    hull = build_hull(s.hull)
    water_spec = request.water
    depth = water_spec.depth_now_m() if depth_m is None else depth_m
    if water_spec.charted_depth_m is not None and water_spec.water_level_m is None \
            and depth_m is None:
        defaults.append("water.water_level_m: 0 m (chart datum)")
    # a derived depth (charted + tide) is checked by the solver's Water, not by the request
    # schema's range of a given depth (which would make it a 500)
    water = build_water(WaterSpec.model_construct(depth_m=depth,
                                                  density_kg_m3=water_spec.density_kg_m3,
                                                  channel=water_spec.channel))
    if s.draft_fwd_m is None or s.draft_aft_m is None:
        which = [n for n in ("draft_fwd_m", "draft_aft_m") if getattr(s, n) is None]
        defaults.append(f"ship.{' and ship.'.join(which)}: the hull description's own")
    ship = UkcShip(hull=hull, speed_m_s=knots_to_m_s(s.speed_kn), draft_aft_m=s.draft_aft_m,
                   draft_fwd_m=s.draft_fwd_m, heading_deg=s.heading_deg,
                   draft_density_kg_m3=s.draft_density_kg_m3, gm_m=s.gm_m, kg_m=s.kg_m,
                   bilge_radius_m=s.bilge_radius_m, roll_radius_m=s.roll_radius_m,
                   pitch_radius_m=s.pitch_radius_m, ship_type=s.ship_type,
                   roll_damping_fraction=s.roll_damping_fraction,
                   draft_uncertainty_m=s.draft_uncertainty_m, track_offset_m=s.track_offset_m,
                   hull_at=hull_refloater(s.hull))
    site = Site(depth_m=water.depth_m, density_kg_m3=water.density_kg_m3, channel=water.channel,
                nautical_bottom_offset_m=water_spec.nautical_bottom_offset_m,
                charted_depth_m=water_spec.charted_depth_m,
                water_level_m=water_spec.water_level_m)
    heel = None
    if request.heel is not None:
        heel = HeelInput(**request.heel.model_dump())
    passing = None
    if request.other is not None:
        passing = PassingInput(hull=build_hull(request.other.hull, "other.hull"),
                               speed_m_s=knots_to_m_s(request.other.speed_kn),
                               separation_m=request.separation_m, kind=request.kind)
    waves = None
    if request.waves is not None and any(c.significant_height_m > 0
                                         for c in request.waves.all_components()):
        waves = sea_state(request.waves, depth) if request.methods.motions != "dvk" else \
            _DvkSea(tuple(request.waves.all_components()))
    raos = None
    if request.methods.motions == "panel":
        if wave_runs is None:
            raise InputError("methods.wave_run_id", "wave runs cannot be read here")
        raos, run_warnings = wave_runs(request.methods.wave_run_id, hull, depth)
        defaults.extend(run_warnings)
    case = UkcCase(ship=ship, site=site, policy=build_policy(request.policy), waves=waves,
                   heel=heel, passing=passing,
                   allowances_m=tuple(sorted(request.allowances_m.items())),
                   methods=Methods(squat=request.methods.squat,
                                   motions=request.methods.motions, raos=raos))
    return case, defaults


class _DvkSea:
    """The components of a sea, for the regular-wave (dvk) allowance."""

    def __init__(self, components):
        self.components = components


def compute_check(request: UkcCheckRequest, wave_runs=None) -> dict:
    """The answer to a resolved ``POST /v1/ukc-checks`` (without ``id``/``cached``);
    ``wave_runs`` as :func:`build_case`.

    Raises
    ------
    SolverError
        Input the check refuses (field path relative to the request body);
        ``NotFiniteError`` for an answer holding a NaN or an infinity (checked before it is
        returned or stored, :func:`app.services.finite.ensure_finite`).
    """
    start = time.perf_counter()
    case, defaults = build_case(request, wave_runs=wave_runs)
    built = time.perf_counter()
    result = check_ukc(case)
    checked = time.perf_counter()
    timings = {"build_ms": (built - start) * 1e3, "check_ms": (checked - built) * 1e3}
    answer_speed = None
    if request.outputs.max_speed:
        t = time.perf_counter()
        answer_speed = max_speed(case, upper_kn=None)
        timings["max_speed_ms"] = (time.perf_counter() - t) * 1e3
    answer_draft = None
    if request.outputs.max_draft:
        t = time.perf_counter()
        answer_draft = max_draft(case)
        timings["max_draft_ms"] = (time.perf_counter() - t) * 1e3
    table = []
    if request.outputs.speed_table:
        t = time.perf_counter()
        table = [{"speed_kn": kn, "net_ukc_m": ukc, "verdict": verdict}
                 for kn, ukc, verdict in speed_table(case)]
        timings["speed_table_ms"] = (time.perf_counter() - t) * 1e3
    timings["total_ms"] = (time.perf_counter() - start) * 1e3
    least = next(p for p in result.points if p.name == "least")
    answer = UkcCheckResponse(
        id="", cached=False, ship_name=request.ship.name, hull_name=case.ship.hull.name,
        verdict=result.verdict, margin_m=result.margin_m,
        required_net_ukc_m=result.required_net_ukc_m, least_net_ukc_m=result.least_net_ukc_m,
        limiting={"point": result.limiting_point, "term": result.limiting_term},
        policy=result.policy, depth_m=result.depth_m, available_depth_m=result.available_depth_m,
        charted_depth_m=request.water.charted_depth_m,
        water_level_m=(request.water.water_level_m or 0.0)
        if request.water.charted_depth_m is not None else None,
        speed_kn=request.ship.speed_kn, draft_fwd_m=result.draft_fwd_m,
        draft_aft_m=result.draft_aft_m, static_draft_m=result.static_draft_m,
        gross_ukc_ratio=result.gross_ukc_ratio, depth_froude=result.depth_froude,
        points=[{"name": p.name, "x_m": p.x_m, "y_m": p.y_m,
                 "static_keel_depth_m": p.static_keel_depth_m, "allowances": p.allowances_m,
                 "net_ukc_m": p.net_ukc_m} for p in result.points],
        allowances={a.term: {"value_m": a.value_m if a.term != "squat" else
                             least.allowances_m["squat"], "method": a.method,
                             "source": a.source} for a in result.allowances},
        max_speed_kn=answer_speed, max_draft_m=answer_draft, speed_table=table,
        defaults_used=[*defaults, *result.defaults_used], warnings=list(result.warnings),
        timings={k: round(v, 3) for k, v in timings.items()})
    return ensure_finite(answer.model_dump(exclude_none=True))


def canonical_check(request: UkcCheckRequest) -> dict:
    """The cache key's form of a resolved request: the physics and the policy (labels out)."""
    data = request.model_dump(mode="json", exclude_none=True)
    data["ship"].pop("name", None)
    data["ship"]["hull"] = canonical_hull(request.ship.hull)
    if request.other is not None:
        data["other"].pop("name", None)
        data["other"]["hull"] = canonical_hull(request.other.hull)
    return {"model": MODEL_VERSION, "problem": "ukc_check", **rounded(data)}


def cached_answer(session_factory, request, canonical, fields: tuple[str, ...],
                  tenant: str = DEFAULT_TENANT, ships_of: str | None = None):
    """``(resolved, key, answer)``: the request with its stored ships resolved (``fields``;
    only those of ``ships_of`` when given), the hash of its canonical form, and the stored
    answer to it (``None`` if there is none; when there is one, ``tenant`` is recorded as an
    owner of it, in a transaction of its own)."""
    with session_factory() as session:
        resolved = resolve_stored_ships(request, session, fields=fields, tenant=ships_of)
        key = request_hash(canonical(resolved))
        row = repository.find_ukc_check(session, key)
        if row is None:
            return resolved, key, None
        owned = repository.owns_ukc_check(session, row.id, tenant)
        answer = {**row.result, "id": row.id, "cached": True, "ship_name": request.ship.name}
        row_id = row.id
    if not owned:  # in a transaction of its own, opened by the write
        with session_factory() as writer:
            repository.own_ukc_check(writer, row_id, tenant)
    return resolved, key, answer


def store_answer(session_factory, key: str, kind: str, request, resolved, answer: dict,
                 api_key_id: str | None = None, job_id: str | None = None,
                 result_id: str | None = None, tenant: str = DEFAULT_TENANT
                 ) -> tuple[dict, bool]:
    """Store a computed check or transit (once, even when two requests race) for ``tenant``:
    the answer as served (``id``, ``cached``) and whether this call stored it."""
    with session_factory() as session:
        row, created = repository.store_ukc_check(
            session, key, kind, request.model_dump(mode="json", by_alias=True), answer,
            verdict=answer["verdict"], ship_name=resolved.ship.name, api_key_id=api_key_id,
            job_id=job_id, id=result_id, tenant=tenant)
        return {**row.result, "id": row.id, "cached": not created}, created


def through_cache(session_factory, request, kind: str, canonical, compute,
                  fields: tuple[str, ...], api_key_id: str | None = None,
                  tenant: str = DEFAULT_TENANT, ships_of: str | None = None
                  ) -> tuple[dict, bool]:
    """The answer to a check (``kind`` ``point``) or transit request and whether it was newly
    computed: stored ships resolved (``fields``; only those of ``ships_of`` when given), the
    canonical form's hash looked up, else ``compute`` run and the answer stored (once, even
    when two requests race).  The cache is shared; ``tenant`` is recorded as an owner of the
    stored row either way (it appears in that tenant's list)."""
    resolved, key, answer = cached_answer(session_factory, request, canonical, fields,
                                          tenant=tenant, ships_of=ships_of)
    if answer is not None:
        return answer, False
    return store_answer(session_factory, key, kind, request, resolved, compute(resolved),
                        api_key_id=api_key_id, tenant=tenant)


def check_through_cache(session_factory, request: UkcCheckRequest,
                        api_key_id: str | None = None, tenant: str = DEFAULT_TENANT,
                        ships_of: str | None = None, wave_runs=None) -> tuple[dict, bool]:
    """``POST /v1/ukc-checks`` through the cache (:func:`through_cache`); ``wave_runs`` as
    :func:`build_case`."""
    fields = ("ship",) + (("other",) if request.other else ())
    return through_cache(session_factory, request, "point", canonical_check,
                         lambda resolved: compute_check(resolved, wave_runs=wave_runs),
                         fields, api_key_id, tenant=tenant, ships_of=ships_of)


def stored_result(session, result_id: str, kind: str, tenant: str | None = None) -> dict:
    """A stored check (``kind`` ``point``) or transit by id (one ``tenant`` asked for, when
    given); :class:`NotFound` if none."""
    row = repository.get_ukc_check(session, result_id, kind=kind, tenant=tenant)
    if row is None:
        what = "UKC check" if kind == "point" else kind
        raise NotFound(f"no stored {what} {result_id!r}")
    return {**row.result, "id": row.id, "cached": True}


def stored_check(session, check_id: str, tenant: str | None = None) -> dict:
    return stored_result(session, check_id, "point", tenant)


def list_results(session, kind: str, limit: int, offset: int, ship: str | None,
                 verdict: str | None = None, tenant: str | None = None) -> dict:
    """Stored checks or transits (those ``tenant`` asked for, when given), newest first
    (without their answers)."""
    rows, total = repository.list_ukc_checks(session, kind, limit, offset, ship, verdict,
                                             tenant=tenant)
    return {"items": [{"id": r.id, "created_at": r.created_at.isoformat(),
                       "ship_name": r.ship_name, "verdict": r.verdict} for r in rows],
            "total": total, "limit": limit, "offset": offset}


def list_checks(session, limit: int, offset: int, ship: str | None,
                verdict: str | None, tenant: str | None = None) -> dict:
    return list_results(session, "point", limit, offset, ship, verdict, tenant)


def policy_presets() -> list[dict]:
    """The named policies with what each requires and its source."""
    return [{"name": name, "policy": policy.describe(), "source": policy.source,
             **{k: getattr(policy, k) for k in ("net_ukc_m", "net_ukc_percent_of_draft",
                                                 "rule", "gross_ukc_ratio")
                if getattr(policy, k) is not None}}
            for name, policy in POLICY_PRESETS.items()]
