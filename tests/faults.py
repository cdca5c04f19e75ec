"""Fault-injection helpers: private Redis and PostgreSQL servers, a `ukc serve` process, a
keep-alive HTTP client that counts what it gets, polling with a hang guard.

The servers a fault test stops or empties are its own (a `redis-server` and a PostgreSQL
cluster on free ports under a temporary directory), never the machine's shared ones, so other
suites running at the same time are not disturbed.
"""

from __future__ import annotations

import http.client
import json
import os
import pwd
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

HANG_GUARD_S = 120.0
"""Longest any fault test waits for one thing (a hang guard, not a performance bound)."""

REPO = Path(__file__).resolve().parents[1]
POSTGRES_BIN = next(iter(sorted(Path("/usr/lib/postgresql").glob("*/bin"), reverse=True)),
                    None) if Path("/usr/lib/postgresql").is_dir() else None


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_for(predicate, timeout_s: float = HANG_GUARD_S, interval_s: float = 0.1,
             what: str = "the condition"):
    """Poll ``predicate`` until it returns something true; that value."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout_s:g} s waiting for {what}")
        time.sleep(interval_s)


class RedisServer:
    """A private `redis-server` without persistence: killed, it comes back empty."""

    def __init__(self, directory: Path):
        self.directory = directory
        self.port = free_port()
        self.process: subprocess.Popen | None = None

    @property
    def url(self) -> str:
        return f"redis://127.0.0.1:{self.port}/0"

    def start(self) -> None:
        self.process = subprocess.Popen(
            ["redis-server", "--bind", "127.0.0.1", "--port", str(self.port), "--save", "",
             "--appendonly", "no", "--dir", str(self.directory)],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wait_for(self.ping, timeout_s=30, what="redis-server to answer")

    def ping(self) -> bool:
        try:
            with socket.create_connection(("127.0.0.1", self.port), timeout=1) as sock:
                sock.sendall(b"PING\r\n")
                return sock.recv(16).startswith(b"+PONG")
        except OSError:
            return False

    def kill(self) -> None:
        """SIGKILL: everything it held is gone."""
        if self.process is not None and self.process.poll() is None:
            self.process.kill()
            self.process.wait(timeout=30)
        self.process = None

    def restart_empty(self) -> None:
        self.kill()
        self.start()


def can_run_postgres() -> str | None:
    """Why a private PostgreSQL cluster cannot be made here, or ``None``."""
    if POSTGRES_BIN is None or not (POSTGRES_BIN / "initdb").exists():
        return "no PostgreSQL server binaries (initdb) on this machine"
    if os.geteuid() != 0:
        return "a private PostgreSQL cluster is made as root (runuser postgres)"
    try:
        pwd.getpwnam("postgres")
    except KeyError:
        return "no postgres user"
    return None


class PostgresServer:
    """A private PostgreSQL cluster (trust authentication, fsync off) that a test may stop."""

    def __init__(self):
        self.directory = Path(tempfile.mkdtemp(prefix="ukc-fault-pg-"))
        user = pwd.getpwnam("postgres")
        os.chown(self.directory, user.pw_uid, user.pw_gid)
        self.data = self.directory / "data"
        self.port = free_port()
        self._as_postgres(POSTGRES_BIN / "initdb", "-D", self.data, "-A", "trust", "-U",
                          "postgres", "--no-sync", "-E", "UTF8")

    @property
    def url(self) -> str:
        return f"postgresql+psycopg://postgres@127.0.0.1:{self.port}/postgres"

    def _as_postgres(self, *command, check: bool = True) -> subprocess.CompletedProcess:
        return subprocess.run(["runuser", "-u", "postgres", "--", *map(str, command)],
                              capture_output=True, text=True, timeout=HANG_GUARD_S,
                              check=check, cwd=self.directory)

    def start(self) -> None:
        options = (f"-p {self.port} -k {self.directory} -c listen_addresses=127.0.0.1 "
                   "-c fsync=off -c max_connections=100")
        self._as_postgres(POSTGRES_BIN / "pg_ctl", "-D", self.data, "-o", options, "-l",
                          self.directory / "log", "-w", "-t", "60", "start")

    def stop(self) -> None:
        self._as_postgres(POSTGRES_BIN / "pg_ctl", "-D", self.data, "-m", "fast", "-w",
                          "-t", "60", "stop", check=False)

    def destroy(self) -> None:
        self.stop()
        shutil.rmtree(self.directory, ignore_errors=True)


def service_environment(**ukc: str) -> dict[str, str]:
    """The test's environment without its UKC_ settings, plus ``ukc`` (UKC_ names)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("UKC_")}
    env.update({"UKC_LOG_LEVEL": "warning", "UKC_RATE_LIMIT_PER_MINUTE": "0"})
    env.update({k: str(v) for k, v in ukc.items()})
    return env


class Serve:
    """`ukc serve` in a process of its own, its log in ``log_path``."""

    def __init__(self, env: dict[str, str], log_path: Path):
        self.port = free_port()
        self.env = {**env, "UKC_PORT": str(self.port)}
        self.log_path = log_path
        self.process: subprocess.Popen | None = None

    def start(self) -> Serve:
        log = open(self.log_path, "ab")  # noqa: SIM115 - closed with the process
        self.process = subprocess.Popen([sys.executable, "-m", "app.cli", "serve"],
                                        env=self.env, cwd=REPO, stdout=log, stderr=log)
        log.close()
        wait_for(lambda: self.get("/healthz")[0] == 200, what="ukc serve to answer")
        return self

    def get(self, path: str) -> tuple[int | None, dict]:
        try:
            connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=30)
            connection.request("GET", path)
            response = connection.getresponse()
            body = response.read()
            connection.close()
            return response.status, _json(body) | {"_headers": _headers(response)}
        except OSError:
            return None, {}

    def post(self, path: str, body: dict) -> tuple[int | None, dict]:
        connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
        connection.request("POST", path, json.dumps(body),
                           {"Content-Type": "application/json"})
        response = connection.getresponse()
        data = response.read()
        connection.close()
        return response.status, _json(data) | {"_headers": _headers(response)}

    def children(self) -> list[int]:
        out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(self.process.pid)],
                             capture_output=True, text=True).stdout
        return [int(p) for p in out.split()]

    def live_children(self) -> list[int]:
        return [pid for pid in self.children() if process_state(pid) not in (None, "Z")]

    def stop(self) -> None:
        if self.process is None or self.process.poll() is not None:
            return
        children = self.children()
        self.process.send_signal(signal.SIGTERM)
        try:
            self.process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait(timeout=30)
        for pid in children:  # belt and braces: nothing of ours outlives the test
            if process_state(pid) not in (None, "Z"):
                os.kill(pid, signal.SIGKILL)

    def log(self) -> str:
        return self.log_path.read_text(errors="replace")


def _headers(response) -> dict[str, str]:
    return {name.lower(): value for name, value in response.getheaders()}


def _json(body: bytes) -> dict:
    try:
        value = json.loads(body)
    except ValueError:
        return {"_raw": body[:200].decode(errors="replace")}
    return value if isinstance(value, dict) else {"_value": value}


def process_state(pid: int) -> str | None:
    """The state letter of ``pid`` (``Z`` a zombie), ``None`` when it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return None


@dataclass
class LoadReport:
    """What a keep-alive load client got: statuses, connection errors, 503s without
    Retry-After, 503 reasons, and the ids of the jobs it submitted (answered 202)."""

    statuses: Counter = field(default_factory=Counter)
    connection_errors: list[str] = field(default_factory=list)
    missing_retry_after: int = 0
    reasons: Counter = field(default_factory=Counter)
    submitted: list[str] = field(default_factory=list)
    last_ok_at: float = 0.0
    lock: threading.Lock = field(default_factory=threading.Lock)


class KeepAliveLoad:
    """``threads`` clients, each on one keep-alive connection, cycling through ``requests``
    (method, path, body or None) until stopped; a connection error is recorded and the client
    reconnects."""

    def __init__(self, port: int, requests: list[tuple[str, str, dict | None]], threads: int = 3,
                 pause_s: float = 0.05):
        self.port, self.requests, self.pause_s = port, requests, pause_s
        self.report = LoadReport()
        self.stopping = threading.Event()
        self.threads = [threading.Thread(target=self._run, args=(i,), daemon=True)
                        for i in range(threads)]

    def __enter__(self) -> KeepAliveLoad:
        for thread in self.threads:
            thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stopping.set()
        for thread in self.threads:
            thread.join(timeout=HANG_GUARD_S)

    def _run(self, index: int) -> None:
        connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
        step = index
        while not self.stopping.is_set():
            method, path, body = self.requests[step % len(self.requests)]
            step += 1
            try:
                headers = {"Content-Type": "application/json"} if body is not None else {}
                connection.request(method, path, None if body is None else json.dumps(body),
                                   headers)
                response = connection.getresponse()
                data = response.read()
            except (OSError, http.client.HTTPException) as exc:
                with self.report.lock:
                    self.report.connection_errors.append(f"{type(exc).__name__}: {exc}")
                connection.close()
                connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
                continue
            with self.report.lock:
                self.report.statuses[response.status] += 1
                if response.status < 500 and path != "/readyz":
                    self.report.last_ok_at = time.monotonic()
                if response.status == 503:
                    if response.getheader("Retry-After") is None:
                        self.report.missing_retry_after += 1
                    detail = _json(data).get("detail")
                    if isinstance(detail, list) and detail:
                        self.report.reasons[detail[0].get("reason", "")[:80]] += 1
                if response.status == 202:
                    self.report.submitted.append(_json(data)["id"])
            if response.getheader("Connection", "").lower() == "close":
                connection.close()
                connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
            self.stopping.wait(self.pause_s)
        connection.close()
