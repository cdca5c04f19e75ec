"""Per-tenant job quotas: queued and running jobs, and the cases in them, counted in the job
table; a submission beyond answers 429 with ``Retry-After`` naming the quota.  On SQLite and,
with ``UKC_TEST_POSTGRES_URL``, on PostgreSQL."""

from __future__ import annotations

import threading

import pytest

from tests.conftest import make_client
from tests.test_tenancy import KEYS, encounter, key, panel_run


def batch(*separations: float, invalid: int = 0) -> dict:
    bad = {**encounter(50.0), "separation_m": -1.0}
    return {"cases": [encounter(s) for s in separations] + [bad] * invalid}


def assert_quota_refusal(response, quota: str) -> None:
    assert response.status_code == 429, response.text
    assert int(response.headers["Retry-After"]) > 0
    detail = response.json()["detail"][0]
    assert detail["field"] == f"quota.{quota}" and detail["type"] == "quota_exceeded"
    assert f"UKC_QUOTA_{quota.upper()}" in detail["reason"] and "'acme'" in detail["reason"]


def test_the_job_quota_counts_a_tenants_queued_jobs(database_url, tmp_path):
    api = make_client(database_url, tmp_path, api_keys=KEYS, log_level="warning", quota_jobs=2)
    first = api.post("/v1/batches", headers=key("ca"), json=batch(60.0))
    assert first.status_code == 202
    assert api.post("/v1/panel-runs", headers=key("ca"), json=panel_run(61.0)).status_code == 202
    assert_quota_refusal(api.post("/v1/batches", headers=key("ca"), json=batch(62.0)), "jobs")
    assert_quota_refusal(api.post("/v1/panel-runs", headers=key("ca"), json=panel_run(63.0)),
                         "jobs")
    # the identical run already queued is answered, not counted again
    again = api.post("/v1/panel-runs", headers=key("ca"), json=panel_run(61.0))
    assert again.status_code == 202 and again.json()["cached"] is True
    # another tenant has its own quota
    assert api.post("/v1/batches", headers=key("cb"), json=batch(62.0)).status_code == 202
    # a cancelled job no longer counts
    assert api.delete(f"/v1/jobs/{first.json()['id']}", headers=key("ca")).status_code == 200
    assert api.post("/v1/batches", headers=key("ca"), json=batch(62.0)).status_code == 202
    assert api.get("/v1/jobs?status=queued", headers=key("ra")).json()["total"] == 2


def test_the_case_quota_counts_the_cases_of_queued_jobs(database_url, tmp_path):
    api = make_client(database_url, tmp_path, api_keys=KEYS, log_level="warning",
                      quota_cases=25)
    # only valid cases count: 3 here
    assert api.post("/v1/batches", headers=key("ca"),
                    json=batch(60.0, 61.0, 62.0, invalid=4)).status_code == 202
    assert api.post("/v1/panel-runs", headers=key("ca"),  # 21 positions
                    json=panel_run(63.0)).status_code == 202
    assert_quota_refusal(api.post("/v1/batches", headers=key("ca"), json=batch(64.0, 65.0)),
                         "cases")
    assert api.post("/v1/batches", headers=key("ca"), json=batch(64.0)).status_code == 202
    alone = api.post("/v1/batches", headers=key("cb"), json=batch(*map(float, range(30, 56))))
    assert alone.status_code == 422 and alone.json()["detail"][0]["field"] == "cases"
    assert api.post("/v1/batches", headers=key("cb"), json=batch(*map(float, range(30, 55)))
                    ).status_code == 202


def test_unlimited_quotas_and_an_open_service(database_url, tmp_path):
    api = make_client(database_url, tmp_path, log_level="warning", quota_jobs=0, quota_cases=0)
    for separation in range(30, 55):
        assert api.post("/v1/batches", json=batch(float(separation))).status_code == 202
    assert api.get("/v1/jobs").json()["total"] == 25


def test_the_quota_holds_for_concurrent_submissions_to_two_services(database_url, tmp_path):
    """Two service instances on one database, eight submissions at once: the count is taken in
    the job table under a per-tenant lock, so exactly the quota is accepted."""
    apis = [make_client(database_url, tmp_path, api_keys=KEYS, log_level="warning",
                        quota_jobs=3) for _ in range(2)]
    start = threading.Barrier(8)
    answers: list[int] = []

    def submit(index: int) -> None:
        start.wait(60)  # a hang guard
        response = apis[index % 2].post("/v1/batches", headers=key("ca"),
                                        json=batch(40.0 + index))
        answers.append(response.status_code)

    threads = [threading.Thread(target=submit, args=(i,)) for i in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(120)
    assert sorted(answers) == [202] * 3 + [429] * 5
    assert apis[0].get("/v1/jobs", headers=key("ra")).json()["total"] == 3


def test_the_default_quotas_are_generous():
    from app.core.config import Settings

    defaults = Settings()
    assert (defaults.quota_jobs, defaults.quota_cases) == (20, 20_000)


@pytest.mark.parametrize("value", [-1, "many"])
def test_quota_settings_are_checked(value):
    from pydantic import ValidationError

    from app.core.config import Settings

    with pytest.raises(ValidationError, match="quota_jobs"):
        Settings(quota_jobs=value)
