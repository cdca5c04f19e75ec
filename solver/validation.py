"""Checks of scalar and array inputs shared by every solver module.

Each raises :class:`solver.errors.InputError` naming the field and the reason in plain words.
"""

from __future__ import annotations

import math

import numpy as np

from solver.errors import InputError


def finite_number(value, name: str, *, optional: bool = False) -> float | None:
    """``value`` as a finite float (``None`` allowed when ``optional``)."""
    if value is None:
        if optional:
            return None
        raise InputError(name, "is required")
    if isinstance(value, bool):
        raise InputError(name, "must be a number, not a boolean")
    try:
        out = float(value)
    except (TypeError, ValueError) as exc:
        raise InputError(name, f"must be a number (got {value!r})") from exc
    if not math.isfinite(out):
        raise InputError(name, f"must be a finite number (got {out})")
    return out


def positive(value, name: str, *, optional: bool = False) -> float | None:
    """``value`` as a finite float > 0."""
    out = finite_number(value, name, optional=optional)
    if out is not None and out <= 0.0:
        raise InputError(name, f"must be positive (got {out:g})")
    return out


def non_negative(value, name: str) -> float:
    """``value`` as a finite float >= 0."""
    out = finite_number(value, name)
    if out < 0.0:
        raise InputError(name, f"must not be negative (got {out:g})")
    return out


def in_range(value, name: str, low: float | None = None, high: float | None = None, *,
             low_open: bool = False, high_open: bool = False, unit: str = "",
             optional: bool = False) -> float | None:
    """``value`` as a finite float in ``[low, high]`` (``(low`` with ``low_open``, ``high)``
    with ``high_open``; ``None`` bounds are open ends), else :class:`InputError` naming
    ``name`` and the range (``unit`` appended to the numbers, e.g. ``" m"``)."""
    out = finite_number(value, name, optional=optional)
    if out is None:
        return None
    below = low is not None and (out <= low if low_open else out < low)
    above = high is not None and (out >= high if high_open else out > high)
    if below or above:
        left = "" if low is None else f"{'(' if low_open else '['}{low:g}{unit}"
        right = "" if high is None else f"{high:g}{unit}{')' if high_open else ']'}"
        if low is None:
            words = f"must be {'less than' if high_open else 'at most'} {high:g}{unit}"
        elif high is None:
            words = f"must be {'more than' if low_open else 'at least'} {low:g}{unit}"
        else:
            words = f"must lie in {left}, {right}"
        raise InputError(name, f"{words} (got {out:g}{unit})")
    return out


def vector_in_range(values, name: str, low: float | None = None, high: float | None = None,
                    *, size: int | None = None, unit: str = "") -> np.ndarray:
    """:func:`finite_vector` whose every entry lies in ``[low, high]`` (``name[i]`` named)."""
    array = finite_vector(values, name, size)
    bad = np.flatnonzero(((array < low) if low is not None else False)
                         | ((array > high) if high is not None else False))
    if bad.size:
        in_range(float(array[bad[0]]), f"{name}[{bad[0]}]", low, high, unit=unit)
    return array


def coefficient(value, name: str) -> float:
    """A form coefficient: a finite float in (0, 1]."""
    out = finite_number(value, name)
    if not 0.0 < out <= 1.0:
        raise InputError(name, f"must lie in (0, 1] (got {out:g})")
    return out


def finite_vector(values, name: str, size: int | None = None) -> np.ndarray:
    """``values`` as a read-only 1-D float array, refusing non-finite entries (``name[i]``)
    and, with ``size``, any other number of entries."""
    try:
        array = np.array(values, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise InputError(name, "must be a list of numbers") from exc
    if size is not None and array.size != size:
        raise InputError(name, f"must be {size} numbers (got {array.size})")
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise InputError(f"{name}[{bad[0]}]", "must be a finite number (got NaN or infinity)")
    array.setflags(write=False)
    return array


def is_number(token: str) -> bool:
    """Whether a text token parses as a float."""
    try:
        float(token)
    except ValueError:
        return False
    return True


def vertex_array(values, name: str = "vertices", minimum: int = 1) -> np.ndarray:
    """``values`` as an ``(n, 3)`` float array of finite vertex coordinates, ``n >= minimum``."""
    try:
        vertices = np.array(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(name, "must be an (n, 3) array of numbers") from exc
    if vertices.ndim != 2 or vertices.shape[1] != 3 or vertices.shape[0] < minimum:
        raise InputError(name, f"must be an (n, 3) array, n >= {minimum} "
                         f"(got shape {vertices.shape})")
    bad = np.flatnonzero(~np.isfinite(vertices).all(axis=1))
    if bad.size:
        raise InputError(f"{name}[{bad[0]}]", "must be finite (got NaN or infinity)")
    return vertices


def face_indices(values, n_vertices: int, corners: int, name: str = "faces") -> np.ndarray:
    """``values`` as an ``(m, corners)`` int64 array of indices into ``n_vertices`` vertices."""
    faces = np.array(values)
    if faces.size == 0:
        raise InputError(name, "the mesh has no faces")
    if faces.ndim != 2 or faces.shape[1] != corners or not np.issubdtype(faces.dtype, np.integer):
        raise InputError(name, f"must be an (m, {corners}) array of vertex indices "
                         f"(got shape {faces.shape}, dtype {faces.dtype})")
    outside = np.flatnonzero(((faces < 0) | (faces >= n_vertices)).any(axis=1))
    if outside.size:
        raise InputError(f"{name}[{outside[0]}]",
                         f"refers to a vertex that does not exist (there are {n_vertices})")
    return faces.astype(np.int64)
