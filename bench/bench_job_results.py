"""Benchmark: a 5,000-case batch result read back (run by hand:
``python bench/bench_job_results.py [repeats] [database_url]``; default a SQLite file in a
temporary directory, the embedded default).

Run it on this code and on the code before issue 16 item 11 (e.g. ``git archive <commit> |
tar -x -C /tmp/before`` then ``PYTHONPATH=/tmp/before python bench/bench_job_results.py``) to
compare: the script uses only what both have.  A done batch of 5,000 case rows (each the flat
row of a real solved encounter, ``done_case_row``) and its payload (the 5,000 validated case
requests, as a real submission stores them) is finished by the real runner (``run_job``, the
task standing in for the solver), so it is stored as that code stores it: whole in
``jobs.result`` before, a summary in the row and the rows in ``job_results`` chunks after.
Printed:

- the size of the job row's ``result`` and ``payload`` columns;
- bytes fetched from the database per GET: before, the whole ``result`` and ``payload``
  (the route loaded both); after, the summary plus the chunks read (counted at
  ``repository.job_result_chunks``; the payload is not fetched, its case count and refused rows
  are read inside the database);
- time per GET through the ASGI app (TestClient): min and median of the repeats
  (``bench/timing.py``), for one page (``?limit=100&offset=2500``: ignored before, which had
  no pages and answered every row), the whole JSON and the CSV.
"""

from __future__ import annotations

import importlib.util
import sys
import tempfile
from pathlib import Path

from fastapi.testclient import TestClient
from sqlalchemy import text
from timing import timings

from app.core.config import Settings
from app.db import repository
from app.db.engine import session_scope
from app.db.migrate import upgrade_database
from app.jobs import tasks as tasks_module
from app.jobs.runner import run_job
from app.main import create_app
from app.schemas.encounter import EncounterRequest
from app.services.batches import done_case_row, summarise
from app.services.encounters import solve_encounter

CASES = 5000
PAGE = "?limit=100&offset=2500"
CASE = {"ship": {"name": "Alpha", "hull": {"library": "gourlay_containership"},
                 "speed_kn": 12.0},
        "other": {"name": "Bravo", "hull": {"library": "gourlay_bulk_carrier"},
                  "speed_kn": 10.0},
        "water": {"depth_m": 16.0}, "kind": "head_on", "separation_m": 200.0,
        "required_ukc_m": 1.0}


def _documents() -> tuple[dict, dict]:
    request = EncounterRequest.model_validate(CASE)
    answer = solve_encounter(request).model_dump()
    answer["id"] = "00000000-0000-4000-8000-000000000000"
    rows = [done_case_row(i + 1, answer, cached=bool(i % 2)) for i in range(CASES)]
    payload = {"source": "json", "cases": [{"row": i + 1, "request": request.model_dump(
        mode="json")} for i in range(CASES)], "invalid_rows": []}
    return {"cases": rows, "summary": summarise(rows)}, payload


def main(repeats: int = 15, database_url: str | None = None) -> None:
    after = importlib.util.find_spec("app.services.job_results") is not None
    directory = Path(tempfile.mkdtemp(prefix="ukc-bench-results-"))
    url = database_url or f"sqlite:///{directory / 'bench.db'}"
    upgrade_database(url)
    client = TestClient(create_app(Settings(database_url=url, data_dir=directory, api_keys="",
                                            rate_limit_per_minute=0, log_level="warning")))
    engine = client.app.state.engine
    result, payload = _documents()
    with session_scope(engine) as session:
        job_id = repository.create_job(session, "batch", payload).id
    tasks_module.TASKS["batch"] = lambda ctx: result
    assert run_job(engine, job_id, "bench") == "done"
    with engine.connect() as connection:
        result_bytes, payload_bytes = connection.execute(text(
            "SELECT length(CAST(result AS TEXT)), length(CAST(payload AS TEXT)) FROM jobs "
            "WHERE id = :id"), {"id": job_id}).one()

    read: list[int] = []
    if after:
        original = repository.job_result_chunks

        def counting(session, job, part, first, last):
            chunks = original(session, job, part, first, last)
            read.append(sum(len(c) for c in chunks))
            return chunks

        repository.job_result_chunks = counting
    code = "after (job_results)" if after else "before (whole result in the job row)"
    print(f"{CASES}-case batch, {url.split(':')[0]}, {code}, {repeats} repeats (min / median)")
    print(f"  jobs.result {result_bytes:,} B, jobs.payload {payload_bytes:,} B")
    for label, query in (("one page", PAGE), ("whole JSON", ""), ("CSV", "?format=csv")):
        read.clear()
        answer = client.get(f"/v1/batches/{job_id}{query}")
        assert answer.status_code == 200, answer.text
        fetched = result_bytes + (sum(read) if after else payload_bytes)
        fastest, median = timings(lambda query=query: client.get(
            f"/v1/batches/{job_id}{query}"), repeats)
        print(f"  GET {label:10s}: fetched from the database {fetched:>10,} B, answer "
              f"{len(answer.content):>10,} B, {fastest * 1e3:8.1f} / {median * 1e3:8.1f} ms")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 15,
         sys.argv[2] if len(sys.argv) > 2 else None)
