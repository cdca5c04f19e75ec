"""Soak test of the service (run by hand: ``python bench/soak.py [--duration-s 600]``).

Starts ``ukc serve`` on the embedded default (SQLite database and queue, one worker child) in
a fresh data directory on a loopback port, then drives it for ``--duration-s`` seconds
(default 600) with ``--clients`` threads (default 4), each on one keep-alive connection, with
a mix of

- cached encounters (the contract's sample, solved once before) and uncached ones (a new
  separation each time: solved and stored),
- steady squats (cached and uncached speeds),
- UKC point checks (cached and uncached speeds),
- batch submissions of two encounter cases (run by the worker), each followed to the end,
- list reads (``/v1/jobs``, ``/v1/encounters``).

Every ``--sample-s`` seconds (default 5) the resident memory (VmRSS) of the API process and of
its worker children is read from ``/proc``.  Printed: requests and their status codes by
kind, latency p50/p95/max, connection errors, the batches submitted / done / lost, and the
RSS of the API and of the workers: the median over the first minute after a warm-up minute
against the median over the last minute, and their ratio.  The run passes when there is no
5xx, no connection reset, no batch lost or left unfinished, and the API's RSS ends within
``--rss-tolerance`` (default 10 %) of where it was after the warm-up; the exit code says so
(0 pass, 1 fail).
"""

from __future__ import annotations

import argparse
import http.client
import json
import os
import random
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter, defaultdict
from pathlib import Path

from bench_http import ENCOUNTER, SQUAT

CHECK = {"ship": {"hull": {"library": "gourlay_containership"}, "speed_kn": 10.0,
                  "draft_fwd_m": 11.8, "draft_aft_m": 12.0, "gm_m": 1.5},
         "water": {"charted_depth_m": 14.2, "water_level_m": 1.3},
         "waves": {"significant_height_m": 1.0, "peak_period_s": 8.0, "direction_deg": 250.0},
         "policy": {"net_ukc_m": 0.5}}

MIX = [("encounter_cached", 25), ("encounter_new", 8), ("squat_cached", 15), ("squat_new", 10),
       ("check_cached", 15), ("check_new", 7), ("batch", 3), ("list", 17)]
"""Kinds of request and their weights."""


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def rss_kb(pid: int) -> int | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


def children(pid: int) -> list[int]:
    out = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out += [int(p) for p in (task / "children").read_text().split()]
        except OSError:
            pass
    return out


class Client:
    """One keep-alive connection; reconnects (and counts it) when the server drops it."""

    def __init__(self, port: int):
        self.port = port
        self.connection = http.client.HTTPConnection("127.0.0.1", port, timeout=300)

    def call(self, method: str, path: str, body: dict | None = None) -> tuple[int, dict | None]:
        data = None if body is None else json.dumps(body).encode()
        headers = {"Content-Type": "application/json"} if data else {}
        self.connection.request(method, path, body=data, headers=headers)
        response = self.connection.getresponse()
        raw = response.read()
        try:
            return response.status, json.loads(raw) if raw else None
        except ValueError:
            return response.status, None

    def reset(self) -> None:
        self.connection.close()
        self.connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=300)


class Soak:
    def __init__(self, port: int, duration_s: float, clients: int, seed: int):
        self.port, self.duration_s, self.clients = port, duration_s, clients
        self.random = random.Random(seed)
        self.lock = threading.Lock()
        self.status: dict[str, Counter] = defaultdict(Counter)
        self.latency: dict[str, list[float]] = defaultdict(list)
        self.errors: Counter = Counter()
        self.batches: list[str] = []
        self.counter = 0

    def next_number(self) -> int:
        with self.lock:
            self.counter += 1
            return self.counter

    def request(self, kind: str) -> tuple[str, str, dict | None]:
        n = self.next_number()
        if kind == "encounter_cached":
            return "POST", "/v1/encounters", ENCOUNTER
        if kind == "encounter_new":
            return "POST", "/v1/encounters", {**ENCOUNTER, "separation_m": 150.0 + n * 1e-3}
        if kind == "squat_cached":
            return "POST", "/v1/squat", SQUAT
        if kind == "squat_new":
            return "POST", "/v1/squat", {**SQUAT, "ship": {**SQUAT["ship"],
                                                           "speed_kn": 4.0 + (n % 9000) * 1e-3}}
        if kind == "check_cached":
            return "POST", "/v1/ukc-checks", CHECK
        if kind == "check_new":
            return "POST", "/v1/ukc-checks", {**CHECK, "ship": {**CHECK["ship"],
                                                                "speed_kn": 5.0 + n * 1e-4}}
        if kind == "batch":
            return "POST", "/v1/batches", {"cases": [
                {**ENCOUNTER, "separation_m": 300.0 + n * 1e-3},
                {**ENCOUNTER, "kind": "overtaking", "separation_m": 300.0 + n * 1e-3}]}
        path = self.random.choice(["/v1/jobs?limit=20", "/v1/encounters?limit=20"])
        return "GET", path, None

    def drive(self, deadline: float) -> None:
        client = Client(self.port)
        kinds, weights = zip(*MIX, strict=True)
        rng = random.Random(self.random.random())
        while time.monotonic() < deadline:
            kind = rng.choices(kinds, weights)[0]
            method, path, body = self.request(kind)
            start = time.perf_counter()
            try:
                status, answer = client.call(method, path, body)
            except (OSError, http.client.HTTPException) as exc:
                with self.lock:
                    self.errors[f"{kind}: {type(exc).__name__}"] += 1
                client.reset()
                continue
            elapsed = time.perf_counter() - start
            with self.lock:
                self.status[kind][status] += 1
                self.latency[kind].append(elapsed)
                if kind == "batch" and status == 202 and answer:
                    self.batches.append(answer["id"])

    def run(self) -> None:
        deadline = time.monotonic() + self.duration_s
        threads = [threading.Thread(target=self.drive, args=(deadline,), daemon=True)
                   for _ in range(self.clients)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()


def sample_memory(pid: int, stop: threading.Event, every_s: float, out: list) -> None:
    start = time.monotonic()
    while not stop.is_set():
        workers = [rss_kb(c) for c in children(pid)]
        out.append((time.monotonic() - start, rss_kb(pid),
                    sum(w for w in workers if w is not None)))
        stop.wait(every_s)


def wait_ready(port: int, server: subprocess.Popen, timeout_s: float = 300.0) -> None:
    client = Client(port)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if server.poll() is not None:
            sys.exit("ukc serve exited before it was ready")
        try:
            if client.call("GET", "/readyz")[0] == 200:
                return
        except OSError:
            client.reset()
        time.sleep(0.3)
    sys.exit("ukc serve was not ready in time")


def follow_batches(port: int, ids: list[str], timeout_s: float) -> Counter:
    client = Client(port)
    deadline = time.monotonic() + timeout_s
    states: Counter = Counter()
    pending = list(ids)
    while pending and time.monotonic() < deadline:
        still = []
        for job_id in pending:
            status, job = client.call("GET", f"/v1/jobs/{job_id}")
            if status == 200 and job["status"] in ("done", "failed", "cancelled"):
                states[job["status"]] += 1
            else:
                still.append(job_id)
        pending = still
        if pending:
            time.sleep(1.0)
    states["unfinished"] += len(pending)
    return states


def window_median(samples: list, column: int, start_s: float, end_s: float) -> float:
    values = [s[column] for s in samples if start_s <= s[0] < end_s and s[column]]
    return statistics.median(values) if values else float("nan")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration-s", type=float, default=600.0)
    parser.add_argument("--clients", type=int, default=4)
    parser.add_argument("--sample-s", type=float, default=5.0)
    parser.add_argument("--rss-tolerance", type=float, default=0.10)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    data_dir = Path(tempfile.mkdtemp(prefix="ukc-soak-"))
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("UKC_")}
    env.update({"UKC_PORT": str(port), "UKC_DATA_DIR": str(data_dir), "UKC_WORKERS": "1",
                "UKC_RATE_LIMIT_PER_MINUTE": "0", "UKC_QUOTA_JOBS": "0",
                "UKC_QUOTA_CASES": "0", "UKC_LOG_LEVEL": "warning"})
    log = open(data_dir / "serve.log", "w")  # noqa: SIM115 - closed at the end
    server = subprocess.Popen([sys.executable, "-m", "app.cli", "serve"], env=env,
                              stdout=log, stderr=subprocess.STDOUT)
    samples: list = []
    stop = threading.Event()
    try:
        wait_ready(port, server)
        warm = Client(port)  # the cached answers exist before the clock starts
        for path, body in (("/v1/encounters", ENCOUNTER), ("/v1/squat", SQUAT),
                           ("/v1/ukc-checks", CHECK)):
            warm.call("POST", path, body)
        sampler = threading.Thread(target=sample_memory,
                                   args=(server.pid, stop, args.sample_s, samples), daemon=True)
        sampler.start()
        soak = Soak(port, args.duration_s, args.clients, args.seed)
        began = time.monotonic()
        soak.run()
        ran_s = time.monotonic() - began
        batch_states = follow_batches(port, soak.batches, timeout_s=600.0)
        stop.set()
        sampler.join()
    finally:
        stop.set()
        server.terminate()
        try:
            server.wait(timeout=60)
        except subprocess.TimeoutExpired:
            server.kill()
        log.close()

    total = sum(sum(c.values()) for c in soak.status.values())
    print(f"soak: {ran_s:.0f} s, {args.clients} clients, {total} requests "
          f"({total / ran_s:.1f}/s), data in {data_dir}")
    print(f"{'kind':<18}{'requests':>9}  {'status codes':<28}{'p50 ms':>8}{'p95 ms':>8}"
          f"{'max ms':>9}")
    five_xx = 0
    for kind, _ in MIX:
        codes = soak.status[kind]
        five_xx += sum(n for code, n in codes.items() if code >= 500)
        times = sorted(soak.latency[kind]) or [float("nan")]
        p50, p95 = (times[min(int(q * len(times)), len(times) - 1)] * 1e3 for q in (0.5, 0.95))
        print(f"{kind:<18}{sum(codes.values()):>9}  "
              f"{', '.join(f'{c}: {n}' for c, n in sorted(codes.items())):<28}"
              f"{p50:>8.1f}{p95:>8.1f}{times[-1] * 1e3:>9.1f}")
    errors = sum(soak.errors.values())
    print(f"connection errors: {errors} {dict(soak.errors) if errors else ''}")
    print(f"batches: {len(soak.batches)} submitted, {dict(batch_states)}")
    end = samples[-1][0] if samples else 0.0
    first = (60.0, 120.0) if end > 240.0 else (0.25 * end, 0.5 * end)
    last = (end - 60.0, end + 1.0) if end > 240.0 else (0.75 * end, end + 1.0)
    api_first, api_last = (window_median(samples, 1, *first), window_median(samples, 1, *last))
    wk_first, wk_last = (window_median(samples, 2, *first), window_median(samples, 2, *last))
    print(f"RSS API:     {api_first / 1024:.1f} MiB ({first[0]:.0f}-{first[1]:.0f} s) -> "
          f"{api_last / 1024:.1f} MiB (last minute): x{api_last / api_first:.3f}")
    print(f"RSS workers: {wk_first / 1024:.1f} MiB -> {wk_last / 1024:.1f} MiB: "
          f"x{wk_last / wk_first:.3f}")
    print(f"RSS API peak {max(s[1] or 0 for s in samples) / 1024:.1f} MiB over "
          f"{len(samples)} samples")
    lost = batch_states.get("unfinished", 0) + (len(soak.batches) - sum(batch_states.values()))
    ok = (five_xx == 0 and errors == 0 and lost == 0 and batch_states.get("failed", 0) == 0
          and abs(api_last / api_first - 1.0) <= args.rss_tolerance)
    print("PASS" if ok else "FAIL", f"(5xx {five_xx}, connection errors {errors}, batches "
          f"lost or unfinished {lost}, API RSS within {args.rss_tolerance:.0%}: "
          f"{abs(api_last / api_first - 1.0) <= args.rss_tolerance})")
    if ok:
        shutil.rmtree(data_dir, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
