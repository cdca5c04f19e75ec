"""Alembic environment of the UKC database.

The database comes, in this order, from a connection handed over by ``app.db.migrate``
(``config.attributes["connection"]``), from the ``sqlalchemy.url`` option, or from the service
settings (``UKC_DATABASE_URL``, else SQLite under ``UKC_DATA_DIR``).  SQLite migrations run in
batch mode (table copy) where ALTER is not supported, and inside one transaction like
PostgreSQL's.  Every online migration first takes the migration lock
(``app.db.migrate.serialise_migrations``), so concurrent migrators run one after the other.
"""

from __future__ import annotations

from alembic import context
from sqlalchemy.engine import Connection

from app.core.config import get_settings
from app.db.engine import make_engine
from app.db.migrate import migration_connection, serialise_migrations
from app.models import Base

config = context.config
target_metadata = Base.metadata


def database_url() -> str:
    return config.get_main_option("sqlalchemy.url") or get_settings().resolved_database_url


def run_with(connection: Connection) -> None:
    context.configure(
        connection=connection,
        target_metadata=target_metadata,
        render_as_batch=connection.dialect.name == "sqlite",
        transactional_ddl=True,
        compare_type=True,
    )
    with context.begin_transaction():
        serialise_migrations(connection)
        context.run_migrations()


def run_offline() -> None:
    """``alembic upgrade --sql``: print the SQL instead of running it."""
    context.configure(url=database_url(), target_metadata=target_metadata,
                      literal_binds=True, dialect_opts={"paramstyle": "named"})
    with context.begin_transaction():
        context.run_migrations()


def run_online() -> None:
    connection = config.attributes.get("connection")
    if connection is not None:
        run_with(connection)
        return
    engine = make_engine(database_url())
    try:
        with migration_connection(engine) as connection:
            run_with(connection)
            connection.commit()
    finally:
        engine.dispose()


if context.is_offline_mode():
    run_offline()
else:
    run_online()
