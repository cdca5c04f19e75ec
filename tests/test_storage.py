"""The storage layer: engines, migrations and the repository, on SQLite and on PostgreSQL.

Every database test runs on a fresh SQLite file and, when ``UKC_TEST_POSTGRES_URL`` points at a
server (e.g. ``postgresql+psycopg://postgres@127.0.0.1:5432/test``), again on PostgreSQL in a
schema of its own (created for the test, put first on the ``search_path`` through the connection
options, dropped afterwards), so parallel or repeated runs never meet.
"""

from __future__ import annotations

import hashlib
import json
import os
import random
import subprocess
import sys
import threading
import time
import uuid
from concurrent.futures import ThreadPoolExecutor
from datetime import UTC, datetime, timedelta, timezone
from pathlib import Path

import pytest
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import func, inspect, select
from sqlalchemy.engine import make_url
from sqlalchemy.exc import IntegrityError, InvalidRequestError, StatementError

from app.core.config import Settings
from app.db import repository as repo
from app.db.engine import dispose_engines, get_engine, make_engine, normalize_url, session_scope
from app.db.migrate import (
    current_revision,
    downgrade_database,
    head_revision,
    migrations_directory,
    upgrade_database,
)
from app.models import ApiKey, Base, Encounter, Job, Ship
from tests.conftest import BACKENDS

TABLES = {"api_keys", "encounters", "jobs", "ships", "ukc_checks", "workers",
          "readiness_probe", "encounter_owners", "ukc_check_owners", "job_results"}
BASE_TIME = datetime(2024, 3, 1, tzinfo=UTC)


@pytest.fixture
def engine(database_url):
    """An engine on a database migrated to the newest revision."""
    upgrade_database(database_url)
    engine = make_engine(database_url)
    yield engine
    engine.dispose()


def sha256(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def big_result(seed: int = 1, samples: int = 1000) -> dict:
    """An encounter answer of the real size: two ships, six histories of ``samples`` floats."""
    rng = random.Random(seed)
    names = ("time_s", "x_cc_m", "sinkage_lcf_m", "trim_deg", "bow_sinkage_m",
             "stern_sinkage_m")
    ships = [{"steady": {"sinkage_lcf_m": rng.random()},
              "history": {n: [rng.uniform(-1e3, 1e3) for _ in range(samples)] for n in names},
              "min_ukc_m": rng.random(), "verdict": None} for _ in range(2)]
    return {"ships": ships, "warnings": ["a warning with ünïcödé"], "cached": False}


def store(session, label: str, ship: str = "Alpha", other: str = "Bravo", **kwargs):
    body = {"label": label, "ship": ship, "other": other}
    return repo.store_encounter(session, sha256(label), body, {"canonical": label},
                                kwargs.pop("result", {"label": label}), ship, other, "head_on",
                                **kwargs)


def table_names(database_url: str) -> set[str]:
    engine = make_engine(database_url)
    try:
        return set(inspect(engine).get_table_names())
    finally:
        engine.dispose()


# --- migrations --------------------------------------------------------------------------------

def test_upgrade_downgrade_upgrade(database_url):
    assert current_revision(database_url) is None
    upgrade_database(database_url)
    assert TABLES <= table_names(database_url)
    assert current_revision(database_url) == head_revision() == "0007"
    assert {"result", "request_hash", "enqueued_at", "tenant", "cases"} <= {
        c["name"] for c in _columns(database_url, "jobs")}

    downgrade_database(database_url, "0005")
    assert not {"tenant", "cases"} & {c["name"] for c in _columns(database_url, "jobs")}
    assert "tenant" not in {c["name"] for c in _columns(database_url, "api_keys")}
    assert not {"encounter_owners", "ukc_check_owners"} & table_names(database_url)
    assert "job_results" not in table_names(database_url)
    assert "workers" in table_names(database_url)
    downgrade_database(database_url, "0004")
    assert "enqueued_at" not in {c["name"] for c in _columns(database_url, "jobs")}
    assert not {"workers", "readiness_probe"} & table_names(database_url)
    assert "ukc_checks" in table_names(database_url)
    downgrade_database(database_url, "0003")
    assert "ukc_checks" not in table_names(database_url)
    downgrade_database(database_url, "0002")
    assert "request_hash" not in {c["name"] for c in _columns(database_url, "jobs")}
    downgrade_database(database_url, "0001")
    assert "result" not in {c["name"] for c in _columns(database_url, "jobs")}
    downgrade_database(database_url, "base")
    assert not TABLES & table_names(database_url)
    assert current_revision(database_url) is None

    upgrade_database(database_url)
    assert TABLES <= table_names(database_url)
    assert current_revision(database_url) == "0007"


def _columns(database_url: str, table: str) -> list[dict]:
    engine = make_engine(database_url)
    try:
        return inspect(engine).get_columns(table)
    finally:
        engine.dispose()


def test_migrated_schema_is_the_models_schema(engine):
    """Autogenerate finds nothing to change: the hand-written revision matches the models."""
    with engine.connect() as connection:
        context = MigrationContext.configure(connection, opts={"compare_type": True})
        assert compare_metadata(context, Base.metadata) == []
    inspector = inspect(engine)
    unique = {i["name"] for t in TABLES for i in inspector.get_indexes(t) if i["unique"]}
    assert unique == {"ix_encounters_request_hash", "ix_api_keys_key_hash",
                      "ix_ukc_checks_request_hash"}
    indexed = {i["column_names"][0] for i in inspector.get_indexes("encounters")}
    assert {"request_hash", "ship_name", "other_name", "created_at", "job_id"} <= indexed
    checks = {c["name"] for c in inspector.get_check_constraints("jobs")}
    assert checks == {"ck_jobs_status", "ck_jobs_progress", "ck_jobs_attempts",
                      "ck_jobs_max_attempts", "ck_jobs_cases"}
    foreign = {(f["constrained_columns"][0], f["referred_table"])
               for f in inspector.get_foreign_keys("encounters")}
    assert foreign == {("api_key_id", "api_keys"), ("job_id", "jobs")}


def test_migrations_ship_as_a_package():
    import migrations

    directory = migrations_directory()
    assert Path(migrations.__file__).parent.resolve() == directory.resolve()
    assert (directory / "env.py").is_file()
    assert (directory / "versions" / "0001_initial_schema.py").is_file()


def ukc(*args, cwd: Path, env: dict[str, str]):
    environment = {k: v for k, v in os.environ.items() if not k.startswith("UKC_")}
    environment.update(env)
    return subprocess.run([sys.executable, "-m", "app.cli", *args], capture_output=True,
                          text=True, timeout=1800, cwd=cwd, env=environment)  # hang guard


def test_db_commands_from_another_directory(database_url, tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {"UKC_DATABASE_URL": database_url}
    run = ukc("db", "upgrade", cwd=elsewhere, env=env)
    assert run.returncode == 0, run.stderr
    assert f"revision {head_revision()} (head)" in run.stdout
    assert TABLES <= table_names(database_url)
    assert f"{head_revision()} (head)" in ukc("db", "current", cwd=elsewhere, env=env).stdout

    run = ukc("db", "downgrade", "nope", cwd=elsewhere, env=env)
    assert run.returncode == 2
    assert run.stderr.strip().startswith("error:") and len(run.stderr.strip().splitlines()) == 1

    run = ukc("db", "downgrade", "base", cwd=elsewhere, env=env)
    assert run.returncode == 0, run.stderr
    assert "at base" in run.stdout
    assert not TABLES & table_names(database_url)


@pytest.fixture(params=BACKENDS)
def fresh_database_url(request, tmp_path):
    """A database that does not exist yet: a SQLite file, or a PostgreSQL database of its own
    (``ukc_migrate_race_<random>``, created empty on the test server, dropped afterwards)."""
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'race' / 'ukc.db'}"
        return
    server_url = os.environ.get("UKC_TEST_POSTGRES_URL")
    if not server_url:
        pytest.skip("UKC_TEST_POSTGRES_URL not set: PostgreSQL suite skipped")
    name = f"ukc_migrate_race_{uuid.uuid4().hex[:12]}"
    admin = make_engine(server_url, isolation_level="AUTOCOMMIT")
    with admin.connect() as connection:
        connection.exec_driver_sql(f'CREATE DATABASE "{name}"')
    try:
        yield normalize_url(server_url).set(database=name).render_as_string(hide_password=False)
    finally:
        with admin.connect() as connection:
            connection.exec_driver_sql(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')
        admin.dispose()


def test_concurrent_upgrades_of_a_fresh_database_all_succeed(fresh_database_url, tmp_path):
    """Five replicas starting at once each run ``ukc db upgrade``: the migration lock makes them
    take turns (before it, 11 of 20 failed over four rounds on PostgreSQL with UniqueViolation,
    and 3 of 15 on SQLite with "database is locked")."""
    environment = {k: v for k, v in os.environ.items() if not k.startswith("UKC_")}
    environment["UKC_DATABASE_URL"] = fresh_database_url
    runs = [subprocess.Popen([sys.executable, "-m", "app.cli", "db", "upgrade"], cwd=tmp_path,
                             env=environment, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True) for _ in range(5)]
    outcomes = [(run.wait(timeout=600), *run.communicate()) for run in runs]  # hang guard
    assert [code for code, _, _ in outcomes] == [0] * 5, [err for _, _, err in outcomes]
    assert all(f"revision {head_revision()} (head)" in out for _, out, _ in outcomes)
    assert current_revision(fresh_database_url) == head_revision()
    assert TABLES <= table_names(fresh_database_url)


def test_a_migrator_waits_for_a_stuck_migration_lock_only_so_long():
    """A migration holding the lock (stuck, or slow) makes the next one fail after the lock
    timeout, naming the lock, instead of hanging for ever; once it is released the next one
    takes it at once."""
    from app.db.migrate import MigrationLockTimeout, serialise_migrations

    server_url = os.environ.get("UKC_TEST_POSTGRES_URL")
    if not server_url:
        pytest.skip("UKC_TEST_POSTGRES_URL not set: PostgreSQL suite skipped")
    engine = make_engine(server_url)
    try:
        with engine.connect() as holder, holder.begin():
            serialise_migrations(holder)
            with engine.connect() as waiter, waiter.begin():
                started = time.monotonic()
                with pytest.raises(MigrationLockTimeout, match="migration lock"):
                    serialise_migrations(waiter, timeout_s=0.5)
                waited = time.monotonic() - started
        assert waited >= 0.5  # it did wait (the bound is the lock_timeout, not a test clock)
        with engine.connect() as waiter, waiter.begin():
            serialise_migrations(waiter, timeout_s=0.5)  # free again: taken at once
            assert waiter.exec_driver_sql("SHOW lock_timeout").scalar() == "0"
    finally:
        engine.dispose()


def test_db_upgrade_default_is_sqlite_under_the_data_dir(tmp_path):
    data_dir = tmp_path / "not" / "yet" / "there"
    run = ukc("db", "upgrade", cwd=tmp_path, env={"UKC_DATA_DIR": str(data_dir)})
    assert run.returncode == 0, run.stderr
    assert TABLES <= table_names(f"sqlite:///{data_dir / 'ukc.db'}")


# --- engine ------------------------------------------------------------------------------------

def test_sqlite_engine_pragmas_and_directory(tmp_path):
    path = tmp_path / "a" / "b" / "ukc.db"
    engine = make_engine(f"sqlite:///{path}")
    try:
        with engine.connect() as connection:
            pragma = connection.exec_driver_sql
            assert pragma("PRAGMA journal_mode").scalar() == "wal"
            assert pragma("PRAGMA foreign_keys").scalar() == 1
            assert pragma("PRAGMA busy_timeout").scalar() == 30_000
        assert path.is_file()
    finally:
        engine.dispose()


def test_urls():
    assert normalize_url("postgresql://u@h/db").drivername == "postgresql+psycopg"
    assert normalize_url("postgres://u@h/db").drivername == "postgresql+psycopg"
    assert normalize_url("postgresql+psycopg://u@h/db").drivername == "postgresql+psycopg"
    with pytest.raises(ValueError, match="only sqlite"):
        normalize_url("mysql://u@h/db")


def test_get_engine_is_cached_per_url(tmp_path):
    try:
        first = get_engine(Settings(data_dir=tmp_path / "one"))
        assert get_engine(Settings(data_dir=tmp_path / "one")) is first
        assert get_engine(Settings(data_dir=tmp_path / "two")) is not first
        assert make_url(str(first.url)).database == str((tmp_path / "one" / "ukc.db").resolve())
    finally:
        dispose_engines()


def test_session_scope_commits_or_rolls_back(engine):
    with session_scope(engine) as session:
        kept = repo.create_ship(session, "kept", {"hull": {"library": "wigley"}}).id
    with pytest.raises(RuntimeError), session_scope(engine) as session:
        lost = repo.create_ship(session, "lost", {"hull": {"library": "wigley"}}).id
        raise RuntimeError("the request failed")
    with session_scope(engine) as session:
        assert repo.get_ship(session, kept) is not None
        assert repo.get_ship(session, lost) is None


def test_json_is_standard_json_on_every_backend(engine):
    """NaN has no JSON spelling: refused on SQLite as JSONB refuses it on PostgreSQL."""
    with pytest.raises((StatementError, ValueError), match="Out of range float values"):
        with session_scope(engine) as session:
            repo.create_ship(session, "nan", {"speed_kn": float("nan")})


def test_timestamps_are_aware_utc(engine):
    plus_two = timezone(timedelta(hours=2))
    with session_scope(engine) as session:
        ship = repo.create_ship(session, "KCS", {})
        ship.created_at = datetime(2024, 6, 1, 12, 30, 15, 123456, tzinfo=plus_two)
        job = repo.create_job(session, "batch", {})
        key, _ = repo.create_api_key(session, "ops", "read")
        encounter, _ = store(session, "tz")
    with session_scope(engine) as session:
        ship = repo.get_ship(session, ship.id)
        assert ship.created_at == datetime(2024, 6, 1, 10, 30, 15, 123456, tzinfo=UTC)
        assert ship.created_at.utcoffset() == timedelta(0) and ship.created_at.hour == 10
        now = datetime.now(UTC)
        for stored in (repo.get_job(session, job.id), session.get(ApiKey, key.id),
                       repo.get_encounter(session, encounter.id)):
            assert stored.created_at.tzinfo is UTC
            assert timedelta(0) <= now - stored.created_at < timedelta(minutes=5)
    with pytest.raises(StatementError, match="timezone-aware"), session_scope(engine) as session:
        repo.get_ship(session, ship.id).created_at = datetime(2024, 6, 1, 12)


# --- ships -------------------------------------------------------------------------------------

def test_ship_round_trip_and_listing(engine):
    spec = {"name": "KCS", "hull": {"library": "kcs", "scale": 1.0}, "speed_kn": 0.1 + 0.2,
            "track_offset_m": -12.5, "notes": ["a", None, True, 3]}
    with session_scope(engine) as session:
        ids = [repo.create_ship(session, name, spec).id for name in ("KCS", "KVLCC2", "KCS")]
        for day, ship_id in enumerate(ids):
            session.get(Ship, ship_id).created_at = BASE_TIME + timedelta(days=day)
    with session_scope(engine) as session:
        ship = repo.get_ship(session, ids[0])
        assert (ship.name, ship.spec, ship.api_key_id) == ("KCS", spec, None)
        assert ship.spec["speed_kn"] == 0.30000000000000004  # the float survives exactly
        assert len(ship.id) == 36 and uuid.UUID(ship.id).version == 4
        assert repo.get_ship(session, str(uuid.uuid4())) is None

        items, total = repo.list_ships(session, limit=2, offset=0)
        assert ([s.id for s in items], total) == ([ids[2], ids[1]], 3)
        items, total = repo.list_ships(session, limit=2, offset=2)
        assert ([s.id for s in items], total) == ([ids[0]], 3)
        items, total = repo.list_ships(session, limit=10, offset=0, name="KCS")
        assert ([s.id for s in items], total) == ([ids[2], ids[0]], 2)
        assert repo.list_ships(session, limit=10, offset=0, name="kcs") == ([], 0)
        with pytest.raises(ValueError, match="limit"):
            repo.list_ships(session, limit=0, offset=0)
        with pytest.raises(ValueError, match="offset"):
            repo.list_ships(session, limit=1, offset=-1)
        with pytest.raises(ValueError, match="name"):
            repo.create_ship(session, "x" * 201, spec)


def test_foreign_keys_are_enforced(engine):
    with pytest.raises(IntegrityError), session_scope(engine) as session:
        repo.create_ship(session, "KCS", {}, api_key_id=str(uuid.uuid4()))
    with pytest.raises(IntegrityError), session_scope(engine) as session:
        store(session, "no such job", job_id=str(uuid.uuid4()))
    with session_scope(engine) as session:
        assert session.scalar(select(func.count()).select_from(Encounter)) == 0


# --- encounters --------------------------------------------------------------------------------

def test_encounter_round_trip(engine):
    result = big_result()
    assert len(json.dumps(result)) > 200_000
    with session_scope(engine) as session:
        job = repo.create_job(session, "batch", {"cases": 1})
        key, _ = repo.create_api_key(session, "pilot", "compute")
        encounter, created = store(session, "round trip", result=result, api_key_id=key.id,
                                   job_id=job.id)
        assert created
    with session_scope(engine) as session:
        stored = repo.get_encounter(session, encounter.id)
        assert stored.result == result
        assert stored.request == {"label": "round trip", "ship": "Alpha", "other": "Bravo"}
        assert stored.canonical == {"canonical": "round trip"}
        assert (stored.ship_name, stored.other_name, stored.kind) == ("Alpha", "Bravo", "head_on")
        assert (stored.api_key_id, stored.job_id) == (key.id, job.id)
        assert repo.find_encounter(session, sha256("round trip")).id == encounter.id
        assert repo.find_encounter(session, sha256("never asked")) is None
        assert repo.get_encounter(session, str(uuid.uuid4())) is None
        with pytest.raises(ValueError, match="request_hash"):
            repo.store_encounter(session, "abc", {}, {}, {}, "A", "B", "head_on")


def test_deleting_a_job_keeps_its_encounters(engine):
    with session_scope(engine) as session:
        job = repo.create_job(session, "batch", {})
        encounter, _ = store(session, "from a batch", job_id=job.id)
    with session_scope(engine) as session:
        session.delete(repo.get_job(session, job.id))
    with session_scope(engine) as session:
        assert repo.get_encounter(session, encounter.id).job_id is None


def test_storing_the_same_request_twice_keeps_the_first(engine):
    with session_scope(engine) as session:
        first, created = store(session, "twice", result={"answer": 1})
        assert created
    with session_scope(engine) as session:
        before = repo.create_ship(session, "before", {})
        again, created = store(session, "twice", result={"answer": 2})
        assert not created and again.id == first.id and again.result == {"answer": 1}
        after = repo.create_ship(session, "after", {})  # the transaction goes on
    with session_scope(engine) as session:
        assert session.scalar(select(func.count()).select_from(Encounter)) == 1
        assert repo.get_ship(session, before.id) is not None
        assert repo.get_ship(session, after.id) is not None


def test_store_belongs_to_the_callers_transaction(engine):
    """The savepoint nests in the caller's transaction: rolling that back undoes the store."""
    with session_scope(engine) as session:
        repo.find_encounter(session, sha256("undone"))
        encounter, created = store(session, "undone")
        assert created
        session.rollback()
    with session_scope(engine) as session:
        assert repo.find_encounter(session, sha256("undone")) is None


def test_concurrent_stores_of_one_request_keep_one_row(engine):
    workers = 8
    start = threading.Barrier(workers)

    def store_as(worker: int):
        with session_scope(engine) as session:
            start.wait(timeout=30)
            encounter, created = store(session, "race", result={"worker": worker})
            return encounter.id, created, encounter.result["worker"]

    with ThreadPoolExecutor(workers) as pool:
        outcomes = list(pool.map(store_as, range(workers)))
    assert sum(created for _, created, _ in outcomes) == 1
    assert len({encounter_id for encounter_id, _, _ in outcomes}) == 1
    winner = next(worker for _, created, worker in outcomes if created)
    assert all(worker == winner for _, _, worker in outcomes)
    with session_scope(engine) as session:
        assert session.scalar(select(func.count()).select_from(Encounter)) == 1


def test_unnamed_ships_are_stored_and_never_match_a_name(engine):
    with session_scope(engine) as session:
        unnamed, created = store(session, "no labels", None, None)
        assert created
        store(session, "one label", "Alpha", None)
    with session_scope(engine) as session:
        stored = repo.get_encounter(session, unnamed.id)
        assert (stored.ship_name, stored.other_name) == (None, None)
        assert repo.list_encounters(session, limit=10, offset=0)[1] == 2
        items, total = repo.list_encounters(session, limit=10, offset=0, ship="Alpha")
        assert total == 1 and items[0].other_name is None


def test_encounter_listing_filters_and_pages(engine):
    pairs = [("Alpha", "Bravo"), ("Bravo", "Charlie"), ("Charlie", "Alpha"), ("Delta", "Echo"),
             ("Alpha", "Delta")]
    with session_scope(engine) as session:
        ids = []
        for day, (ship, other) in enumerate(pairs):
            encounter, _ = store(session, f"e{day}", ship, other, result=big_result(day, 50))
            encounter.created_at = BASE_TIME + timedelta(days=day)
            ids.append(encounter.id)

    def listed(**kwargs):
        items, total = repo.list_encounters(session, **{"limit": 10, "offset": 0, **kwargs})
        return [ids.index(item.id) for item in items], total

    with session_scope(engine) as session:
        assert listed() == ([4, 3, 2, 1, 0], 5)
        assert listed(limit=2) == ([4, 3], 5)
        assert listed(limit=2, offset=2) == ([2, 1], 5)
        assert listed(limit=2, offset=4) == ([0], 5)
        assert listed(limit=2, offset=5) == ([], 5)
        assert listed(ship="Alpha") == ([4, 2, 0], 3)
        assert listed(ship="Bravo") == ([1, 0], 2)
        assert listed(ship="Echo") == ([3], 1)
        assert listed(ship="Zulu") == ([], 0)
        assert listed(since=BASE_TIME + timedelta(days=1),
                      until=BASE_TIME + timedelta(days=3)) == ([2, 1], 2)
        assert listed(ship="Alpha", since=BASE_TIME + timedelta(days=1)) == ([4, 2], 2)
        assert listed(ship="Alpha", limit=1, offset=1) == ([2], 3)
        in_tokyo = (BASE_TIME + timedelta(days=3)).astimezone(timezone(timedelta(hours=9)))
        assert listed(since=in_tokyo) == ([4, 3], 2)
        with pytest.raises(ValueError, match="since must be timezone-aware"):
            listed(since=datetime(2024, 3, 1))

        items, _ = repo.list_encounters(session, limit=10, offset=0)
        assert all("result" in inspect(item).unloaded for item in items)
        assert all("request_hash" not in inspect(item).unloaded for item in items)
        with pytest.raises(InvalidRequestError):
            _ = items[0].result


# --- API keys ----------------------------------------------------------------------------------

def test_api_keys(engine, database_url):
    with session_scope(engine) as session:
        key, plaintext = repo.create_api_key(session, "harbour master", "admin")
        other, other_plaintext = repo.create_api_key(session, "dashboard", "read")
    assert plaintext.startswith("ukc_") and len(plaintext) == 4 + 43
    assert plaintext != other_plaintext
    assert key.prefix == plaintext[:8]
    assert key.key_hash == hashlib.sha256(plaintext.encode()).hexdigest()

    with session_scope(engine) as session:
        dump = " ".join(str(row) for table in Base.metadata.sorted_tables
                        for row in session.execute(select(table)))
    for secret in (plaintext, other_plaintext):
        assert secret not in dump and secret[8:] not in dump
    assert key.key_hash in dump
    if database_url.startswith("sqlite"):
        database_file = Path(make_url(database_url).database)
        files = database_file.parent.glob(database_file.name + "*")
        raw = b"".join(path.read_bytes() for path in files)
        assert plaintext.encode() not in raw and key.key_hash.encode() in raw

    with session_scope(engine) as session:
        found = repo.find_api_key(session, plaintext)
        assert (found.id, found.name, found.scope) == (key.id, "harbour master", "admin")
        assert found.last_used_at is None and found.revoked_at is None
        repo.touch_api_key(session, found)
        assert repo.find_api_key(session, plaintext + "x") is None
        assert repo.find_api_key(session, key.key_hash) is None
    with session_scope(engine) as session:
        found = repo.find_api_key(session, plaintext)
        assert found.last_used_at.tzinfo is UTC and found.last_used_at >= found.created_at
        revoked = repo.revoke_api_key(session, key.id)
        assert revoked.revoked_at is not None
        first_revocation = revoked.revoked_at
        assert repo.revoke_api_key(session, str(uuid.uuid4())) is None
    with session_scope(engine) as session:
        assert repo.find_api_key(session, plaintext) is None
        assert repo.find_api_key(session, other_plaintext).id == other.id
        assert repo.revoke_api_key(session, key.id).revoked_at == first_revocation
        listed = repo.list_api_keys(session)
        assert {k.id for k in listed} == {key.id, other.id}
        assert {k.id: k.revoked_at is not None for k in listed} == {key.id: True,
                                                                    other.id: False}
        with pytest.raises(ValueError, match="scope"):
            repo.create_api_key(session, "root", "superuser")


# --- jobs --------------------------------------------------------------------------------------

def test_job_round_trip_and_listing(engine):
    payload = {"problem": "waves", "periods_s": [6.0, 8.0, 10.5]}
    with session_scope(engine) as session:
        ids = [repo.create_job(session, kind, payload).id
               for kind in ("panel_run", "batch", "panel_run", "batch")]
        for day, job_id in enumerate(ids):
            session.get(Job, job_id).created_at = BASE_TIME + timedelta(days=day)
        session.get(Job, ids[1]).status = "running"
        session.get(Job, ids[2]).status = "done"
        custom = repo.create_job(session, "batch", {}, max_attempts=5)
        assert custom.max_attempts == 5
        session.delete(custom)
        with pytest.raises(ValueError, match="max_attempts"):
            repo.create_job(session, "batch", {}, max_attempts=0)
    with session_scope(engine) as session:
        job = repo.get_job(session, ids[0])
        assert (job.kind, job.payload, job.status, job.attempts, job.max_attempts,
                job.progress, job.cancel_requested) == ("panel_run", payload, "queued", 0, 3,
                                                        0.0, False)
        assert (job.message, job.error, job.result_ref, job.heartbeat_at, job.started_at,
                job.finished_at, job.api_key_id, job.worker_id) == (None,) * 8
        assert repo.get_job(session, str(uuid.uuid4())) is None

        def listed(**kwargs):
            items, total = repo.list_jobs(session, **{"limit": 10, "offset": 0, **kwargs})
            return [ids.index(item.id) for item in items], total

        assert listed() == ([3, 2, 1, 0], 4)
        assert listed(limit=3, offset=1) == ([2, 1, 0], 4)
        assert listed(status="queued") == ([3, 0], 2)
        assert listed(kind="panel_run") == ([2, 0], 2)
        assert listed(kind="batch", status="running") == ([1], 1)
        assert listed(status="cancelled") == ([], 0)
        with pytest.raises(ValueError, match="status"):
            listed(status="sleeping")


@pytest.mark.parametrize(("column", "value"), [("status", "sleeping"), ("progress", 1.5),
                                               ("progress", -0.1), ("attempts", -1)])
def test_job_constraints(engine, column, value):
    with session_scope(engine) as session:
        job_id = repo.create_job(session, "batch", {}).id
    with pytest.raises(IntegrityError), session_scope(engine) as session:
        setattr(repo.get_job(session, job_id), column, value)
