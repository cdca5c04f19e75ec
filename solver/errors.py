"""Exceptions raised by the solver for input it cannot accept.

Every exception names the offending input (``field``, a dotted path such as
``"hull.area_m2[3]"``) and a plain-words ``reason``, so that a web service can answer with a
422 and a command line with a one-line error without parsing messages.
"""

from __future__ import annotations


class SolverError(ValueError):
    """Base class: the request cannot be computed.

    Parameters
    ----------
    field : str
        Dotted path of the input at fault (``""`` when no single field is).
    reason : str
        Why it was refused, in plain words.
    """

    error_type = "invalid_input"
    """The ``type`` of the service's 422 detail for this error."""

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}" if field else reason)

    def prefixed(self, prefix: str) -> SolverError:
        """Return a copy of this error with ``prefix`` prepended to its field path."""
        field = f"{prefix}.{self.field}" if self.field else prefix
        return type(self)(field, self.reason)


class InputError(SolverError):
    """Malformed input: wrong shape, non-finite, non-increasing, negative, too few points."""


class PhysicsError(SolverError):
    """Well-formed but physically impossible input (draft >= depth, transcritical flow, ...)."""

    error_type = "physically_impossible"


class NotFiniteError(SolverError):
    """A computed result is NaN or infinite (the input lies where the theory breaks down).

    ``field`` names the input that led there when it is known, otherwise the path of the
    number in the result (``result.ships[0].steady.sinkage_lcf_m``).
    """

    error_type = "not_finite"
