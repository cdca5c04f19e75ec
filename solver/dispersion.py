"""The linear dispersion relation of surface gravity waves, vectorised.

``omega^2 = g k tanh(k h)`` (Airy): the wavenumber ``k`` (rad/m) of a wave of angular frequency
``omega`` (rad/s) in water of depth ``h`` (m); ``h = None`` or infinite is deep water,
``k = omega^2 / g``.  :func:`solver.panel.radiation.finite_depth_wavenumber` solves the same
relation for one frequency; this module solves it for arrays (the spectra and the closed-form
motions of :mod:`solver.seakeeping` evaluate it at hundreds of frequencies per call).
"""

from __future__ import annotations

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
