"""An application for the error-handling tests run under a real uvicorn process: the service's
own app (``UKC_`` settings from the environment) plus routes that fail on purpose."""

from __future__ import annotations

import errno
import sqlite3

from sqlalchemy.exc import OperationalError

from app.core.config import Settings
from app.main import create_app


def create():
    app = create_app(Settings())

    @app.get("/test/boom")
    def boom() -> dict:
        raise RuntimeError("kaboom")

    @app.get("/test/database-down")
    def database_down() -> dict:
        raise OperationalError("SELECT 1", {}, sqlite3.OperationalError("database is locked"))

    @app.get("/test/disk-full")
    def disk_full() -> dict:
        raise OSError(errno.ENOSPC, "No space left on device")

    return app
