"""Deployment files: the compose file parses (no engine runs here, so that is as far as it can
be checked) and, read as YAML, gives the worker its own health check, keeps Redis' append-only
file in a named volume and holds no literal secret (they come from a git-ignored `.env`); the
image is slim, non-root, health-checked and carries what `ukc serve` needs; `ukc worker --check`
and the forwarded-headers setting are tried for real."""

import http.client
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from urllib.parse import urlsplit

import pytest
import yaml
from fastapi.testclient import TestClient

from app.core.config import Settings
from app.db.engine import dispose_engines
from app.db.migrate import upgrade_database
from app.main import create_app
from tests.faults import HANG_GUARD_S, Serve, free_port, service_environment, wait_for

ROOT = Path(__file__).resolve().parent.parent


def compose_command() -> list[str] | None:
    if shutil.which("docker-compose"):
        return ["docker-compose"]
    if shutil.which("docker"):
        probe = subprocess.run(["docker", "compose", "version"], capture_output=True)
        if probe.returncode == 0:
            return ["docker", "compose"]
    return None


def test_compose_file_is_accepted_by_docker_compose_config():
    command = compose_command()
    if command is None:
        pytest.skip("docker compose is not installed: compose file not validated")
    run = subprocess.run([*command, "-f", str(ROOT / "docker-compose.yml"), "config", "-q"],
                         capture_output=True, text=True, timeout=60,
                         env={**os.environ, "UKC_API_KEYS": "ops-key:admin"})
    assert run.returncode == 0, run.stderr


def test_dockerfile_is_slim_non_root_and_health_checked():
    text = (ROOT / "Dockerfile").read_text()
    assert "-slim" in text
    assert "\nUSER " in text and "USER root" not in text
    assert "HEALTHCHECK" in text and "/healthz" in text
    for directory in ("solver", "app", "migrations"):
        assert f"COPY {directory} ./{directory}" in text


# --- the compose file, read as YAML -------------------------------------------------------------

INTERPOLATION = re.compile(r"^\$\{[A-Z0-9_]+(:?[?-][^}]*)?\}$")
SECRET_NAMES = re.compile(r"PASSWORD|API_KEYS|SECRET|TOKEN", re.IGNORECASE)


def compose() -> dict:
    return yaml.safe_load((ROOT / "docker-compose.yml").read_text())


def environment_of(service: dict, document: dict) -> dict[str, str]:
    """A service's environment with YAML merge keys resolved (``yaml.safe_load`` does)."""
    environment = service.get("environment", {})
    if isinstance(environment, list):
        environment = dict(item.split("=", 1) for item in environment)
    return {str(k): str(v) for k, v in environment.items()}


def strings(node):
    if isinstance(node, dict):
        for key, value in node.items():
            yield from strings(key)
            yield from strings(value)
    elif isinstance(node, list):
        for item in node:
            yield from strings(item)
    elif isinstance(node, str):
        yield node


def test_the_worker_has_its_own_health_check_not_the_apis_http_one():
    services = compose()["services"]
    worker = services["worker"]
    assert worker["command"] == ["ukc", "worker"]
    test = worker["healthcheck"]["test"]
    assert test == ["CMD", "ukc", "worker", "--check"]
    assert "/healthz" not in " ".join(test) and "disable" not in worker["healthcheck"]
    assert "healthcheck" not in services["api"]  # the image's: GET /healthz


def test_redis_appends_to_a_file_in_a_named_volume():
    document = compose()
    redis = document["services"]["redis"]
    command = redis["command"]
    assert command[command.index("--appendonly") + 1] == "yes"
    directory = command[command.index("--dir") + 1]
    mounts = {mount.split(":")[1]: mount.split(":")[0] for mount in redis["volumes"]}
    assert directory in mounts
    assert mounts[directory] in document["volumes"]  # named, not a bind mount nor anonymous
    postgres = document["services"]["postgres"]
    assert any(m.split(":")[0] in document["volumes"] for m in postgres["volumes"])


def test_no_secret_is_literal_in_the_compose_file():
    document = compose()
    for name, service in document["services"].items():
        for key, value in environment_of(service, document).items():
            if SECRET_NAMES.search(key):
                assert INTERPOLATION.match(value), f"{name}: {key} is literal"
    for text in strings(document):
        for url in re.findall(r"[a-z+]+://[^\s\"']+", text):
            password = urlsplit(url).password
            if password is not None:
                assert password.startswith("${"), f"literal password in {url}"


def test_secrets_come_from_a_git_ignored_env_file_with_a_committed_example():
    required = set(re.findall(r"\$\{([A-Z0-9_]+):\?", (ROOT / "docker-compose.yml").read_text()))
    assert required >= {"POSTGRES_PASSWORD", "UKC_API_KEYS"}
    example = (ROOT / ".env.example").read_text()
    defined = {line.split("=", 1)[0] for line in example.splitlines()
               if line and not line.startswith("#") and "=" in line}
    assert required <= defined
    assert ".env" in (ROOT / ".gitignore").read_text().splitlines()
    assert ".env" in (ROOT / ".dockerignore").read_text().splitlines()
    if shutil.which("git") and (ROOT / ".git").exists():
        ignored = subprocess.run(["git", "-C", str(ROOT), "check-ignore", "-q", ".env"])
        assert ignored.returncode == 0
        tracked = subprocess.run(["git", "-C", str(ROOT), "check-ignore", "-q",
                                  ".env.example"])
        assert tracked.returncode == 1


# --- ukc worker --check --------------------------------------------------------------------------

@pytest.mark.slow
def test_worker_check_is_healthy_only_while_a_worker_of_this_host_beats(tmp_path):
    env = service_environment(UKC_DATA_DIR=str(tmp_path), UKC_JOB_HEARTBEAT_S="0.5",
                              UKC_JOB_STALE_S="3")

    def check() -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "app.cli", "worker", "--check"], env=env,
                              capture_output=True, text=True, timeout=HANG_GUARD_S)

    upgrade_database(f"sqlite:///{tmp_path / 'ukc.db'}")
    before = check()
    assert before.returncode == 1
    assert before.stderr.startswith("error: no worker on ") and len(
        before.stderr.strip().splitlines()) == 1
    worker = subprocess.Popen([sys.executable, "-m", "app.cli", "worker"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        healthy = wait_for(lambda: (run := check()).returncode == 0 and run,
                           what="the worker's first beat")
        assert "1 live worker(s)" in healthy.stdout
    finally:
        worker.terminate()
        worker.wait(timeout=HANG_GUARD_S)
    assert check().returncode == 1  # a stopped worker deletes its row


def test_worker_check_of_an_unreachable_database_is_unhealthy(tmp_path):
    env = service_environment(UKC_DATABASE_URL=f"postgresql+psycopg://nobody@127.0.0.1:"
                              f"{free_port()}/none")
    run = subprocess.run([sys.executable, "-m", "app.cli", "worker", "--check"], env=env,
                         capture_output=True, text=True, timeout=HANG_GUARD_S)
    assert run.returncode == 1 and run.stderr.startswith("error: database:")


# --- forwarded headers ---------------------------------------------------------------------------

def forwarded_codes(client: TestClient, addresses: list[str]) -> list[int]:
    return [client.get("/v1/hulls", headers={"X-Forwarded-For": a}).status_code
            for a in addresses]


@pytest.mark.parametrize(("trusted", "expected"), [
    ("", [200, 200, 429, 429]),                  # default: ignored, one bucket (the peer's)
    ("192.0.2.7, 10.0.0.0/8", [200, 200, 429, 429]),  # the peer is not a trusted proxy
    ("testclient", [200, 200, 429, 200]),        # the peer is the proxy: per forwarded client
    ("*", [200, 200, 429, 200]),
])
def test_forwarded_headers_count_only_from_configured_proxies(tmp_path, trusted, expected):
    """Two requests per minute per client address; the last request comes from another
    forwarded address, which earns its own bucket only when the peer is trusted."""
    url = f"sqlite:///{tmp_path / 'ukc.db'}"
    upgrade_database(url)
    app = create_app(Settings(database_url=url, data_dir=tmp_path, rate_limit_per_minute=2,
                              forwarded_allow_ips=trusted))
    try:
        codes = forwarded_codes(TestClient(app), ["203.0.113.1"] * 3 + ["203.0.113.2"])
    finally:
        dispose_engines()
    assert codes == expected


@pytest.mark.slow
def test_ukc_serve_ignores_forwarded_headers_from_localhost_by_default(tmp_path):
    """uvicorn on its own trusts X-Forwarded-For from 127.0.0.1; ``ukc serve`` does not, unless
    UKC_FORWARDED_ALLOW_IPS says so."""
    env = service_environment(UKC_DATA_DIR=str(tmp_path), UKC_WORKERS="0",
                              UKC_RATE_LIMIT_PER_MINUTE="2")
    service = Serve(env, tmp_path / "serve.log").start()
    try:
        codes = []
        for address in ["203.0.113.1", "203.0.113.2", "203.0.113.3"]:
            connection = http.client.HTTPConnection("127.0.0.1", service.port, timeout=30)
            connection.request("GET", "/v1/hulls", headers={"X-Forwarded-For": address})
            codes.append(connection.getresponse().status)
            connection.close()
    finally:
        service.stop()
    assert codes == [200, 200, 429]
