"""Batches of encounter cases: parsing (CSV, JSON), the ``batch`` job, ``/v1/batches`` and
``ukc batch`` (locally and against a running service).

Every case is a quick quasi-steady encounter of small bundled hulls.  The batch's numbers are
checked against the same cases solved one by one through ``solve_encounter`` /
``POST /v1/encounters`` (a batch must give the API's answers), and against the symmetry of a
head-on encounter of identical ships at equal speeds (both ships see the same peaks).
"""

from __future__ import annotations

import csv
import io
import json
import os
import socket
import subprocess
import sys
import threading
import time

import pytest
from sqlalchemy import func, select

from app.core.config import Settings
from app.db import repository
from app.db.engine import get_engine, session_scope
from app.db.migrate import upgrade_database
from app.jobs import batch_tasks
from app.jobs.tasks import JobCancelled, JobContext
from app.models import Encounter
from app.schemas.encounter import EncounterRequest
from app.services import batches
from app.services.batches import (
    RESULT_COLUMNS,
    batch_results_csv,
    parse_batch_csv,
    parse_batch_json,
    run_batch_cases,
)
from app.services.encounter_store import encounter_through_cache
from app.services.encounters import solve_encounter
from solver.errors import InputError
from tests.conftest import make_client

HEADER = ("ship_name,ship_hull,ship_speed_kn,other_name,other_hull,other_speed_kn,kind,"
          "separation_m,depth_m,required_ukc_m")


def case(separation_m=60.0, kind="head_on", ship_speed_kn=8.0, other_speed_kn=8.0, **extra):
    body = {"ship": {"name": "Alpha", "hull": {"library": "wigley"}, "speed_kn": ship_speed_kn},
            "other": {"name": "Bravo", "hull": {"library": "wigley"},
                      "speed_kn": other_speed_kn},
            "water": {"depth_m": 10.0}, "kind": kind, "separation_m": separation_m}
    body.update(extra)
    return body


def csv_text(*rows: str, header: str = HEADER) -> str:
    return "\n".join((header, *rows)) + "\n"


def result_rows(text: str) -> list[dict]:
    return list(csv.DictReader(io.StringIO(text)))


# --- parsing -----------------------------------------------------------------------------------

def test_csv_rows_become_the_requests_of_the_equivalent_json():
    text = ("\ufeffShip_Hull, ship_speed_kn ,other_hull,other_speed_kn,kind,separation_m,"
            "depth_m,channel,width_m,outer_depth_m,track_offset_m,dynamic,ship_scale,"
            "density_kg_m3,required_ukc_m,ship_name\r\n"
            "wigley,8,wigley,6,Head-on,60,10,canal,300,,5,yes,1.5,1000,,Alpha\r\n"
            "wigley,8,gourlay_bulk_carrier,6,overtaking,250,16,dredged,400,12,,0,,,2.5,\r\n")
    parsed = parse_batch_csv(text.encode(), required_ukc_m=1.0)
    assert parsed.invalid_rows == [] and [c["row"] for c in parsed.cases] == [2, 3]
    expected = [
        case(ship_speed_kn=8.0, other_speed_kn=6.0, dynamic=True, required_ukc_m=1.0,
             water={"depth_m": 10.0, "density_kg_m3": 1000.0,
                    "channel": {"kind": "canal", "width_m": 300.0}}),
        case(250.0, "overtaking", 8.0, 6.0, required_ukc_m=2.5,
             water={"depth_m": 16.0, "channel": {"kind": "dredged", "width_m": 400.0,
                                                 "outer_depth_m": 12.0}}),
    ]
    expected[0]["ship"].update(hull={"library": "wigley", "scale": 1.5}, track_offset_m=5.0)
    expected[0]["other"].pop("name")
    expected[1]["ship"].pop("name")
    expected[1]["other"] = {"hull": {"library": "gourlay_bulk_carrier"}, "speed_kn": 6.0}
    for got, want in zip(parsed.cases, expected, strict=True):
        assert EncounterRequest.model_validate(got["request"]) == \
            EncounterRequest.model_validate(want)


def test_csv_invalid_rows_are_reported_by_spreadsheet_row_and_column():
    text = csv_text(
        "A,wigley,8,B,wigley,6,head_on,60,10,",          # row 2: valid
        "A,wigley,fast,B,wigley,6,head_on,60,10,",       # row 3: not a number
        "",                                              # row 4: blank, skipped but counted
        "A,wigley,,B,wigley,6,head_on,60,10,",           # row 5: required cell blank
        "A,wigley,8,B,wigley,6,sideways,60,10,",         # row 6: unknown kind
        "A,wigley,8,B,wigley,6,head_on,-5,10,",          # row 7: negative separation
        "A,wigley,8,B,wigley,6,head_on,60,10,200",       # row 8: required UKC above 100 m
        "A,ship_id:,8,B,wigley,6,head_on,60,10,",        # row 9: ship_id without id
        "A,wigley,8,B,wigley,6,head_on,60,10,,surplus",  # row 10: a value under no column
        ",,,,,,,,,",                                     # row 11: empty cells only, skipped
        "A,wigley,8,B,wigley,6,head_on,60,inf,",         # row 12: not finite
    )
    parsed = parse_batch_csv(text)
    assert [c["row"] for c in parsed.cases] == [2]
    found = {r["row"]: (r["field"], r["reason"]) for r in parsed.invalid_rows}
    assert {row: field for row, (field, _) in found.items()} == {
        3: "ship_speed_kn", 5: "ship_speed_kn", 6: "kind", 7: "separation_m",
        8: "required_ukc_m", 9: "ship_hull", 10: "", 12: "depth_m"}
    assert "'fast'" in found[3][1] and "blank" in found[5][1]
    assert "column 11" in found[10][1] and "finite" in found[12][1]
    assert all(r["ship_name"] == "A" and r["other_name"] == "B" for r in parsed.invalid_rows)
    assert parsed.total == 9


def test_csv_channel_cells_that_do_not_fit_the_channel():
    header = HEADER + ",channel,width_m,outer_depth_m,ship_scale"
    parsed = parse_batch_csv(csv_text(
        "A,wigley,8,B,wigley,6,head_on,60,10,,,300,,",        # width without a channel
        "A,wigley,8,B,wigley,6,head_on,60,10,,canal,,,",      # canal without width
        "A,wigley,8,B,wigley,6,head_on,60,10,,canal,300,9,",  # outer depth of a canal
        "A,ship_id:abc,8,B,wigley,6,head_on,60,10,,,,,2",     # scale of a stored ship
        header=header))
    found = {r["row"]: r["field"] for r in parsed.invalid_rows}
    assert found == {2: "width_m", 3: "width_m", 4: "outer_depth_m", 5: "ship_scale"}


@pytest.mark.parametrize(("text", "field", "words"), [
    ("", "body", "empty"),
    (HEADER + "\n", "body", "no case rows"),
    (HEADER + ",speed\nA,wigley,8,B,wigley,6,head_on,60,10,,9\n", "header", "unknown column"),
    ("ship_hull,ship_speed_kn,other_hull,kind,separation_m,depth_m\nwigley,8,wigley,head_on,"
     "60,10\n", "header", "other_speed_kn"),
    (HEADER + ",kind\n", "header", "twice"),
])
def test_csv_that_is_no_batch_is_refused_as_a_whole(text, field, words):
    with pytest.raises(InputError) as error:
        parse_batch_csv(text)
    assert error.value.field == field and words in error.value.reason


def test_csv_limits(monkeypatch):
    row = "A,wigley,8,B,wigley,6,head_on,60,10,"
    monkeypatch.setattr(batches, "MAX_CASES", 3)
    assert parse_batch_csv(csv_text(*[row] * 3)).total == 3
    with pytest.raises(InputError, match="at most 3 cases"):
        parse_batch_csv(csv_text(*[row] * 4))
    monkeypatch.setattr(batches, "MAX_CSV_BYTES", 100)
    with pytest.raises(InputError, match="exceeds 100 bytes"):
        parse_batch_csv(csv_text(row, row))
    monkeypatch.setattr(batches, "MAX_CSV_BYTES", 10_000)
    with pytest.raises(InputError, match="not utf-8"):
        parse_batch_csv(csv_text(row).encode("utf-8") + b"\xff\xfe")
    latin = csv_text("S\xe4ule,wigley,8,B,wigley,6,head_on,60,10,").encode("latin-1")
    assert parse_batch_csv(latin, charset="latin-1").cases[0]["request"]["ship"]["name"] == \
        "S\xe4ule"


def test_json_cases_are_validated_one_by_one():
    document = {"cases": [case(), case(separation_m=0.0), "not a case",
                          case(required_ukc_m=3.0), {**case(), "speed_kn": 1.0},
                          case(water={"depth_m": 10.0, "channel": {"kind": "canal"}})],
                "required_ukc_m": 1.5}
    parsed = parse_batch_json(json.dumps(document).encode())
    assert [c["row"] for c in parsed.cases] == [1, 4]
    assert [c["request"]["required_ukc_m"] for c in parsed.cases] == [1.5, 3.0]
    assert {r["row"]: r["field"] for r in parsed.invalid_rows} == {
        2: "separation_m", 3: "", 5: "speed_kn", 6: "water.channel.canal.width_m"}
    assert parsed.invalid_rows[0]["ship_name"] == "Alpha"
    bare = parse_batch_json([case(), case(separation_m=80.0)], required_ukc_m=0.5)
    assert [c["request"]["required_ukc_m"] for c in bare.cases] == [0.5, 0.5]
    assert EncounterRequest.model_validate(bare.cases[1]["request"]) == \
        EncounterRequest.model_validate({**case(separation_m=80.0), "required_ukc_m": 0.5})


@pytest.mark.parametrize(("data", "field"), [
    (b"{not json", "body"), (b'"a string"', "body"), (b"{}", "cases"),
    (b'{"cases": {}}', "cases"), (b'{"cases": []}', "cases"), (b"[]", "cases"),
    (b'{"cases": [{}], "extra": 1}', "extra"),
    (b'{"cases": [{}], "required_ukc_m": -1}', "required_ukc_m"),
    (b'{"cases": [{}], "required_ukc_m": true}', "required_ukc_m"),
])
def test_json_that_is_no_batch_is_refused_as_a_whole(data, field):
    with pytest.raises(InputError) as error:
        parse_batch_json(data)
    assert error.value.field == field


# --- running -----------------------------------------------------------------------------------

def test_run_batch_cases_classifies_and_reports_progress():
    parsed = parse_batch_json([case(), case(kind="overtaking"), case(separation_m=70.0),
                               case(separation_m=-1.0)])
    calls = []

    def solve(request):
        if request.separation_m == 70.0:
            raise RuntimeError("disk on fire")
        return solve_encounter(request).model_dump(), False

    result = run_batch_cases(parsed.payload(), solve,
                             progress=lambda f, m: calls.append((f, m)))
    statuses = {r["row"]: r["status"] for r in result["cases"]}
    assert statuses == {1: "done", 2: "invalid", 3: "failed", 4: "invalid"}
    rows = {r["row"]: r for r in result["cases"]}
    # equal speeds on parallel courses in the same direction never pass: the solver says so
    assert rows[2]["field"] == "other.speed_kn" and "never pass" in rows[2]["reason"]
    assert rows[3]["reason"] == "RuntimeError: disk on fire" and rows[3]["field"] is None
    assert result["summary"] == {"total": 4, "done": 1, "invalid": 2, "failed": 1, "cached": 0}
    assert calls == [(0.25, "1 of 4 cases"), (0.5, "2 of 4 cases"), (0.75, "3 of 4 cases"),
                     (1.0, "4 of 4 cases")]
    assert all(set(r) == set(RESULT_COLUMNS) for r in result["cases"])


def test_a_lost_database_ends_the_batch_rather_than_failing_every_case():
    from sqlalchemy.exc import OperationalError

    def solve(request):
        raise OperationalError("SELECT 1", {}, Exception("server closed the connection"))

    payload = parse_batch_json([case()]).payload()
    with pytest.raises(OperationalError):
        run_batch_cases(payload, solve, reraise=batch_tasks.DATABASE_LOST)


def test_results_match_single_encounters_and_head_on_symmetry():
    cases = [case(), case(separation_m=90.0, required_ukc_m=3.65)]
    result = run_batch_cases(parse_batch_json(cases).payload(),
                             lambda r: (solve_encounter(r).model_dump(), False))
    for row, body in zip(result["cases"], cases, strict=True):
        single = solve_encounter(EncounterRequest.model_validate(body)).model_dump()
        for index, who in enumerate(("ship", "other")):
            ship = single["ships"][index]
            assert row[f"{who}_peak_bow_sinkage_m"] == ship["peak"]["bow_sinkage_m"]["value_m"]
            assert row[f"{who}_peak_trim_stern_down_deg"] == \
                ship["peak"]["trim_deg"]["stern_down"]["value_deg"]
            assert row[f"{who}_min_ukc_m"] == ship["min_ukc_m"]
            assert row[f"{who}_steady_sinkage_lcf_m"] == ship["steady"]["sinkage_lcf_m"]
        # identical ships, equal speeds, head-on: each sees what the other sees
        for column in batches.SHIP_RESULT_COLUMNS:
            mine, theirs = row[f"ship_{column}"], row[f"other_{column}"]
            if isinstance(mine, float):
                assert mine == pytest.approx(theirs, rel=1e-9, abs=1e-12), column
            else:
                assert mine == theirs, column
        assert row["ship_peak_bow_sinkage_m"] > row["ship_steady_bow_sinkage_m"] > 0.0
        assert row["ship_peak_trim_bow_down_deg"] == pytest.approx(
            -row["ship_peak_trim_stern_down_deg"], rel=1e-9)
    closer, farther = result["cases"]
    assert closer["ship_peak_sinkage_lcf_m"] > farther["ship_peak_sinkage_lcf_m"]
    assert closer["ship_verdict"] is None
    assert farther["ship_verdict"] == ("pass" if farther["ship_min_ukc_m"] >= 3.65 else "fail")
    table = result_rows(batch_results_csv(result))
    assert list(table[0]) == list(RESULT_COLUMNS)
    assert float(table[1]["ship_min_ukc_m"]) == farther["ship_min_ukc_m"]
    assert table[0]["cached"] == "false" and table[0]["ship_verdict"] == ""


# --- the job -----------------------------------------------------------------------------------

@pytest.fixture
def engine(database_url):
    upgrade_database(database_url)
    return get_engine(Settings(database_url=database_url))


def new_job(engine, payload) -> str:
    with session_scope(engine) as session:
        return repository.create_job(session, "batch", payload).id


def context(engine, job_id, payload, reports, attempt=1) -> JobContext:
    return JobContext(job_id=job_id, kind="batch", payload=payload, attempt=attempt,
                      api_key_id=None, engine=engine,
                      report=lambda fraction, message: reports.append((fraction, message)))


def stored_encounters(engine) -> list[Encounter]:
    with session_scope(engine) as session:
        return list(session.scalars(select(Encounter).order_by(Encounter.created_at)))


def test_batch_task_stores_encounters_once_and_reuses_the_cache(engine, monkeypatch):
    before = encounter_through_cache(lambda: session_scope(engine),
                                     EncounterRequest.model_validate(case(separation_m=80.0)))
    text = csv_text("A,wigley,8,B,wigley,8,head_on,60,10,1",
                    "A,wigley,8,B,wigley,8,head_on,80,10,1",       # stored before: cached
                    "A,wigley,nope,B,wigley,8,head_on,60,10,1",    # invalid at submission
                    "A,no_such_hull,8,B,wigley,8,head_on,60,10,1",  # invalid by the solver
                    "A,ship_id:missing,8,B,wigley,8,head_on,60,10,1",
                    "A,wigley,8,B,wigley,8,head_on,95,10,1")       # fails (patched)
    payload = parse_batch_csv(text).payload()
    job_id = new_job(engine, payload)
    real = batch_tasks.encounter_through_cache

    def flaky(session_factory, request, **kwargs):
        if request.separation_m == 95.0:
            raise RuntimeError("the solver fell over")
        return real(session_factory, request, **kwargs)

    monkeypatch.setattr(batch_tasks, "encounter_through_cache", flaky)
    reports: list = []
    result = batch_tasks.run_batch(context(engine, job_id, payload, reports))
    rows = {r["row"]: r for r in result["cases"]}
    assert {row: r["status"] for row, r in rows.items()} == {
        2: "done", 3: "done", 4: "invalid", 5: "invalid", 6: "invalid", 7: "failed"}
    assert (rows[4]["field"], rows[5]["field"], rows[6]["field"]) == \
        ("ship_speed_kn", "ship_hull", "ship_hull")
    assert "missing" in rows[6]["reason"] and "fell over" in rows[7]["reason"]
    assert rows[2]["cached"] is False and rows[3]["cached"] is True
    assert rows[3]["encounter_id"] == before[0]["id"]
    assert result["summary"] == {"total": 6, "done": 2, "invalid": 3, "failed": 1, "cached": 1}
    assert reports[0] == (1 / 6, "1 of 6 cases") and reports[-1] == (1.0, "6 of 6 cases")
    assert len(reports) == 6 and [f for f, _ in reports] == sorted(f for f, _ in reports)
    stored = stored_encounters(engine)
    assert len(stored) == 2
    assert {e.id: e.job_id for e in stored} == {before[0]["id"]: None,
                                                rows[2]["encounter_id"]: job_id}
    # a second attempt (the worker died after the first) stores nothing new
    again = batch_tasks.run_batch(context(engine, job_id, payload, [], attempt=2))
    assert [e.id for e in stored_encounters(engine)] == [e.id for e in stored]
    again_rows = {r["row"]: r for r in again["cases"]}
    assert again_rows[2]["cached"] is True
    assert again_rows[2]["encounter_id"] == rows[2]["encounter_id"]
    assert again_rows[2]["ship_peak_bow_sinkage_m"] == rows[2]["ship_peak_bow_sinkage_m"]
    assert again["summary"]["cached"] == 2


def test_batch_task_stops_when_cancelled(engine):
    payload = parse_batch_json([case(separation_m=s) for s in (60.0, 70.0, 80.0)]).payload()
    job_id = new_job(engine, payload)

    def report(fraction, message):
        if fraction > 0.3:
            raise JobCancelled()

    ctx = JobContext(job_id=job_id, kind="batch", payload=payload, attempt=1, api_key_id=None,
                     engine=engine, report=report)
    with pytest.raises(JobCancelled):
        batch_tasks.run_batch(ctx)
    with session_scope(engine) as session:
        assert session.scalar(select(func.count()).select_from(Encounter)) == 1


# --- the API -----------------------------------------------------------------------------------

KEYS = {"X-API-Key": "c-key"}


@pytest.fixture
def api(database_url, tmp_path):
    client = make_client(database_url, tmp_path, api_keys="r-key:read,c-key:compute",
                         log_level="warning")
    from app.api.routes import batches as batches_route

    if not any(getattr(r, "path", "") == "/v1/batches" for r in client.app.routes):
        client.app.include_router(batches_route.router)
    return client


def run_one_job(client) -> None:
    from app.jobs.worker import run_worker

    stop = threading.Event()
    thread = threading.Thread(target=run_worker, args=(client.app.state.settings, stop),
                              kwargs={"max_jobs": 1}, daemon=True)
    thread.start()
    thread.join(1800)  # a hang guard, not a speed limit
    stop.set()
    thread.join(5)
    assert not thread.is_alive(), "the worker did not run the job"


def test_post_csv_batch_run_by_a_worker_then_json_and_csv_results(api):
    text = csv_text("Alpha,wigley,8,Bravo,wigley,8,head_on,60,10,1",
                    "Alpha,wigley,8,Bravo,wigley,8,overtaking,60,10,1",
                    "Alpha,wigley,8,Bravo,wigley,6,overtaking,70,10,")
    posted = api.post("/v1/batches", content=text.encode(),
                      headers={**KEYS, "Content-Type": "text/csv; charset=utf-8"})
    assert posted.status_code == 202, posted.text
    job = posted.json()
    assert job["kind"] == "batch" and job["status"] == "queued"
    assert (job["cases"], job["valid_cases"], job["invalid_rows"]) == (3, 3, [])
    assert posted.headers["location"] == f"/v1/batches/{job['id']}" == job["result_ref"]
    early = api.get(f"/v1/batches/{job['id']}?format=csv", headers=KEYS)
    assert early.status_code == 409 and early.json()["detail"][0]["type"] == "not_ready"
    assert api.get(f"/v1/batches/{job['id']}", headers=KEYS).json()["result"] is None
    run_one_job(api)
    got = api.get(f"/v1/batches/{job['id']}", headers={"X-API-Key": "r-key"})
    assert got.status_code == 200
    body = got.json()
    assert body["status"] == "done" and body["progress"] == 1.0
    assert body["message"] == "done" and body["result_ref"] == job["result_ref"]
    assert body["result"]["summary"] == {"total": 3, "done": 2, "invalid": 1, "failed": 0,
                                         "cached": 0}
    first = body["result"]["cases"][0]
    single = api.post("/v1/encounters", json=case(required_ukc_m=1.0), headers=KEYS)
    assert single.status_code == 200 and single.json()["cached"] is True
    assert single.json()["id"] == first["encounter_id"]
    assert first["ship_peak_bow_sinkage_m"] == \
        single.json()["ships"][0]["peak"]["bow_sinkage_m"]["value_m"]
    assert first["ship_verdict"] == "pass" and body["result"]["cases"][2]["ship_verdict"] is None
    as_csv = api.get(f"/v1/batches/{job['id']}", headers={"X-API-Key": "r-key",
                                                          "Accept": "text/csv"})
    assert as_csv.headers["content-type"].startswith("text/csv")
    assert api.get(f"/v1/batches/{job['id']}?format=csv", headers=KEYS).text == as_csv.text
    table = result_rows(as_csv.text)
    assert [r["status"] for r in table] == ["done", "invalid", "done"]
    assert table[1]["field"] == "other_speed_kn" and table[1]["row"] == "3"
    assert float(table[0]["other_min_ukc_m"]) == first["other_min_ukc_m"]
    stored = api.get(f"/v1/encounters/{first['encounter_id']}", headers=KEYS).json()
    assert stored["ships"][1]["min_ukc_m"] == first["other_min_ukc_m"]


def test_post_json_batch_with_only_invalid_cases_is_accepted(api):
    posted = api.post("/v1/batches", json={"cases": [case(separation_m=-1.0), {"ship": 3}]},
                      headers=KEYS)
    assert posted.status_code == 202, posted.text
    job = posted.json()
    assert (job["cases"], job["valid_cases"]) == (2, 0)
    assert [(r["row"], r["field"]) for r in job["invalid_rows"]] == [(1, "separation_m"),
                                                                       (2, "ship")]
    run_one_job(api)
    body = api.get(f"/v1/batches/{job['id']}", headers=KEYS).json()
    assert body["status"] == "done" and body["invalid_rows"] == job["invalid_rows"]
    assert body["result"]["summary"] == {"total": 2, "done": 0, "invalid": 2, "failed": 0,
                                         "cached": 0}


def test_batch_refusals(api):
    post = api.post
    assert post("/v1/batches", json=[case()]).status_code == 401
    assert post("/v1/batches", json=[case()], headers={"X-API-Key": "r-key"}).status_code == 403
    bad_header = post("/v1/batches", content=b"ship,speed\n1,2\n",
                      headers={**KEYS, "Content-Type": "text/csv"})
    assert bad_header.status_code == 422
    assert bad_header.json()["detail"][0]["field"] == "header"
    multipart = post("/v1/batches", files={"file": ("cases.csv", csv_text())}, headers=KEYS)
    assert multipart.status_code == 415 and "text/csv" in multipart.json()["detail"][0]["reason"]
    assert post("/v1/batches", content=b"{", headers={**KEYS, "Content-Type":
                                                      "application/json"}).status_code == 422
    assert post("/v1/batches?required_ukc_m=-2", json=[case()], headers=KEYS).status_code == 422
    missing = api.get("/v1/batches/no-such-batch", headers=KEYS)
    assert missing.status_code == 404 and missing.json()["detail"][0]["field"] == "batch_id"
    assert api.get("/v1/batches/x").status_code == 401
    schema = api.get("/openapi.json").json()
    operation = schema["paths"]["/v1/batches"]["post"]
    assert set(operation["requestBody"]["content"]) == {"application/json", "text/csv"}
    assert "outer_depth_m" in operation["description"]


# --- the command line --------------------------------------------------------------------------

def ukc(*args, env=None):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], capture_output=True,
                          text=True, timeout=1800, env=env)  # a hang guard only


def test_cli_batch_locally(tmp_path):
    cases_csv, out = tmp_path / "cases.csv", tmp_path / "results.csv"
    cases_csv.write_text(csv_text("Alpha,wigley,8,Bravo,wigley,8,head_on,60,10,1",
                                  "Alpha,wigley,8,Bravo,wigley,6,overtaking,70,10,"))
    run = ukc("batch", str(cases_csv), "-o", str(out))
    assert run.returncode == 0, run.stderr
    assert run.stderr.strip() == "2 cases: 2 done (0 cached), 0 invalid, 0 failed"
    table = result_rows(out.read_text())
    single = solve_encounter(EncounterRequest.model_validate(case(required_ukc_m=1.0)))
    assert float(table[0]["ship_peak_sinkage_lcf_m"]) == single.ships[0].peak.sinkage_lcf_m.value_m
    assert table[0]["ship_verdict"] == "pass" and table[0]["encounter_id"] == ""
    with cases_csv.open("a") as handle:
        handle.write("Alpha,wigley,8,Bravo,wigley,8,overtaking,60,10,\n")
    run = ukc("batch", str(cases_csv))
    assert run.returncode == 1
    assert run.stderr.strip() == "3 cases: 2 done (0 cached), 1 invalid, 0 failed"
    assert [r["status"] for r in result_rows(run.stdout)] == ["done", "done", "invalid"]
    cases_csv.write_text("ship,speed\n1,2\n")
    run = ukc("batch", str(cases_csv), "-o", str(out))
    assert run.returncode == 2 and run.stderr.startswith("error: header: unknown column")
    assert ukc("batch", str(tmp_path / "absent.csv")).returncode == 2


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_cli_batch_against_a_running_service(api, tmp_path):
    import uvicorn

    from app.jobs.worker import run_worker

    port = free_port()
    server = uvicorn.Server(uvicorn.Config(api.app, host="127.0.0.1", port=port,
                                           log_level="warning", lifespan="off"))
    serving = threading.Thread(target=server.run, daemon=True)
    serving.start()
    stop = threading.Event()
    working = threading.Thread(target=run_worker, args=(api.app.state.settings, stop),
                               daemon=True)
    working.start()
    try:
        deadline = time.monotonic() + 20
        while not server.started and time.monotonic() < deadline:
            time.sleep(0.05)
        cases_csv, out = tmp_path / "cases.csv", tmp_path / "results.csv"
        cases_csv.write_text(csv_text("Alpha,wigley,8,Bravo,wigley,8,head_on,60,10,1",
                                      "Alpha,wigley,8,Bravo,wigley,8,overtaking,60,10,"))
        env = {**os.environ, "UKC_API_KEY": "c-key"}
        run = ukc("batch", str(cases_csv), "-o", str(out), "--url",
                  f"http://127.0.0.1:{port}", env=env)
        assert run.returncode == 1, run.stderr
        assert run.stderr.strip() == "2 cases: 1 done (0 cached), 1 invalid, 0 failed"
        table = result_rows(out.read_text())
        assert [r["status"] for r in table] == ["done", "invalid"] and table[0]["encounter_id"]
        local = ukc("batch", str(cases_csv))
        remote_row, local_row = table[0], result_rows(local.stdout)[0]
        for column in RESULT_COLUMNS:
            if column not in ("encounter_id", "cached"):
                assert remote_row[column] == local_row[column], column
        run = ukc("batch", str(cases_csv), "--url", f"http://127.0.0.1:{port}",
                  env={**os.environ, "UKC_API_KEY": "r-key"})
        assert run.returncode == 2 and "403" in run.stderr
    finally:
        stop.set()
        server.should_exit = True
        working.join(10)
        serving.join(10)
