"""The linear dispersion relation of surface gravity waves, vectorised.

``omega^2 = g k tanh(k h)`` (Airy): the wavenumber ``k`` (rad/m) of a wave of angular frequency
``omega`` (rad/s) in water of depth ``h`` (m); ``h = None`` or infinite is deep water,
``k = omega^2 / g``.  :func:`solver.panel.radiation.finite_depth_wavenumber` solves the same
relation for one frequency; this module solves it for arrays (the spectra and the closed-form
motions of :mod:`solver.seakeeping` evaluate it at hundreds of frequencies per call).
"""

from __future__ import annotations

import math

import numpy as np

from solver.constants import GRAVITY_M_S2


def wavenumber(omega, depth_m: float | None, gravity: float = GRAVITY_M_S2) -> np.ndarray:
    """Wavenumber of the linear dispersion relation ``omega^2 = g k tanh(k h)``, rad/m.

    Newton's method on ``f(k) = g k tanh(kh) - omega^2`` (increasing and concave in ``k``),
    started from the explicit approximation of Fenton & McKee (1990), ``k h = (omega^2 h / g)
    coth((omega sqrt(h/g))^{3/2})^{2/3}`` (within 1.5 %), so that three or four steps reach
    1e-14 relative.

    Parameters
    ----------
    omega : array_like
        Angular frequency, rad/s (>= 0; 0 gives 0).
    depth_m : float or None
        Water depth ``h``, m; ``None`` or ``inf`` for deep water.
    gravity : float
        ``g``, m/s^2.

    Returns
    -------
    ndarray
        ``k`` with the shape of ``omega``.
    """
    w = np.abs(np.asarray(omega, dtype=float))
    k_deep = w * w / gravity
    if depth_m is None or not np.isfinite(depth_m):
        return k_deep
    h = float(depth_m)
    nu = k_deep * h
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(nu > 0.0, k_deep / np.tanh(nu ** 0.75) ** (2.0 / 3.0), 0.0)
    positive = k > 0.0
    for _ in range(60):
        kh = k * h
        t = np.tanh(kh)
        f = gravity * k * t - w * w
        df = gravity * (t + kh * (1.0 - t * t))
        step = np.divide(f, df, out=np.zeros_like(k), where=positive)
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * np.maximum(k, 1e-300)):
            break
    return k


def wavelength(period_s, depth_m: float | None, gravity: float = GRAVITY_M_S2) -> np.ndarray:
    """Wavelength ``2 pi / k`` of waves of period ``period_s`` (s) in depth ``depth_m``, m."""
    period = np.asarray(period_s, dtype=float)
    return 2.0 * np.pi / wavenumber(2.0 * np.pi / period, depth_m, gravity)


def evanescent_wavenumbers(k_deep, depth_m: float, count: int) -> np.ndarray:
    """The evanescent roots ``k_n`` of ``k tan(k h) = -K`` (``K = omega^2/g``), one in each
    ``((n - 1/2) pi/h, n pi/h)``, ``n = 1..count``: the vertical modes ``cos k_n (z + h)``
    of the finite-depth eigenfunction expansions (John 1950).

    Bisection on ``f(x) = x sin x + K h cos x`` (``x = k h``; continuous, of opposite signs
    at the ends of each interval), vectorised over every ``K`` and mode; 60 halvings reach
    double precision.

    Parameters
    ----------
    k_deep : array_like
        ``K = omega^2 / g``, rad/m (>= 0).
    depth_m : float
        ``h``, m.
    count : int
        Number of roots.

    Returns
    -------
    ndarray
        Shape ``np.shape(k_deep) + (count,)``, rad/m.
    """
    h = float(depth_m)
    nu_h = np.asarray(k_deep, dtype=float) * h
    m = np.arange(1, int(count) + 1, dtype=float)
    lo = np.broadcast_to((m - 0.5) * math.pi, nu_h.shape + m.shape).copy()
    hi = np.broadcast_to(m * math.pi, lo.shape).copy()
    nh = nu_h[..., None]

    def f(x):
        return x * np.sin(x) + nh * np.cos(x)

    f_lo = f(lo)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        f_mid = f(mid)
        same = np.sign(f_mid) == np.sign(f_lo)
        lo = np.where(same, mid, lo)
        f_lo = np.where(same, f_mid, f_lo)
        hi = np.where(same, hi, mid)
    return 0.5 * (lo + hi) / h
