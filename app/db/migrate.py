"""Schema migrations (Alembic), run programmatically: no ``alembic.ini`` is needed.

The Alembic environment and its revisions live in the top-level ``migrations`` package, which
is installed with ``app`` and found through ``importlib.resources``; in a source checkout whose
editable install predates that package, the ``migrations/`` directory beside ``app/`` is used.
Each command runs inside one transaction (SQLite included), so a failing migration leaves the
schema as it was.

Migrations are serialised, so every replica of the service may migrate at start: on PostgreSQL
the migration transaction first takes a transaction-level advisory lock
(``pg_advisory_xact_lock``, key ``MIGRATION_LOCK_KEY`` and the schema migrated), released when
it commits or rolls back — hence only once its schema is visible to the next migrator, which
then finds the database at head and does nothing; on SQLite the transaction begins with
``BEGIN IMMEDIATE`` (the database's write lock, waited for up to the busy timeout).  A
migrator waits for the lock at most ``MIGRATION_LOCK_TIMEOUT_S`` (PostgreSQL's
``lock_timeout``, for this transaction only), then fails naming the lock, rather than hang
behind a migrator that is itself stuck.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from sqlalchemy import Connection, Engine, text
from sqlalchemy.engine import URL

from app.db.engine import make_engine, normalize_url

MIGRATION_LOCK_KEY = 0x756B63  # "ukc": the advisory-lock class of schema migrations
"""First key of the PostgreSQL advisory lock serialising migrations; the second is a hash of
the schema migrated, so migrations of different schemas of one database do not wait for each
other."""


MIGRATION_LOCK_TIMEOUT_S = 600.0
"""Longest a migration waits for another's lock, s (a schema upgrade takes seconds; one that
holds the lock for ten minutes is stuck)."""


class MigrationLockTimeout(RuntimeError):
    """Another migration held the migration lock for longer than the timeout."""


def migrations_directory() -> Path:
    """The directory of the Alembic environment (``env.py`` and ``versions/``)."""
    try:
        candidate = Path(str(importlib.resources.files("migrations")))
    except ModuleNotFoundError:
        candidate = Path(__file__).resolve().parents[2] / "migrations"
    if not (candidate / "env.py").is_file():
        raise RuntimeError(f"no Alembic environment (env.py) in {candidate}: the `migrations` "
                           "package is missing from this installation")
    return candidate


def alembic_config(url: str | URL | None = None) -> Config:
    """An Alembic configuration of the UKC migrations for the database ``url``."""
    config = Config()
    config.set_main_option("script_location", str(migrations_directory()))
    config.set_main_option("path_separator", "os")
    if url is not None:
        rendered = normalize_url(url).render_as_string(hide_password=False)
        config.set_main_option("sqlalchemy.url", rendered.replace("%", "%%"))
    return config


def head_revision() -> str | None:
    """The newest revision the installed migrations know."""
    return ScriptDirectory.from_config(alembic_config()).get_current_head()


def migration_connection(engine: Engine) -> Connection:
    """A connection of ``engine`` for migrations: on SQLite its transactions begin with
    ``BEGIN IMMEDIATE`` (so two migrators never both read, then both fail to write)."""
    return engine.connect().execution_options(sqlite_immediate=True)


def serialise_migrations(connection: Connection,
                         timeout_s: float = MIGRATION_LOCK_TIMEOUT_S) -> None:
    """Wait for, then hold until the end of ``connection``'s transaction, the lock that only one
    migration of the schema holds at a time.

    On PostgreSQL: ``pg_advisory_xact_lock(MIGRATION_LOCK_KEY, hashtext(current_schema()))``,
    waited for at most ``timeout_s`` seconds (``SET LOCAL lock_timeout``; then
    :class:`MigrationLockTimeout`).  On SQLite nothing is done here: a
    ``migration_connection`` holds the write lock from ``BEGIN``.  Call it before reading the
    revision the database is at.
    """
    if connection.dialect.name != "postgresql":
        return
    from sqlalchemy.exc import OperationalError

    connection.execute(text(f"SET LOCAL lock_timeout = '{int(timeout_s * 1000)}ms'"))
    try:
        connection.execute(text("SELECT pg_advisory_xact_lock(:key, "
                                "hashtext(coalesce(current_schema(), '')))"),
                           {"key": MIGRATION_LOCK_KEY})
    except OperationalError as exc:
        if "lock timeout" not in str(exc):
            raise
        raise MigrationLockTimeout(
            f"another migration has held the migration lock (pg_advisory_xact_lock "
            f"{MIGRATION_LOCK_KEY}) for more than {timeout_s:g} s: is one stuck? (see "
            "pg_locks where locktype = 'advisory')") from exc
    connection.execute(text("SET LOCAL lock_timeout = 0"))


def _run(url: str | URL, operation, revision: str) -> None:
    config = alembic_config(url)
    engine: Engine = make_engine(url)
    try:
        with migration_connection(engine) as connection, connection.begin():
            config.attributes["connection"] = connection
            operation(config, revision)
    finally:
        engine.dispose()


def upgrade_database(url: str | URL, revision: str = "head") -> None:
    """Migrate the database at ``url`` up to ``revision`` (default: the newest)."""
    _run(url, command.upgrade, revision)


def downgrade_database(url: str | URL, revision: str) -> None:
    """Migrate the database at ``url`` down to ``revision`` (``base``: drop every table)."""
    _run(url, command.downgrade, revision)


def current_revision(url: str | URL) -> str | None:
    """The revision the database at ``url`` is at; ``None`` before the first migration."""
    engine = make_engine(url)
    try:
        with engine.connect() as connection:
            return MigrationContext.configure(connection).get_current_revision()
    finally:
        engine.dispose()
