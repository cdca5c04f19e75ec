"""Large job results out of the job row (issue 16 item 11): ``job_results`` chunks written with
the job's final status, the job row keeping a small summary, batch results paged
(``?limit=&offset=``, only the chunks holding the page read) and streamed as CSV, a wave run's
netCDF file streamed as bytes, results of earlier releases (whole in ``jobs.result``) still
served, and the downgrade folding the parts back into the job row."""

from __future__ import annotations

import base64
import csv
import io
import os

import orjson
import pytest
from sqlalchemy import func, select, text

from app.db import repository
from app.db.engine import make_engine, session_scope
from app.db.migrate import downgrade_database, upgrade_database
from app.jobs import tasks as tasks_module
from app.jobs.runner import run_job
from app.models import Job, JobResult
from app.services import job_results
from app.services.batches import RESULT_COLUMNS, batch_results_csv
from tests.conftest import make_client
from tests.test_batches import KEYS, case, run_one_job

READ = {"X-API-Key": "r-key"}


@pytest.fixture
def api(database_url, tmp_path, monkeypatch):
    """A service whose batch results are stored 2 cases to a chunk (several chunks from a few
    quick cases)."""
    monkeypatch.setattr(job_results, "RECORDS_PER_CHUNK", 2)
    return make_client(database_url, tmp_path, api_keys="r-key:read,c-key:compute",
                       log_level="warning")


def _done_batch(api, n: int = 5) -> str:
    cases = [case(separation_m=60.0 + 5.0 * i) for i in range(n - 1)]
    cases.append(case(separation_m=-1.0))                      # invalid at submission
    posted = api.post("/v1/batches", json={"cases": cases, "required_ukc_m": 1.0},
                      headers=KEYS)
    assert posted.status_code == 202, posted.text
    run_one_job(api)
    return posted.json()["id"]


def test_batch_results_are_stored_apart_paged_and_streamed(api, monkeypatch):
    job_id = _done_batch(api)
    engine = api.app.state.engine
    with session_scope(engine) as session:
        job = repository.get_job_with_result(session, job_id, "batch")
        assert set(job.result) == {"summary", job_results.PARTS_KEY}
        assert job.result["summary"]["total"] == 5
        chunks = session.execute(select(JobResult.part, JobResult.seq, JobResult.items)
                                 .where(JobResult.job_id == job_id)
                                 .order_by(JobResult.seq)).all()
        assert chunks == [("cases", 0, 2), ("cases", 1, 2), ("cases", 2, 1)]
        row_bytes = len(orjson.dumps(job.result))
    assert row_bytes < 1000                            # the job row holds a summary only

    whole = api.get(f"/v1/batches/{job_id}", headers=READ)
    assert whole.status_code == 200 and whole.headers["content-type"] == "application/json"
    body = whole.json()
    cases = body["result"]["cases"]
    assert [c["row"] for c in cases] == [1, 2, 3, 4, 5]
    assert body["result"]["page"] == {"offset": 0, "limit": 5000, "returned": 5, "total": 5,
                                      "next": None}
    assert [c["status"] for c in cases] == ["done"] * 4 + ["invalid"]
    assert cases[4]["field"] == "separation_m"

    # a page reads the chunks holding it, and no other (consecutive ones in one query)
    read = []
    original = repository.job_result_chunks

    def spy(session, job, part, first, last):
        read.append((first, last))
        return original(session, job, part, first, last)

    monkeypatch.setattr(repository, "job_result_chunks", spy)
    page = api.get(f"/v1/batches/{job_id}?offset=1&limit=2", headers=READ).json()
    assert read == [(0, 1)]
    assert page["result"]["cases"] == cases[1:3]
    assert page["result"]["page"] == {"offset": 1, "limit": 2, "returned": 2, "total": 5,
                                      "next": f"/v1/batches/{job_id}?offset=3&limit=2"}
    assert page["result"]["summary"] == body["result"]["summary"]
    assert {k: v for k, v in page.items() if k != "result"} == \
        {k: v for k, v in body.items() if k != "result"}
    read.clear()
    last = api.get(page["result"]["page"]["next"].replace("limit=2", "limit=9"),
                   headers=READ).json()["result"]
    assert read == [(1, 2)] and last["cases"] == cases[3:] and last["page"]["next"] \
        is None
    beyond = api.get(f"/v1/batches/{job_id}?offset=7", headers=READ).json()["result"]
    assert beyond["cases"] == [] and beyond["page"]["returned"] == 0

    as_csv = api.get(f"/v1/batches/{job_id}?format=csv", headers=READ)
    assert as_csv.status_code == 200 and as_csv.headers["content-type"].startswith("text/csv")
    assert as_csv.text == batch_results_csv({"cases": cases})
    rows = list(csv.DictReader(io.StringIO(as_csv.text)))
    assert list(rows[0]) == list(RESULT_COLUMNS) and len(rows) == 5


@pytest.mark.parametrize(("query", "field"), [("limit=0", "limit"), ("offset=-1", "offset"),
                                              ("limit=5001", "limit")])
def test_batch_page_refusals(api, query, field):
    answer = api.get(f"/v1/batches/no-such-batch?{query}", headers=READ)
    assert answer.status_code == 422 and answer.json()["detail"][0]["field"] == field


def test_results_stored_whole_by_an_earlier_release_are_still_served(api):
    """A done batch and a wave run whose results sit whole in ``jobs.result`` (the releases
    before ``job_results``): the same answers, pages and downloads."""
    engine = api.app.state.engine
    rows = [{**dict.fromkeys(RESULT_COLUMNS), "row": i + 1, "status": "done", "warnings": []}
            for i in range(3)]
    netcdf = os.urandom(3000)
    with session_scope(engine) as session:
        batch = repository.create_job(session, "batch", {"cases": [], "invalid_rows": []})
        wave = repository.create_job(session, "panel_run", {"problem": "waves"})
        batch.status = wave.status = "done"
        batch.result = {"cases": rows, "summary": {"total": 3, "done": 3, "invalid": 0,
                                                   "failed": 0, "cached": 0}}
        wave.result = {"problem": "waves", "summary": {"omega_rad_s": [1.0]},
                       "netcdf_base64": base64.b64encode(netcdf).decode()}
        batch_id, wave_id = batch.id, wave.id
    page = api.get(f"/v1/batches/{batch_id}?offset=1&limit=1", headers=READ).json()["result"]
    assert page["cases"] == rows[1:2] and page["page"]["total"] == 3
    assert api.get(f"/v1/batches/{batch_id}?format=csv", headers=READ).text == \
        batch_results_csv({"cases": rows})
    result = api.get(f"/v1/panel-runs/{wave_id}", headers=READ).json()["result"]
    assert "netcdf_base64" not in result
    assert result["dataset_ref"] == f"/v1/panel-runs/{wave_id}/dataset.nc"
    download = api.get(result["dataset_ref"], headers=READ)
    assert download.status_code == 200 and download.content == netcdf


def _fake_wave_run(engine, monkeypatch, netcdf: bytes) -> tuple[str, dict]:
    """A ``panel_run`` job finished by the real runner with a task standing in for the solver
    (its result shaped as :func:`app.services.panel_waves.run_wave_problem`'s)."""
    document = {"problem": "waves", "summary": {"omega_rad_s": [0.5, 0.6], "rao": None},
                "panels": {"bodies": 96, "per_band": [900]}, "solve_s": 1.5,
                "wave_pattern": {"fields": [[{"real": [0.1] * 5000}]]}, "warnings": []}

    def task(ctx):
        return {**document, "netcdf_base64": base64.b64encode(netcdf).decode("ascii")}

    monkeypatch.setitem(tasks_module.TASKS, "panel_run", task)
    with session_scope(engine) as session:
        job_id = repository.create_job(session, "panel_run", {"problem": "waves"}).id
    assert run_job(engine, job_id, "test-worker") == "done"
    return job_id, document


def test_a_wave_runs_dataset_is_streamed_as_bytes(api, monkeypatch):
    engine = api.app.state.engine
    netcdf = os.urandom(2 * job_results.CHUNK_BYTES + 12345)
    job_id, document = _fake_wave_run(engine, monkeypatch, netcdf)
    with session_scope(engine) as session:
        job = repository.get_job_with_result(session, job_id)
        assert {k: v for k, v in job.result.items() if k != job_results.PARTS_KEY} == \
            {"problem": "waves", "panels": document["panels"], "solve_s": 1.5}
        index = job.result[job_results.PARTS_KEY]
        assert index["dataset.nc"] == {"media_type": "application/x-netcdf",
                                       "size_bytes": len(netcdf), "items": None, "chunks": 3}
        assert index["document"]["chunks"] == 1
    download = api.get(f"/v1/panel-runs/{job_id}/dataset.nc", headers=READ)
    assert download.status_code == 200
    assert download.headers["content-type"] == "application/x-netcdf"
    assert download.headers["content-length"] == str(len(netcdf))
    assert download.content == netcdf
    body = api.get(f"/v1/panel-runs/{job_id}", headers=READ)
    assert body.status_code == 200
    got = body.json()
    assert got["status"] == "done" and got["problem"] == "waves" and got["cached"] is False
    assert got["result"] == {**document, "dataset_ref": f"/v1/panel-runs/{job_id}/dataset.nc"}
    # a re-run replaces the parts, it does not add to them
    with session_scope(engine) as session:
        session.get(Job, job_id).status = "queued"
    assert run_job(engine, job_id, "test-worker") == "done"
    with session_scope(engine) as session:
        assert session.scalar(select(func.count()).select_from(JobResult)
                              .where(JobResult.job_id == job_id)) == 4


def test_downgrade_folds_the_parts_back_into_the_job_row(database_url, monkeypatch):
    upgrade_database(database_url)
    engine = make_engine(database_url)
    try:
        netcdf = os.urandom(5000)
        job_id, document = _fake_wave_run(engine, monkeypatch, netcdf)
        with session_scope(engine) as session:
            batch = repository.create_job(session, "batch", {})
            batch_id = batch.id
        monkeypatch.setitem(tasks_module.TASKS, "batch", lambda ctx: {
            "cases": [{"row": 1, "status": "done"}, {"row": 2, "status": "invalid"}],
            "summary": {"total": 2}})
        assert run_job(engine, batch_id, "test-worker") == "done"
    finally:
        engine.dispose()
    downgrade_database(database_url, "0005")
    engine = make_engine(database_url)
    try:
        with engine.connect() as connection:
            rows = dict(connection.execute(text("SELECT id, result FROM jobs")).all())
    finally:
        engine.dispose()
    folded = {key: orjson.loads(value) if isinstance(value, str) else value
              for key, value in rows.items()}
    assert folded[batch_id] == {"cases": [{"row": 1, "status": "done"},
                                          {"row": 2, "status": "invalid"}],
                                "summary": {"total": 2}}
    assert folded[job_id] == {**document,
                              "netcdf_base64": base64.b64encode(netcdf).decode("ascii")}
    upgrade_database(database_url)
