"""The ORM models of the UKC service (SQLAlchemy 2 typed declarative mapping)."""

from app.models.api_key import API_KEY_SCOPES, ApiKey
from app.models.base import Base, UTCDateTime, new_id, utc_now
from app.models.encounter import Encounter
from app.models.job import JOB_STATUSES, Job
from app.models.job_result import JobResult
from app.models.ship import Ship
from app.models.ukc_check import UkcCheck
from app.models.worker import READINESS_PROBE_ID, ReadinessProbe, Worker

__all__ = [
    "API_KEY_SCOPES",
    "ApiKey",
    "Base",
    "Encounter",
    "JOB_STATUSES",
    "Job",
    "JobResult",
    "READINESS_PROBE_ID",
    "ReadinessProbe",
    "Ship",
    "UkcCheck",
    "UTCDateTime",
    "new_id",
    "utc_now",
    "Worker",
]
