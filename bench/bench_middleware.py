"""Benchmark: what the request-context and rate-limit middlewares add to one request
(run by hand: ``python bench/bench_middleware.py``).

Both middlewares wrap a trivial ASGI app; the bare app is timed alongside in the same run, so the
figure printed is the difference of the two and the ratio (min and median of repeats: the
machines are shared and noisy).
"""

from __future__ import annotations

import asyncio
import statistics
import time

from fastapi import FastAPI

from app.api.middleware import RequestContextMiddleware, RouteTemplates
from app.api.ratelimit import KeyRing, RateLimitMiddleware, TokenBucketLimiter
from app.api.routes.metrics import ServiceMetrics
from app.core.config import Settings
from app.core.logging import configure_logging

SCOPE = {"type": "http", "method": "GET", "path": "/x", "root_path": "",
         "client": ("10.0.0.1", 1), "headers": [(b"x-api-key", b"speed-key")]}


async def trivial(scope, receive, send):
    await send({"type": "http.response.start", "status": 200, "headers": []})
    await send({"type": "http.response.body", "body": b"ok"})


async def receive():
    return {"type": "http.request", "body": b"", "more_body": False}


async def send(message):
    pass


def per_request(app, n: int = 400) -> float:
    async def loop():
        start = time.perf_counter()
        for _ in range(n):
            await app(dict(SCOPE), receive, send)
        return (time.perf_counter() - start) / n
    return asyncio.run(loop())


def main(repeats: int = 7) -> None:
    configure_logging(Settings(log_level="warning"))
    routes = FastAPI()

    @routes.get("/x")
    def x() -> dict:
        return {}

    keyring = KeyRing("speed-key:read")
    wrapped = RequestContextMiddleware(
        RateLimitMiddleware(trivial, TokenBucketLimiter(10**9), keyring),
        ServiceMetrics(process_collectors=False), keyring, RouteTemplates(routes))
    bare_s, wrapped_s = [], []
    for _ in range(repeats):
        bare_s.append(per_request(trivial))
        wrapped_s.append(per_request(wrapped))
    print("per request (min / median of", repeats, "repeats of 400)")
    print(f"  bare ASGI app      : {min(bare_s) * 1e6:8.1f} / "
          f"{statistics.median(bare_s) * 1e6:8.1f} us")
    print(f"  with middlewares   : {min(wrapped_s) * 1e6:8.1f} / "
          f"{statistics.median(wrapped_s) * 1e6:8.1f} us")
    print(f"  overhead           : {(min(wrapped_s) - min(bare_s)) * 1e6:8.1f} us (min), "
          f"ratio {statistics.median(wrapped_s) / statistics.median(bare_s):.1f}x (median)")


if __name__ == "__main__":
    main()
