"""Every result is checked finite before it is returned or stored (issue 16, item 3).

JSON has no NaN or infinity: the service's encoder writes them as ``null``, which a client
reads as "no value" where the schema promises a number.  :func:`ensure_finite` walks an answer
(a pydantic model, dicts, lists, tuples, numpy arrays and scalars) and raises
:class:`solver.errors.NotFiniteError` -- a ``SolverError``, so a 422 with ``"type":
"not_finite"`` through the service's handler, an ``invalid`` case in a batch -- at the first
number that is not finite.  ``None`` is left alone: it is what a result says on purpose where
its schema allows no value (an empirical formula outside its range, the wave field off the free
surface).

Use it on every new result path before returning or storing it::

    return ensure_finite(SquatResponse(...))
    answer = ensure_finite(solve(...).model_dump(), field="ship.speed_kn")
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, TypeVar

import numpy as np
from pydantic import BaseModel

from solver.errors import NotFiniteError

T = TypeVar("T")


def first_non_finite(value: Any, path: str = "result") -> tuple[str, float] | None:
    """The path and value of the first NaN or infinity in ``value``, or ``None``."""
    if isinstance(value, bool) or value is None or isinstance(value, str | bytes):
        return None
    if isinstance(value, float | np.floating):
        return None if math.isfinite(value) else (path, float(value))
    if isinstance(value, int | np.integer):
        return None
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            bad = np.argwhere(~np.isfinite(value))
            if bad.size:
                index = "".join(f"[{i}]" for i in bad[0])
                return f"{path}{index}", complex(value[tuple(bad[0])]).real
            return None
        value = value.tolist()
    if isinstance(value, complex):
        return None if math.isfinite(value.real) and math.isfinite(value.imag) else (
            path, value.real if not math.isfinite(value.real) else value.imag)
    if isinstance(value, BaseModel):
        items = ((name, getattr(value, name)) for name in type(value).model_fields)
        return _first_of(items, path)
    if isinstance(value, Mapping):
        return _first_of(value.items(), path)
    if isinstance(value, list | tuple):
        for i, item in enumerate(value):
            found = first_non_finite(item, f"{path}[{i}]")
            if found is not None:
                return found
    return None


def _first_of(items, path: str) -> tuple[str, float] | None:
    for key, item in items:
        found = first_non_finite(item, f"{path}.{key}")
        if found is not None:
            return found
    return None


def ensure_finite(value: T, field: str | None = None, path: str = "result") -> T:
    """``value`` itself when every number in it is finite.

    Parameters
    ----------
    value : pydantic model, dict, list, tuple, numpy array or number
        The answer about to be returned or stored.
    field : str, optional
        The request field that led to it, when known: the error names it (and the result
        path in its reason); otherwise the error names the result path.
    path : str
        Prefix of result paths (``result``).

    Raises
    ------
    NotFiniteError
        At the first NaN or infinity.
    """
    found = first_non_finite(value, path)
    if found is None:
        return value
    where, number = found
    raise NotFiniteError(field or where, f"the computed {where} is {number} (not a finite "
                         "number): the input lies where the theory breaks down")
