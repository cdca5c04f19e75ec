"""Numeric edge values never give a 500, a NaN or a null (issue 16, item 3).

Every request model reachable from the application's routes is found in its own OpenAPI
document (so models added later are covered without touching this file):

- the JSON request bodies of every operation, with their examples (the request body's
  ``example``/``examples``, the body schema's ``examples``); wherever a body holds a component
  that has examples of its own (``HullSpec``, ``WaterSpec``, ...), each of those examples is
  put in its place too, so that every hull and channel kind is reached from every route;
- the numeric query parameters of every operation.

One numeric field at a time is replaced by edge values (+-1e308, 1e-320, 0, -1, NaN and
infinities as Python's JSON parser reads them) and by hypothesis-drawn numbers; the answer must
be 2xx or 4xx (never 5xx), a 4xx must name a field, and a 2xx must hold only finite numbers
(no null where its schema says number).  Every numeric field of every request schema must be
reached by some example: a model added without an example fails
``test_every_numeric_field_is_reached`` (give it ``json_schema_extra={"examples": [...]}``).

Panel runs are only submitted (202 or 422 at submission): no worker runs here, so no 3-D
solve.  The solver-level properties (``Water``, ``SectionHull``, ``steady_squat``, the
empirical case, particulars) are at the end.
"""

from __future__ import annotations

import copy
import json
import math
import re
import tempfile
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solver.empirical import EmpiricalCase, evaluate_all
from solver.errors import SolverError
from solver.hull import Particulars, SectionHull, hull_from_particulars, library_hull
from solver.squat import Canal, DredgedChannel, Water, steady_squat
from tests.conftest import make_client

EDGE_FLOATS = (1e308, -1e308, 1e-320, -1e-320, 0.0, -1.0, 1e6, float("nan"), float("inf"),
               float("-inf"))
EDGE_INTS = (0, -1, 2**31, 10**30)
EDGE_QUERY = ("1e308", "-1e308", "1e-320", "0", "-1", "1e6", "nan", "inf", "-inf")
PATH_FILLER = "edge-test"
HEAVY_PREFIXES = ()  # every route is cheap enough once refused or queued

_DIRECTORY = Path(tempfile.mkdtemp(prefix="ukc-edges-"))


@cache
def client():
    return make_client(f"sqlite:///{_DIRECTORY / 'edges.db'}", _DIRECTORY)


@cache
def openapi() -> dict:
    return client().app.openapi()


# ---------------------------------------------------------------- schema walking
def resolve(schema: dict) -> tuple[dict, str | None]:
    """``schema`` with its ``$ref`` followed, and the component name if it was one."""
    name = None
    while "$ref" in schema:
        name = schema["$ref"].rsplit("/", 1)[-1]
        schema = openapi()["components"]["schemas"][name]
    return schema, name


def alternatives(schema: dict) -> list[dict]:
    out = []
    for key in ("anyOf", "oneOf", "allOf"):
        out.extend(schema.get(key, []))
    return out


def is_numeric(schema: dict) -> bool:
    return schema.get("type") in ("number", "integer")


def numeric_schema_paths(schema: dict, key: str = "", seen: frozenset = frozenset()
                         ) -> set[str]:
    """Every number or integer in ``schema``, as ``Component:path`` (the innermost component
    holding it, and the path inside it: ``HullSpec:sections.x_m[]``)."""
    schema, name = resolve(schema)
    if name in seen:
        return set()
    if name:
        seen, key = seen | {name}, f"{name}:"
    if is_numeric(schema):
        return {key}
    out: set[str] = set()
    for option in alternatives(schema):
        out |= numeric_schema_paths(option, key, seen)
    for field, sub in schema.get("properties", {}).items():
        out |= numeric_schema_paths(sub, join(key, field), seen)
    if isinstance(schema.get("items"), dict):
        out |= numeric_schema_paths(schema["items"], f"{key}[]", seen)
    return out


def join(key: str, field: str) -> str:
    return f"{key}{field}" if not key or key.endswith(":") else f"{key}.{field}"


def schema_for(schema: dict, value, name: str | None = None) -> list[tuple[dict, str | None]]:
    """The resolved member schemas of ``schema`` that could describe ``value``, each with the
    name of the innermost component it came from."""
    schema, own = resolve(schema)
    name = own or name
    options = alternatives(schema)
    if not options:
        return [(schema, name)]
    out = []
    for option in options:
        for member, member_name in schema_for(option, value, name):
            if value is None and member.get("type") == "null":
                out.append((member, member_name))
            elif isinstance(value, dict) and (member.get("type") == "object"
                                              or "properties" in member):
                tag = {k: v.get("const") for k, v in member.get("properties", {}).items()
                       if "const" in v}
                if all(value.get(k, c) == c for k, c in tag.items()):
                    out.append((member, member_name))
            elif isinstance(value, list) and member.get("type") == "array":
                out.append((member, member_name))
            elif not isinstance(value, dict | list) and value is not None:
                out.append((member, member_name))
    return out or [(schema, name)]


def example_components(schema: dict, value, path: tuple = ()):
    """``(path, component examples)`` for every node of ``value`` whose schema is a component
    with examples of its own."""
    raw = schema
    first, name = resolve(raw)
    if name is not None and first.get("examples") and path:
        yield path, first["examples"]
    for member, _ in schema_for(raw, value):
        if isinstance(value, dict):
            for key, sub in value.items():
                if key in member.get("properties", {}):
                    yield from example_components(member["properties"][key], sub,
                                                  (*path, key))
        elif isinstance(value, list) and isinstance(member.get("items"), dict):
            for i, sub in enumerate(value):
                yield from example_components(member["items"], sub, (*path, i))


def numeric_leaves(schema: dict, value, path: tuple = (), key: str = ":"):
    """``(path, key, schema)`` of every number in ``value`` (``key`` as in
    :func:`numeric_schema_paths`; list entries: the first and the last)."""
    for member, name in schema_for(schema, value):
        here = f"{name}:" if name else key  # a component crossed: its own path starts
        if is_numeric(member) and isinstance(value, int | float) and not isinstance(value,
                                                                                     bool):
            yield path, here, member
            return
        if isinstance(value, dict):
            for field, sub in value.items():
                if field in member.get("properties", {}):
                    yield from numeric_leaves(member["properties"][field], sub,
                                              (*path, field), join(here, field))
            return
        if isinstance(value, list) and isinstance(member.get("items"), dict):
            indices = sorted({0, len(value) - 1}) if value else []
            for i in indices:
                yield from numeric_leaves(member["items"], value[i], (*path, i), f"{here}[]")
            return


def put(body, path: tuple, value):
    out = copy.deepcopy(body)
    target = out
    for step in path[:-1]:
        target = target[step]
    target[path[-1]] = value
    return out


def text_path(path: tuple) -> str:
    out = ""
    for step in path:
        out += f"[{step}]" if isinstance(step, int) else (f".{step}" if out else step)
    return out


# ---------------------------------------------------------------- what the app accepts
def json_operations():
    for route, item in openapi()["paths"].items():
        for method, operation in item.items():
            content = operation.get("requestBody", {}).get("content", {})
            if "application/json" in content:
                yield route, method, operation, content["application/json"]


def body_examples(media: dict) -> list:
    examples = []
    if "example" in media:
        examples.append(media["example"])
    examples.extend(e["value"] for e in media.get("examples", {}).values() if "value" in e)
    schema, _ = resolve(media["schema"])
    examples.extend(schema.get("examples", []))
    for option in alternatives(schema):
        examples.extend(resolve(option)[0].get("examples", []))
    unique = []
    for example in examples:
        if example not in unique:
            unique.append(example)
    return unique


def bodies(media: dict) -> list:
    """The operation's examples, and each with every nested component example put in."""
    out = []
    for example in body_examples(media):
        candidates = [example]
        for path, replacements in example_components(media["schema"], example):
            candidates.extend(put(example, path, r) for r in replacements)
        for candidate in candidates:
            if candidate not in out:
                out.append(candidate)
    return out


def fill_path(route: str, operation: dict) -> str:
    """``route`` with its path parameters set to their examples (or a filler: a 404)."""
    for parameter in operation.get("parameters", []):
        if parameter["in"] == "path":
            examples = parameter.get("schema", {}).get("examples") or [PATH_FILLER]
            route = route.replace("{" + parameter["name"] + "}", str(examples[0]))
    return re.sub(r"\{[^}]*\}", PATH_FILLER, route)


def body_cases():
    """``(id, method, url, body, path, schema)``: one numeric leaf of one example, each
    leaf (by its schema path) once per operation."""
    out = []
    for route, method, operation, media in json_operations():
        seen = set()
        for body in bodies(media):
            for path, key, leaf in numeric_leaves(media["schema"], body):
                if key in seen:
                    continue
                seen.add(key)
                out.append((f"{method.upper()} {route} {text_path(path)}", method,
                            fill_path(route, operation), body, path, leaf))
    return out


def query_cases():
    """``(id, method, url, parameter, is_integer)`` for every numeric query parameter."""
    out = []
    for route, item in openapi()["paths"].items():
        for method, operation in item.items():
            for parameter in operation.get("parameters", []):
                if parameter["in"] != "query":
                    continue
                schemas = [resolve(s)[0] for s in
                           [parameter["schema"], *alternatives(parameter["schema"])]]
                numeric = [s for s in schemas if is_numeric(s)]
                if numeric:
                    out.append((f"{method.upper()} {route} ?{parameter['name']}", method,
                                fill_path(route, operation), parameter["name"],
                                numeric[0]["type"] == "integer"))
    return out


BODY_CASES = body_cases()
QUERY_CASES = query_cases()


# ---------------------------------------------------------------- the answer's checks
def no_constants(token):
    raise AssertionError(f"non-finite number {token} in a JSON answer")


def check_numbers_against_schema(schema: dict | None, value, where: str = "") -> None:
    """No null where the schema says number only; every number finite."""
    if isinstance(value, float):
        assert math.isfinite(value), f"{where}: {value}"
    if schema is None:
        schema = {}
    members = [m for m, _ in schema_for(schema, value)] if schema else [{}]
    if value is None and schema:
        resolved, _ = resolve(schema)
        allowed = [m for m in [resolved, *alternatives(resolved)]
                   if resolve(m)[0].get("type") in ("number", "integer")]
        nullable = any(resolve(m)[0].get("type") == "null" for m in alternatives(resolved))
        assert not (allowed and not nullable), f"{where}: null where the schema says number"
    member = members[0] if members else {}
    if isinstance(value, dict):
        for key, sub in value.items():
            sub_schema = member.get("properties", {}).get(key)
            if sub_schema is None and isinstance(member.get("additionalProperties"), dict):
                sub_schema = member["additionalProperties"]
            check_numbers_against_schema(sub_schema, sub, f"{where}.{key}")
    elif isinstance(value, list):
        items = member.get("items") if isinstance(member.get("items"), dict) else None
        for i, sub in enumerate(value):
            check_numbers_against_schema(items, sub, f"{where}[{i}]")


def response_schema(method: str, url_route: str, status: int) -> dict | None:
    for route, item in openapi()["paths"].items():
        if re.fullmatch(re.sub(r"\{[^}]*\}", "[^/]+", route), url_route) and method in item:
            responses = item[method].get("responses", {})
            answer = responses.get(str(status)) or responses.get("default") or {}
            return answer.get("content", {}).get("application/json", {}).get("schema")
    return None


def check_answer(response, method: str, url: str, what: str) -> None:
    status = response.status_code
    assert status < 500, f"{what}: {status} {response.text[:500]}"
    assert 200 <= status < 500, f"{what}: {status}"
    if not response.headers.get("content-type", "").startswith("application/json"):
        return
    body = json.loads(response.text, parse_constant=no_constants)
    if status >= 400:
        details = body.get("detail")
        assert isinstance(details, list) and details, f"{what}: {body}"
        assert any(d.get("field") for d in details), f"{what}: no field named in {body}"
        return
    check_numbers_against_schema(response_schema(method, url.split("?")[0], status), body,
                                 what)


def bounds(schema: dict) -> list:
    """The extreme values a numeric schema accepts (its declared range's ends)."""
    out = []
    for key, step in (("minimum", 0), ("maximum", 0), ("exclusiveMinimum", 1),
                      ("exclusiveMaximum", -1)):
        if key in schema:
            value = schema[key]
            if schema["type"] == "integer":
                out.append(int(value) + step)
            else:
                out.append(math.nextafter(value, math.copysign(math.inf, step))
                           if step else float(value))
    return out


def send(method: str, url: str, body) -> object:
    text = json.dumps(body)  # NaN and Infinity as Python's (and FastAPI's) JSON reader reads them
    return client().request(method.upper(), url, content=text,
                            headers={"content-type": "application/json"})


# ---------------------------------------------------------------- API tests
def test_discovery_finds_every_request_model():
    routes = {case[0].split(" ")[1] for case in BODY_CASES}
    assert {"/v1/squat", "/v1/encounters", "/v1/batches", "/v1/panel-runs",
            "/v1/ships"} <= routes
    assert {"/v1/panel-cases/{name}", "/v1/encounters"} <= {c[0].split(" ")[1]
                                                            for c in QUERY_CASES}


OPERATIONS = [(f"{method.upper()} {route}", media) for route, method, _o, media
              in json_operations()]

KNOWN_GAPS: dict[str, str] = {
}
"""Gaps found in code this module does not own, each to be fixed there (a fix makes the strict
xfail pass, failing the run: then remove its entry)."""


@pytest.mark.parametrize("operation", OPERATIONS, ids=[o[0] for o in OPERATIONS])
def test_every_numeric_field_is_reached(operation, request):
    """Each number of each request schema is reached by some example (add examples to the
    model, or to one of the components it holds, when this fails)."""
    name, media = operation
    gap(request, f"reached {name}")
    wanted = numeric_schema_paths(media["schema"], ":")
    reached = {key for body in bodies(media)
               for _path, key, _ in numeric_leaves(media["schema"], body)}
    missing = sorted(wanted - reached)
    assert not missing, f"{name}: numeric fields no example reaches:\n" + "\n".join(missing)


def gap(request, name: str) -> None:
    """Mark a known gap (:data:`KNOWN_GAPS`) as a strict expected failure."""
    if name in KNOWN_GAPS:
        request.applymarker(pytest.mark.xfail(reason=KNOWN_GAPS[name], strict=True))


@pytest.mark.parametrize("case", BODY_CASES, ids=[c[0] for c in BODY_CASES])
def test_edge_values_in_bodies(case, request):
    what, method, url, body, path, leaf = case
    gap(request, what)
    edges = EDGE_INTS + EDGE_FLOATS if leaf["type"] == "integer" else EDGE_FLOATS
    for value in (*edges, *bounds(leaf)):
        check_answer(send(method, url, put(body, path, value)), method, url, f"{what}={value}")


@pytest.mark.parametrize("case", QUERY_CASES, ids=[c[0] for c in QUERY_CASES])
def test_edge_values_in_query_parameters(case):
    what, method, url, name, _integer = case
    for value in EDGE_QUERY:
        response = client().request(method.upper(), url, params={name: value},
                                    headers={"content-type": "application/json"},
                                    content=b"{}" if method == "post" else None)
        check_answer(response, method, url, f"{what}={value}")


NUMBERS = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False),
    st.floats(min_value=-1e4, max_value=1e4, allow_nan=False),
    st.floats(min_value=-1e-3, max_value=1e-3, allow_nan=False),
    st.integers(min_value=-10**6, max_value=10**6),
)


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(case=st.sampled_from([c for c in BODY_CASES if c[0] not in KNOWN_GAPS]),
       value=NUMBERS)
def test_drawn_numbers_in_bodies(case, value):
    what, method, url, body, path, _leaf = case
    check_answer(send(method, url, put(body, path, value)), method, url, f"{what}={value!r}")


def test_batch_cases_at_the_range_ends_are_solved_or_refused_never_failed():
    """Every encounter case with one number at an end of its range, run as a batch job runs
    it: each case done (finite numbers) or invalid (a field named), none failed."""
    from app.db.engine import session_scope
    from app.schemas.batch import BatchResultOut
    from app.services.batches import parse_batch_json, run_batch_cases
    from app.services.encounter_store import encounter_through_cache

    cases = [put(body, path, value) for what, _m, _u, body, path, leaf in BODY_CASES
             if what.startswith("POST /v1/encounters ") for value in bounds(leaf)]
    batch = parse_batch_json(json.dumps({"cases": cases}).encode(), None)
    engine = client().app.state.engine

    def solve(request):
        answer, created = encounter_through_cache(lambda: session_scope(engine), request)
        return answer, not created

    result = run_batch_cases(batch.payload(), solve)
    assert result["summary"]["failed"] == 0, [r for r in result["cases"]
                                              if r["status"] == "failed"]
    assert result["summary"]["done"] > 0
    assert all(r["field"] for r in result["cases"] if r["status"] == "invalid")
    check_numbers_against_schema(BatchResultOut.model_json_schema(), result, "batch")
    for row in result["cases"]:
        assert all(math.isfinite(v) for v in row.values() if isinstance(v, float)), row


def test_a_result_that_is_not_finite_is_a_422_naming_where(monkeypatch):
    """Should the theory break down inside the declared ranges, the answer is refused, not
    sent with nulls (nor stored)."""
    import dataclasses

    from app.services import squat as squat_service
    from app.services.finite import ensure_finite
    from solver.errors import NotFiniteError

    solve = squat_service.steady_squat

    def broken(*args, **kwargs):
        return dataclasses.replace(solve(*args, **kwargs), sinkage_lcf_m=float("nan"))

    monkeypatch.setattr(squat_service, "steady_squat", broken)
    body = {"ship": {"hull": {"library": "wigley"}, "speed_kn": 10.0}, "water": {"depth_m": 10.0}}
    response = client().post("/v1/squat", json=body)
    assert response.status_code == 422, response.text
    detail = response.json()["detail"][0]
    assert detail["type"] == "not_finite" and detail["field"] == "result.sinkage_lcf_m"
    with pytest.raises(NotFiniteError) as info:
        ensure_finite({"ships": [{"history": np.array([1.0, np.inf])}]}, field="ship.speed_kn")
    assert info.value.field == "ship.speed_kn" and "result.ships[0].history[1]" in \
        info.value.reason
    assert ensure_finite({"a": [1.0, None, 2]}) == {"a": [1.0, None, 2]}


@pytest.mark.parametrize("column", ["ship_speed_kn", "other_speed_kn", "separation_m",
                                    "depth_m", "ship_scale", "required_ukc_m"])
def test_edge_values_in_batch_csv_cells(column):
    header = ("ship_name,ship_hull,ship_speed_kn,other_name,other_hull,other_speed_kn,kind,"
              "separation_m,depth_m,ship_scale,required_ukc_m")
    cells = {"ship_speed_kn": "8", "other_speed_kn": "6", "separation_m": "60",
             "depth_m": "10", "ship_scale": "1", "required_ukc_m": "1"}
    rows = []
    for value in ("1e308", "-1e308", "1e-320", "0", "-1", "nan", "inf", "-inf"):
        row = {**cells, column: value}
        rows.append(f"A,wigley,{row['ship_speed_kn']},B,wigley,{row['other_speed_kn']},"
                    f"head_on,{row['separation_m']},{row['depth_m']},{row['ship_scale']},"
                    f"{row['required_ukc_m']}")
    response = client().post("/v1/batches", content="\n".join([header, *rows]) + "\n",
                             headers={"content-type": "text/csv"})
    check_answer(response, "post", "/v1/batches", f"CSV {column}")
    assert response.status_code == 202, response.text
    assert all(r["field"] for r in response.json()["invalid_rows"])


# ---------------------------------------------------------------- since / until
@pytest.mark.parametrize("value", ["2026-12-21", "2026-12-21T10:00:00",
                                   "2026-12-21T10:00:00Z", "2026-12-21T10:00:00+02:00"])
def test_since_until_take_dates_and_naive_times(value):
    for name in ("since", "until"):
        response = client().get("/v1/encounters", params={name: value})
        assert response.status_code == 200, response.text


@pytest.mark.parametrize("value", ["1766300000", "1766300000.5", "0", "-1", "1e308",
                                   "yesterday"])
def test_since_until_refuse_epoch_numbers(value):
    for name in ("since", "until"):
        response = client().get("/v1/encounters", params={name: value})
        assert response.status_code == 422, response.text
        assert response.json()["detail"][0]["field"] == name


# ---------------------------------------------------------------- solver-level properties
WIDE = st.floats(allow_nan=True, allow_infinity=True)
WIDE_FINITE = st.one_of(st.floats(allow_nan=False, allow_infinity=False),
                        st.floats(min_value=-1e3, max_value=1e3),
                        st.sampled_from([1e308, -1e308, 1e-320, 0.0, -1.0]))
SOLVER_SETTINGS = settings(max_examples=120, deadline=None, derandomize=True,
                           suppress_health_check=[HealthCheck.too_slow])


def finite_result(result) -> None:
    values = result.as_dict() if hasattr(result, "as_dict") else vars(result)
    for key, value in values.items():
        if isinstance(value, float):
            assert math.isfinite(value), f"{key} = {value}"


@SOLVER_SETTINGS
@given(depth=WIDE_FINITE, density=WIDE_FINITE, width=WIDE_FINITE, outer=WIDE_FINITE,
       kind=st.sampled_from(["open", "canal", "dredged"]))
def test_water_refuses_or_holds_finite_numbers(depth, density, width, outer, kind):
    channel = {"open": lambda: None, "canal": lambda: Canal(width),
               "dredged": lambda: DredgedChannel(width, outer)}[kind]
    try:
        made = channel()
        water = Water(depth, density, made) if made is not None else Water(depth, density)
    except SolverError as exc:
        assert exc.field
        return
    assert all(math.isfinite(v) for v in (water.depth_m, water.density_kg_m3))
    assert math.isfinite(water.depth_froude(1.0))


@SOLVER_SETTINGS
@given(speed=WIDE_FINITE, depth=WIDE_FINITE, width=WIDE_FINITE, outer=WIDE_FINITE,
       offset=WIDE_FINITE, kind=st.sampled_from(["open", "canal", "dredged"]))
def test_steady_squat_refuses_or_answers_finite_numbers(speed, depth, width, outer, offset,
                                                        kind):
    hull = library_hull("wigley", 0.1)
    try:
        channel = {"open": lambda: None, "canal": lambda: Canal(width),
                   "dredged": lambda: DredgedChannel(width, outer)}[kind]()
        water = Water(depth) if channel is None else Water(depth, channel=channel)
        result = steady_squat(hull, speed, water, track_offset_m=offset)
    except SolverError as exc:
        assert exc.field
        return
    finite_result(result)


@SOLVER_SETTINGS
@given(index=st.integers(0, 4), which=st.sampled_from(["x_m", "area_m2", "beam_m",
                                                      "keel_depth_m", "lpp_m", "draft_m"]),
       value=WIDE)
def test_section_hull_refuses_or_gives_finite_hydrostatics(index, which, value):
    table = {"x_m": [0.0, 1.0, 2.0, 3.0, 4.0], "area_m2": [0.0, 0.5, 0.8, 0.5, 0.0],
             "beam_m": [0.2, 1.0, 1.2, 1.0, 0.2], "keel_depth_m": [0.6] * 5,
             "lpp_m": 4.0, "draft_m": 0.6}
    if isinstance(table[which], list):
        table[which][index] = value
    else:
        table[which] = value
    try:
        hull = SectionHull(**table)
        hydro = hull.hydrostatics.as_dict()
        result = steady_squat(hull, 1.0, Water(2.0))
    except SolverError as exc:
        assert exc.field
        return
    assert all(math.isfinite(v) for v in hydro.values() if isinstance(v, float)), hydro
    finite_result(result)


PARTICULARS = {"lpp_m": 150.0, "beam_m": 24.0, "draft_m": 9.0, "block_coefficient": 0.7}


@SOLVER_SETTINGS
@given(which=st.sampled_from(["lpp_m", "beam_m", "draft_m", "block_coefficient",
                              "waterplane_coefficient", "midship_coefficient", "lcb_m",
                              "lcf_m", "displacement_m3", "aft_extremity_m",
                              "forward_extremity_m", "transom_area_fraction"]),
       value=WIDE_FINITE)
def test_particulars_refuse_or_give_a_finite_hull(which, value):
    arguments = {**PARTICULARS, which: value}
    if which == "displacement_m3":
        arguments.pop("block_coefficient")
    try:
        hull = hull_from_particulars(Particulars(**arguments))
        hydro = hull.hydrostatics.as_dict()
    except SolverError as exc:
        assert exc.field
        return
    assert all(math.isfinite(v) for v in hydro.values() if isinstance(v, float)), hydro
    assert np.isfinite(hull.area_m2).all() and np.isfinite(hull.beam_m).all()


@SOLVER_SETTINGS
@given(which=st.sampled_from(["lpp_m", "beam_m", "draft_m", "block_coefficient", "speed_m_s",
                              "depth_m", "width_m", "outer_depth_m", "midship_coefficient",
                              "displacement_m3"]),
       value=WIDE_FINITE, channel=st.sampled_from(["open", "canal", "dredged"]))
def test_empirical_formulas_refuse_or_give_finite_numbers(which, value, channel):
    arguments = {"lpp_m": 150.0, "beam_m": 24.0, "draft_m": 9.0, "block_coefficient": 0.7,
                 "speed_m_s": 4.0, "depth_m": 12.0, "channel": channel, "width_m": 200.0,
                 "outer_depth_m": 8.0, which: value}
    try:
        results = evaluate_all(EmpiricalCase(**arguments))
    except SolverError as exc:
        assert exc.field
        return
    for r in results:
        for name in ("max_squat_m", "bow_squat_m", "stern_squat_m", "midship_sinkage_m"):
            number = getattr(r, name)
            assert number is None or math.isfinite(number), (r.name, name, number)
