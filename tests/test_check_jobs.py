"""Large point checks run as jobs (``POST /v1/ukc-checks`` answered 202), as transits do: the
estimate against the checks the searches really make, the job run by the real worker path and
stored where an inline check is, the request budget that turns an inline check into a job
whatever the estimate said, and ``ukc check --url`` against a real ``ukc serve``."""

from __future__ import annotations

import copy
import dataclasses
import json
import urllib.request

import pytest

from app.schemas.ukc import UKC_CHECK_EXAMPLE, UKC_CHECK_EXAMPLE_DETAILED, UkcCheckRequest
from app.services.ukc import SECTION_TABLE_WORK, build_case, compute_check, estimated_work
from solver.ukc import max_draft, max_speed, search_evaluations, speed_table
from tests.conftest import make_client
from tests.test_batches import run_one_job
from tests.test_transit_jobs import SMALL_BOUND, WINDOW, cli_against_serve, without_volatile

PASSING = copy.deepcopy(UKC_CHECK_EXAMPLE_DETAILED)
"""A passing ship in a dredged channel with every search: about 35 encounters, seconds."""


@pytest.fixture
def jobs_client(database_url, tmp_path):
    return make_client(database_url, tmp_path, queue_url=f"sqlite:///{tmp_path / 'queue.db'}",
                       transit_inline_max_work=SMALL_BOUND, log_level="warning")


def _counted_evaluations(body: dict) -> int:
    case, _ = build_case(UkcCheckRequest.model_validate_json(json.dumps(body)))
    count = [1]  # the check itself

    def step() -> None:
        count[0] += 1
    max_speed(case, on_evaluation=step)
    max_draft(case, on_evaluation=step)
    speed_table(case, on_evaluation=step)
    return count[0]


@pytest.mark.parametrize("body", [UKC_CHECK_EXAMPLE, PASSING], ids=["waves", "passing"])
def test_the_estimate_counts_the_checks_the_searches_make(body):
    request = UkcCheckRequest.model_validate_json(json.dumps(body))
    case, _ = build_case(request)
    estimate = search_evaluations(case.site.depth_m, case.ship.speed_m_s,
                                  case.waves is not None)
    made = _counted_evaluations(body)
    assert 0.7 * made <= estimate <= 1.3 * made, (estimate, made)


def test_the_estimate_sends_a_passing_ship_in_a_trench_to_a_job_and_a_plain_check_inline():
    default = make_settings_default("check_inline_max_work")
    plain = estimated_work(UkcCheckRequest.model_validate_json(json.dumps(UKC_CHECK_EXAMPLE)))
    passing = estimated_work(UkcCheckRequest.model_validate_json(json.dumps(PASSING)))
    assert plain < default < passing
    alone = {**copy.deepcopy(PASSING), "outputs": {"max_speed": False, "max_draft": False,
                                                   "speed_table": False}}
    one = estimated_work(UkcCheckRequest.model_validate_json(json.dumps(alone)))
    evaluations = search_evaluations(15.0, 8.0 * 1852 / 3600, True)
    assert one < default  # the searches are what makes it large:
    assert passing - SECTION_TABLE_WORK == pytest.approx(
        (one - SECTION_TABLE_WORK) * evaluations, rel=1e-12)


def make_settings_default(name: str) -> float:
    from app.core.config import Settings

    return Settings.model_fields[name].default


def test_a_large_check_is_a_job_run_by_a_worker_and_stored_like_an_inline_one(jobs_client):
    client = jobs_client
    posted = client.post("/v1/ukc-checks", json=PASSING)
    assert posted.status_code == 202, posted.text
    job = posted.json()
    assert job["kind"] == "ukc_check" and job["status"] == "queued" and job["cached"] is False
    assert posted.headers["location"] == f"/v1/ukc-checks/{job['id']}" == job["result_ref"]
    pending = client.get(f"/v1/ukc-checks/{job['id']}")
    assert pending.status_code == 202 and pending.json()["status"] == "queued"
    assert pending.headers["retry-after"]
    again = client.post("/v1/ukc-checks", json=PASSING)  # the same check, still queued
    assert again.status_code == 202 and again.json()["id"] == job["id"]
    assert again.json()["cached"] is True
    assert client.get("/v1/jobs", params={"kind": "ukc_check"}).json()["total"] == 1

    run_one_job(client)
    state = client.get(f"/v1/jobs/{job['id']}").json()
    assert state["status"] == "done" and state["progress"] == 1.0, state
    done = client.get(f"/v1/ukc-checks/{job['id']}")
    assert done.status_code == 200, done.text
    answer = done.json()
    assert answer["id"] == job["id"] and answer["allowances"]["squat"]["method"] == "envelope"
    assert answer["max_speed_kn"] is not None and len(answer["speed_table"]) >= 5
    inline = compute_check(UkcCheckRequest.model_validate_json(json.dumps(PASSING)))
    assert without_volatile(answer) == without_volatile(inline)
    cached = client.post("/v1/ukc-checks", json=PASSING)
    assert cached.status_code == 200 and cached.json()["cached"] is True
    assert cached.json()["id"] == job["id"]
    assert client.get("/v1/ukc-checks").json()["total"] == 1


def test_a_check_past_the_request_budget_is_queued_not_lost(database_url, tmp_path):
    client = make_client(database_url, tmp_path, inline_budget_s=1e-9,
                         queue_url=f"sqlite:///{tmp_path / 'queue.db'}", log_level="warning")
    posted = client.post("/v1/ukc-checks", json=UKC_CHECK_EXAMPLE, params={"mode": "inline"})
    assert posted.status_code == 202, posted.text  # past the budget at its second step
    assert client.get("/v1/ukc-checks").json()["total"] == 0  # nothing half-stored
    run_one_job(client)
    done = client.get(f"/v1/ukc-checks/{posted.json()['id']}")
    assert done.status_code == 200 and done.json()["verdict"] == "go"
    calm = {k: v for k, v in UKC_CHECK_EXAMPLE.items() if k != "waves"}
    one_step = client.post("/v1/ukc-checks", json={**calm, "outputs": {
        "max_speed": False, "max_draft": False, "speed_table": False}})
    assert one_step.status_code == 201  # one step: never past the budget


def test_mode_job_queues_a_small_check_and_input_it_would_refuse_is_a_422(jobs_client):
    client = jobs_client
    queued = client.post("/v1/ukc-checks", json=UKC_CHECK_EXAMPLE, params={"mode": "job"})
    assert queued.status_code == 202 and queued.json()["kind"] == "ukc_check"
    dry = copy.deepcopy(UKC_CHECK_EXAMPLE)
    dry["water"] = {**dry["water"], "charted_depth_m": 2.0, "water_level_m": -3.0}
    refused = client.post("/v1/ukc-checks", json=dry, params={"mode": "job"})
    assert refused.status_code == 422, refused.text
    assert refused.json()["detail"][0]["field"].startswith("water")
    assert client.get("/v1/jobs", params={"kind": "ukc_check"}).json()["total"] == 1
    bad = client.post("/v1/ukc-checks", json=UKC_CHECK_EXAMPLE, params={"mode": "later"})
    assert bad.status_code == 422 and bad.json()["detail"][0]["field"] == "mode"


@pytest.mark.parametrize("path, body, computation", [
    ("/v1/ukc-checks", PASSING, "CHECK"), ("/v1/transits", WINDOW, "TRANSIT")],
    ids=["check", "transit"])
def test_a_failed_job_is_a_409_naming_its_error(jobs_client, monkeypatch, path, body,
                                                computation):
    client = jobs_client
    job = client.post(path, json=body).json()
    from app.jobs import ukc_tasks

    def broken(*args, **kwargs):
        raise RuntimeError("solver exploded")

    monkeypatch.setattr(ukc_tasks, computation, dataclasses.replace(
        getattr(ukc_tasks, computation), compute=broken))
    with client.app.state.engine.begin() as connection:  # one attempt only
        connection.exec_driver_sql("UPDATE jobs SET max_attempts = 1")
    run_one_job(client)
    failed = client.get(f"{path}/{job['id']}")
    assert failed.status_code == 409, failed.text
    detail = failed.json()["detail"][0]
    assert detail["type"] == "job_failed" and "solver exploded" in detail["reason"]
    assert detail["field"] == ("check_id" if computation == "CHECK" else "transit_id")


@pytest.mark.slow
def test_cli_check_against_a_server_follows_the_job_to_the_answer(tmp_path):
    with cli_against_serve(tmp_path, "check") as (run, request, url):
        request.write_text(json.dumps(PASSING))
        go = run("--json")
        assert go.returncode == 0, go.stderr
        answer = json.loads(go.stdout)
        assert answer["verdict"] == "go" and answer["max_speed_kn"] is not None
        jobs = json.loads(urllib.request.urlopen(f"{url}/v1/jobs?kind=ukc_check").read())
        assert jobs["total"] == 1 and jobs["items"][0]["id"] == answer["id"]
        assert jobs["items"][0]["status"] == "done"
        again = run()  # now from the cache
        assert again.returncode == 0 and "GO" in again.stdout
