"""The ``transit`` and ``ukc_check`` jobs: a transit or a point check too large to answer
within a request (``POST /v1/transits`` or ``POST /v1/ukc-checks`` with ``?mode=job``, or
``auto`` and a large estimated work or the request budget spent;
:mod:`app.services.stored_answers`).

Payload: ``{"request": the request as JSON (stored ships resolved), "request_hash": the hash
of its canonical form, "readable_by": the tenant whose stored inputs (wave runs) it may read,
null for all}``.  The answer is stored where an inline one is (the ``ukc_checks`` table, keyed
by the request hash) under the job's id, so ``GET /v1/transits/{job id}`` (or
``/v1/ukc-checks/{job id}``) serves it and an identical ``POST`` is answered from the cache.
A re-run after a worker died finds the answer stored and stores nothing twice.  Progress is
reported as the route points or the searches' checks are done (``"route point i of n"``,
``"check i of about n"``, at most every half second), which also stops the job once a cancel
was requested.
"""

from __future__ import annotations

from app.jobs.tasks import JobContext, register
from app.services.stored_answers import run_answer_job
from app.services.transit import TRANSIT
from app.services.ukc import CHECK


@register(TRANSIT.job_kind)
def transit_task(ctx: JobContext) -> dict:
    """Compute and store the queued transit; the job's result (``transit_id``, ``verdict``,
    ``cached``)."""
    ctx.progress(0.0, "building the route and the water level")
    return run_answer_job(TRANSIT, ctx)


@register(CHECK.job_kind)
def ukc_check_task(ctx: JobContext) -> dict:
    """Compute and store the queued point check; the job's result (``check_id``,
    ``verdict``, ``cached``)."""
    ctx.progress(0.0, "building the ship and the water")
    return run_answer_job(CHECK, ctx)
