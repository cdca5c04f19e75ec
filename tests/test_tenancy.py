"""Tenancy: API keys belong to a tenant; what a tenant stores is listed, read and cancelled only
by it (another tenant gets 404, so ids do not leak), an admin sees every tenant's; the solve
cache stays shared.  On SQLite and, with ``UKC_TEST_POSTGRES_URL``, on PostgreSQL.

Keys: ``ra``/``ca`` read and compute keys of tenant ``acme``, ``rb``/``cb`` of ``bravo``,
``adm`` an admin of the default tenant (all from ``UKC_API_KEYS``, ``key:scope:tenant``).
"""

from __future__ import annotations

import copy
import threading

import pytest
from sqlalchemy import text

from app.api.deps import parse_api_keys
from app.db import repository
from app.db.engine import make_engine
from app.db.migrate import upgrade_database
from app.schemas.panel_run import PANEL_ENCOUNTER_EXAMPLE
from app.schemas.transit import TRANSIT_EXAMPLE
from tests.conftest import make_client

KEYS = "ra:read:acme,ca:compute:acme,rb:read:bravo,cb:compute:bravo,adm:admin"
OWN = {"acme": ("ra", "ca"), "bravo": ("rb", "cb")}
WRITER = {"acme": "ca", "bravo": "cb"}
OTHER = {"acme": "bravo", "bravo": "acme"}


def key(name: str) -> dict:
    return {"X-API-Key": name}


def encounter(separation_m: float) -> dict:
    return {"ship": {"name": "Alpha", "hull": {"library": "wigley"}, "speed_kn": 8.0},
            "other": {"name": "Bravo", "hull": {"library": "wigley"}, "speed_kn": 8.0},
            "water": {"depth_m": 10.0}, "kind": "head_on", "separation_m": separation_m}


def ukc_check(speed_kn: float) -> dict:
    return {"ship": {"name": "Box", "hull": {"library": "gourlay_containership"},
                     "speed_kn": speed_kn, "draft_fwd_m": 11.8, "draft_aft_m": 12.0},
            "water": {"depth_m": 15.5},
            "policy": {"net_ukc_m": 0.5}}


def transit(departure: str) -> dict:
    body = copy.deepcopy(TRANSIT_EXAMPLE)
    body.pop("window")
    body["departure"] = departure
    return body


def panel_run(separation_m: float) -> dict:
    return {**PANEL_ENCOUNTER_EXAMPLE, "separation_m": separation_m,
            "mesh": {"panels_length": 12, "panels_girth": 4}, "positions": 21}


@pytest.fixture
def api(database_url, tmp_path):
    return make_client(database_url, tmp_path, api_keys=KEYS, log_level="warning")


def store_one_of_each(client, tenant: str, variant: int) -> dict[str, str]:
    """Store a ship, an encounter, a UKC check, a transit, a batch and a panel run with the
    compute key of ``tenant``; their ids by resource."""
    headers = key(WRITER[tenant])
    made = {
        "ships": client.post("/v1/ships", headers=headers, json={
            "name": f"MV {tenant}", "hull": {"library": "wigley"}}),
        "encounters": client.post("/v1/encounters", headers=headers,
                                  json=encounter(50.0 + 10 * variant)),
        "ukc-checks": client.post("/v1/ukc-checks", headers=headers,
                                  json=ukc_check(8.0 + variant)),
        "transits": client.post("/v1/transits", headers=headers,
                                json=transit(f"2024-06-01T0{variant}:00:00Z")),
        "batches": client.post("/v1/batches", headers=headers, json={
            "cases": [encounter(100.0 + variant)]}),
        "panel-runs": client.post("/v1/panel-runs", headers=headers,
                                  json=panel_run(60.0 + 10 * variant)),
    }
    for resource, response in made.items():
        assert response.status_code in (201, 202), (tenant, resource, response.text)
        assert response.json().get("cached") in (None, False), (tenant, resource)
    return {resource: response.json()["id"] for resource, response in made.items()}


# (list route, listed ids) and (read route) of every resource; batches and panel runs are
# jobs, listed by /v1/jobs
LISTS = {"ships": "/v1/ships", "encounters": "/v1/encounters", "ukc-checks": "/v1/ukc-checks",
         "transits": "/v1/transits", "batches": "/v1/jobs?kind=batch",
         "panel-runs": "/v1/jobs?kind=panel_run"}
READS = {"ships": "/v1/ships/{id}", "encounters": "/v1/encounters/{id}",
         "ukc-checks": "/v1/ukc-checks/{id}", "transits": "/v1/transits/{id}",
         "batches": "/v1/batches/{id}", "panel-runs": "/v1/panel-runs/{id}"}
EXTRA_READS = {"jobs-of-batches": ("batches", "/v1/jobs/{id}"),
               "jobs-of-panel-runs": ("panel-runs", "/v1/jobs/{id}"),
               "encounter-csv": ("encounters", "/v1/encounters/{id}?format=csv"),
               "transit-csv": ("transits", "/v1/transits/{id}?format=csv")}


def test_each_tenant_lists_and_reads_only_its_own_and_an_admin_everything(api):
    ids = {"acme": store_one_of_each(api, "acme", 1), "bravo": store_one_of_each(api, "bravo", 2)}
    wrong = []
    for tenant, keys in OWN.items():
        other = OTHER[tenant]
        for name in (*keys, "adm"):
            sees_other = name == "adm"
            for resource, path in LISTS.items():
                listing = api.get(path, headers=key(name))
                assert listing.status_code == 200, (name, path, listing.text)
                listed = {item["id"] for item in listing.json()["items"]}
                if ids[tenant][resource] not in listed:
                    wrong.append(f"{name}: own {resource} missing from {path}")
                if (ids[other][resource] in listed) != sees_other:
                    wrong.append(f"{name}: {other}'s {resource} in {path}: "
                                 f"{ids[other][resource] in listed}")
                if not sees_other and listing.json()["total"] != len(listed):
                    wrong.append(f"{name}: {path} total counts other tenants' rows")
            reads = {resource: (resource, path) for resource, path in READS.items()}
            for label, (resource, path) in {**reads, **EXTRA_READS}.items():
                own = api.get(path.format(id=ids[tenant][resource]), headers=key(name))
                theirs = api.get(path.format(id=ids[other][resource]), headers=key(name))
                if own.status_code != 200:
                    wrong.append(f"{name}: own {label} -> {own.status_code}")
                if theirs.status_code != (200 if sees_other else 404):
                    wrong.append(f"{name}: {other}'s {label} -> {theirs.status_code}")
                elif not sees_other and theirs.json()["detail"][0]["type"] != "not_found":
                    wrong.append(f"{name}: {other}'s {label} answered {theirs.text}")
    assert wrong == []


def test_a_job_is_cancelled_only_by_its_tenant_or_an_admin(api):
    acme = api.post("/v1/batches", headers=key("ca"), json={"cases": [encounter(70.0)]}).json()
    bravo = api.post("/v1/batches", headers=key("cb"), json={"cases": [encounter(71.0)]}).json()
    assert (acme["tenant"], bravo["tenant"]) == ("acme", "bravo")
    listed = api.get("/v1/jobs", headers=key("adm")).json()["items"]
    assert {j["id"]: j["tenant"] for j in listed} == {acme["id"]: "acme", bravo["id"]: "bravo"}
    stolen = api.delete(f"/v1/jobs/{acme['id']}", headers=key("cb"))
    assert stolen.status_code == 404 and stolen.json()["detail"][0]["field"] == "job_id"
    assert api.delete(f"/v1/jobs/{acme['id']}", headers=key("ra")).status_code == 403
    assert api.get(f"/v1/jobs/{acme['id']}", headers=key("ra")).json()["status"] == "queued"
    own = api.delete(f"/v1/jobs/{acme['id']}", headers=key("ca"))
    assert own.status_code == 200 and own.json()["status"] == "cancelled"
    by_admin = api.delete(f"/v1/jobs/{bravo['id']}", headers=key("adm"))
    assert by_admin.status_code == 200 and by_admin.json()["status"] == "cancelled"
    assert api.get(f"/v1/batches/{bravo['id']}", headers=key("rb")).json()["status"] == \
        "cancelled"


@pytest.mark.parametrize("path, body", [("/v1/encounters", encounter(65.0)),
                                        ("/v1/ukc-checks", ukc_check(9.5)),
                                        ("/v1/transits", transit("2024-06-02T05:00:00Z"))])
def test_the_solve_cache_is_shared_and_a_cached_answer_joins_the_askers_list(api, path, body):
    first = api.post(path, headers=key("ca"), json=body)
    assert first.status_code == 201 and first.json()["cached"] is False
    assert api.get(path, headers=key("rb")).json()["total"] == 0
    second = api.post(path, headers=key("cb"), json=body)
    assert second.status_code == 200, second.text
    assert second.json()["cached"] is True and second.json()["id"] == first.json()["id"]
    for name in ("ra", "rb", "adm"):
        listing = api.get(path, headers=key(name)).json()
        assert [item["id"] for item in listing["items"]] == [first.json()["id"]], name
        assert listing["total"] == 1
        assert api.get(f"{path}/{first.json()['id']}", headers=key(name)).status_code == 200
    # asking again adds nothing: one row, one owner pair per tenant
    assert api.post(path, headers=key("cb"), json=body).json()["cached"] is True
    assert api.get(path, headers=key("adm")).json()["total"] == 1


def test_concurrent_cache_hits_of_new_tenants_are_all_answered_and_recorded_once(api):
    body = encounter(68.0)
    assert api.post("/v1/encounters", headers=key("ca"), json=body).status_code == 201
    start = threading.Barrier(6)
    answers: list[int] = []

    def ask(name: str) -> None:
        start.wait(60)  # a hang guard
        answers.append(api.post("/v1/encounters", headers=key(name), json=body).status_code)

    threads = [threading.Thread(target=ask, args=(name,)) for name in ("cb", "adm") * 3]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(120)
    assert answers == [200] * 6
    engine = make_engine(api.app.state.settings.resolved_database_url)
    try:
        with engine.connect() as connection:
            pairs = connection.execute(text(
                "SELECT tenant FROM encounter_owners ORDER BY tenant")).scalars().all()
    finally:
        engine.dispose()
    assert pairs == ["acme", "bravo", "default"]


def test_a_stored_ship_is_usable_by_id_only_by_its_tenant_or_an_admin(api):
    ship_id = api.post("/v1/ships", headers=key("ca"), json={
        "name": "MV Acme", "hull": {"library": "wigley"}}).json()["id"]
    body = {**encounter(75.0), "other": {"hull": {"ship_id": ship_id}, "speed_kn": 8.0}}
    theirs = api.post("/v1/encounters", headers=key("cb"), json=body)
    assert theirs.status_code == 422
    assert theirs.json()["detail"][0]["field"] == "other.hull.ship_id"
    squat = api.post("/v1/squat", headers=key("cb"), json={
        "ship": {"hull": {"ship_id": ship_id}, "speed_kn": 8.0}, "water": {"depth_m": 10.0}})
    assert squat.status_code == 422 and squat.json()["detail"][0]["field"] == "ship.hull.ship_id"
    check = api.post("/v1/ukc-checks", headers=key("cb"), json={
        **ukc_check(8.0), "ship": {"hull": {"ship_id": ship_id}, "speed_kn": 8.0}})
    assert check.status_code == 422 and check.json()["detail"][0]["field"] == \
        "ship.hull.ship_id"
    assert api.post("/v1/encounters", headers=key("ca"), json=body).status_code == 201
    assert api.post("/v1/encounters", headers=key("adm"), json={
        **body, "separation_m": 76.0}).status_code == 201


def test_a_batch_run_by_a_worker_stores_its_encounters_for_its_tenant(api):
    from app.jobs.worker import run_worker

    batch = api.post("/v1/batches", headers=key("cb"), json={
        "cases": [encounter(90.0), encounter(91.0)]}).json()
    stop = threading.Event()
    worker = threading.Thread(target=run_worker, args=(api.app.state.settings, stop),
                              kwargs={"max_jobs": 1}, daemon=True)
    worker.start()
    worker.join(600)  # a hang guard, not a speed limit
    stop.set()
    worker.join(5)
    assert not worker.is_alive(), "the worker did not run the batch"
    done = api.get(f"/v1/batches/{batch['id']}", headers=key("rb")).json()
    assert done["status"] == "done", done
    made = {row["encounter_id"] for row in done["result"]["cases"]}
    assert len(made) == 2
    assert {i["id"] for i in api.get("/v1/encounters", headers=key("rb")).json()["items"]} == made
    assert api.get("/v1/encounters", headers=key("ra")).json()["total"] == 0
    for encounter_id in made:
        assert api.get(f"/v1/encounters/{encounter_id}", headers=key("ra")).status_code == 404


def test_an_identical_panel_run_of_another_tenant_is_its_own_job(api):
    first = api.post("/v1/panel-runs", headers=key("ca"), json=panel_run(66.0)).json()
    again = api.post("/v1/panel-runs", headers=key("ca"), json=panel_run(66.0)).json()
    assert again["id"] == first["id"] and again["cached"] is True
    theirs = api.post("/v1/panel-runs", headers=key("cb"), json=panel_run(66.0))
    assert theirs.status_code == 202
    assert theirs.json()["id"] != first["id"] and theirs.json()["cached"] is False
    assert api.get(f"/v1/panel-runs/{theirs.json()['id']}", headers=key("ra")).status_code == 404


def test_a_panel_run_another_tenant_finished_is_copied_into_a_done_job_of_ones_own(api):
    from app.db.engine import session_scope

    first = api.post("/v1/panel-runs", headers=key("ca"), json=panel_run(67.0)).json()
    from app.services.job_results import split_result

    result = {"problem": "encounter", "panel": {"ships": []}, "marker": 42}
    summary, chunks = split_result("panel_run", first["id"], result)
    with session_scope(api.app.state.engine) as session:  # as a worker finishing it would
        job = repository.get_job(session, first["id"])
        job.status, job.progress, job.result = "done", 1.0, summary
        repository.replace_job_results(session, first["id"], chunks)
    theirs = api.post("/v1/panel-runs", headers=key("cb"), json=panel_run(67.0))
    assert theirs.status_code == 202, theirs.text
    copy_ = theirs.json()
    assert copy_["id"] != first["id"] and copy_["cached"] is True
    assert copy_["status"] == "done" and copy_["result_ref"] == f"/v1/panel-runs/{copy_['id']}"
    read = api.get(f"/v1/panel-runs/{copy_['id']}", headers=key("rb")).json()
    assert read["result"]["marker"] == 42
    assert chunks and "marker" not in summary      # the document lives in job_results ...
    from sqlalchemy import func, select

    from app.models import JobResult
    with session_scope(api.app.state.engine) as session:   # ... and was copied with the job
        assert session.scalar(select(func.count()).select_from(JobResult).where(
            JobResult.job_id == copy_["id"])) == len(chunks)
    assert api.get(f"/v1/panel-runs/{first['id']}", headers=key("rb")).status_code == 404
    assert api.get(f"/v1/panel-runs/{copy_['id']}", headers=key("ra")).status_code == 404
    # a done job holds no quota: bravo's list has it, its queue is empty
    assert api.get("/v1/jobs?status=queued", headers=key("rb")).json()["total"] == 0


def test_keys_made_through_the_api_belong_to_a_tenant(api):
    made = api.post("/v1/keys", headers=key("adm"), json={"name": "carol's", "scope": "compute",
                                                          "tenant": "carol"})
    assert made.status_code == 201 and made.json()["tenant"] == "carol"
    default = api.post("/v1/keys", headers=key("adm"), json={"name": "d", "scope": "read"})
    assert default.json()["tenant"] == "default"
    carol = key(made.json()["key"])
    ship = api.post("/v1/ships", headers=carol, json={"name": "MV Carol",
                                                     "hull": {"library": "wigley"}})
    assert ship.status_code == 201
    assert api.get(f"/v1/ships/{ship.json()['id']}", headers=key("ra")).status_code == 404
    assert api.get(f"/v1/ships/{ship.json()['id']}", headers=carol).status_code == 200
    assert api.get("/v1/ships", headers=key(default.json()["key"])).json()["total"] == 0
    listed = {k["name"]: k["tenant"] for k in api.get("/v1/keys", headers=key("adm")).json()[
        "items"]}
    assert listed == {"carol's": "carol", "d": "default"}
    bad = api.post("/v1/keys", headers=key("adm"), json={"name": "x", "scope": "read",
                                                         "tenant": "no spaces"})
    assert bad.status_code == 422 and bad.json()["detail"][0]["field"] == "tenant"


def test_a_service_without_keys_is_one_tenant_as_before(database_url, tmp_path):
    client = make_client(database_url, tmp_path)
    ship = client.post("/v1/ships", json={"name": "MV Open", "hull": {"library": "wigley"}})
    assert ship.status_code == 201
    made = client.post("/v1/encounters", json=encounter(55.0))
    assert made.status_code == 201
    assert client.get("/v1/ships").json()["total"] == 1
    assert client.get(f"/v1/encounters/{made.json()['id']}").status_code == 200
    job = client.post("/v1/batches", json={"cases": [encounter(56.0)]}).json()
    assert client.delete(f"/v1/jobs/{job['id']}").json()["status"] == "cancelled"
    engine = make_engine(database_url)
    try:
        with engine.connect() as connection:
            tenants = {row[0] for table in ("ships", "jobs", "encounter_owners")
                       for row in connection.execute(text(f"SELECT tenant FROM {table}"))}
    finally:
        engine.dispose()
    assert tenants == {"default"}


def test_the_migration_gives_existing_rows_to_the_default_tenant(database_url):
    upgrade_database(database_url, "0005")
    engine = make_engine(database_url)
    try:
        with engine.begin() as connection:
            connection.execute(text(
                "INSERT INTO encounters (id, request_hash, request, canonical, result, kind, "
                "created_at) VALUES ('e1', :hash, '{}', '{}', '{}', 'head_on', :at)"),
                {"hash": "a" * 64, "at": "2024-01-01 00:00:00"})
            connection.execute(text(
                "INSERT INTO ships (id, name, spec, created_at) "
                "VALUES ('s1', 'MV Old', '{}', :at)"), {"at": "2024-01-01 00:00:00"})
        upgrade_database(database_url)
        with engine.connect() as connection:
            assert connection.execute(text("SELECT encounter_id, tenant FROM encounter_owners")
                                      ).all() == [("e1", "default")]
            assert connection.execute(text("SELECT tenant FROM ships")).scalar_one() == \
                "default"
    finally:
        engine.dispose()


def test_api_keys_setting_takes_a_tenant_and_stays_compatible():
    import hashlib

    digest = lambda text: hashlib.sha256(text.encode()).hexdigest()  # noqa: E731
    assert parse_api_keys("k1:read, k2:admin:acme ,a:b:compute,x:y:read:bravo-2") == {
        digest("k1"): ("read", None), digest("k2"): ("admin", "acme"),
        digest("a:b"): ("compute", None), digest("x:y"): ("read", "bravo-2")}
    for bad in ("k1:root", "k1:read:no spaces", ":read", "k1:read:", "k1"):
        with pytest.raises(ValueError, match="key:scope or key:scope:tenant"):
            parse_api_keys(bad)


def test_ukc_keys_create_gives_a_key_of_a_tenant(database_url, tmp_path):
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if not k.startswith("UKC_")}
    env["UKC_DATABASE_URL"] = database_url

    def ukc(*args):
        return subprocess.run([sys.executable, "-m", "app.cli", *args], capture_output=True,
                              text=True, timeout=600, cwd=tmp_path, env=env)  # hang guard

    assert ukc("db", "upgrade").returncode == 0
    made = ukc("keys", "create", "acme ops", "--scope", "compute", "--tenant", "acme")
    assert made.returncode == 0, made.stderr
    plaintext = made.stdout.strip()
    assert plaintext.startswith("ukc_") and "tenant acme" in made.stderr
    listed = ukc("keys", "list")
    assert listed.returncode == 0 and "compute  acme  acme ops" in listed.stdout
    bad = ukc("keys", "create", "x", "--tenant", "no spaces")
    assert bad.returncode == 2 and bad.stderr.startswith("error: tenant must be")
    # the key works on the service, for its tenant only
    api = make_client(database_url, tmp_path, log_level="warning")
    ship = api.post("/v1/ships", headers=key(plaintext), json={
        "name": "MV Acme", "hull": {"library": "wigley"}})
    assert ship.status_code == 201
    from app.db.engine import session_scope

    with session_scope(api.app.state.engine) as session:
        _, other = repository.create_api_key(session, "bravo", "read", tenant="bravo")
    api.app.state.keys_exist.invalidate()
    assert api.get(f"/v1/ships/{ship.json()['id']}", headers=key(other)).status_code == 404
    assert api.get(f"/v1/ships/{ship.json()['id']}", headers=key(plaintext)).status_code == 200
