"""The Doppler-shifted radiation condition of Yuan, Incecik & Day 2014, s. 2.3
(after Das & Cheung 2012).

A body advancing at speed ``u0`` in +x and oscillating at the encounter frequency ``omega_e``
sheds scattered waves; at a point of the control surface seen from the source at polar angle
``alpha`` (from the direction of advance, so ``alpha = 0`` is straight ahead), the ring-wave
system arrives with the local wavenumber ``k_s`` and direction rotated by ``theta`` from the
radial, given by

    u0 / c = sin(theta) / sin(alpha)                                  (10)
    c^2 = (g / k_s) tanh(k_s d)                                        (11)
    omega_s = omega_e + u0 k_s cos(alpha - theta)                      (12)
    omega_s^2 = g k_s tanh(k_s d)                                      (13)

which combine, with ``kappa = k_s u0^2 / g``, ``tau = u0 omega_e / g`` and ``F_h = u0 /
sqrt(g d)``, into eq 14 (eq 15 in deep water).  This module solves eq 10-13 in their
dimensional form -- ``(omega_e + u0 k cos(alpha - theta(k)))^2 = g k tanh(k d)`` with
``sin theta(k) = u0 sin(alpha) / c(k)`` -- so that ``u0 -> 0`` reduces smoothly to the
finite-depth dispersion relation ``omega^2 = g k tanh(k d)``, ``theta = 0`` and the Sommerfeld
condition eq 27.

The ring wave is the longest of the wave systems (the smallest root ``k``); where eq 10-13 have
no ring-wave root the point lies on the quiescent part ``S_c2`` of the control surface (eq 26):
the paper's numerical rule ("if there is no solution ... S_c2").  For ``tau > 1/4`` that is a
sector ahead.  Its edge is not exactly the paper's analytic point D of eq 22-24 (``alpha =
2 theta``, ``cos(theta_c) = 1 / (4 tau)``, deep water): D does solve eq 10-13 (exactly), but on
the shorter branch ``kappa = 1 / (4 cos^2 theta_c)``, while the ring-wave branch ends a little
further ahead, where its root meets that branch and disappears (measured: edge ``alpha`` 1.10
against D's 1.17 at ``tau = 0.3``, 1.62 / 1.79 at 0.4, 2.04 / 2.28 at 0.6, 2.36 / 2.64 at 1.0).
:func:`critical_angle` gives eq 24 for comparison; :func:`ring_wave` follows the roots.  On the
x-axis the roots are eq 17-21.

Vectorised over points: the roots are bracketed on one logarithmic wavenumber grid for all
points at once and refined by bisection, all points together.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solver.constants import GRAVITY_M_S2

_GRID_POINTS = 4000
_BISECTIONS = 80


@dataclass(frozen=True)
class RingWave:
    """Local wavenumber and rotation of the ring-wave system at control-surface points.

    Attributes
    ----------
    wavenumber : ndarray
        ``k_s`` (rad/m); 0 where no scattered wave arrives (``S_c2``).
    rotation : ndarray
        ``theta`` (rad); 0 on ``S_c2``.
    reached : ndarray of bool
        True on ``S_c1`` (eq 25 applies), False on ``S_c2`` (eq 26).
    """

    wavenumber: np.ndarray
    rotation: np.ndarray
    reached: np.ndarray


def _tanh_kd(k, depth):
    return np.ones_like(k) if depth is None or not np.isfinite(depth) else np.tanh(k * depth)


def _residual(k, alpha, speed, omega, depth, gravity):
    """Eq 12-13 residual ``(omega_e + u0 k cos(alpha - theta))^2 - g k tanh(k d)`` and the
    validity of ``theta`` (``|sin theta| <= 1``)."""
    t = _tanh_kd(k, depth)
    sin_theta = speed * np.sin(alpha) * np.sqrt(k / (gravity * t))
    valid = np.abs(sin_theta) <= 1.0
    theta = np.arcsin(np.clip(sin_theta, -1.0, 1.0))
    omega_s = omega + speed * k * np.cos(alpha - theta)
    return omega_s ** 2 - gravity * k * t, valid, theta


def deep_water_wavenumber(omega: float, gravity: float = GRAVITY_M_S2) -> float:
    return omega * omega / gravity


def finite_depth_wavenumber(omega: float, depth: float | None,
                            gravity: float = GRAVITY_M_S2) -> float:
    """Root of ``omega^2 = g k tanh(k d)`` (the zero-speed limit, eq 27), rad/m."""
    k = deep_water_wavenumber(omega, gravity)
    if depth is None or not np.isfinite(depth):
        return k
    k = max(k, omega / np.sqrt(gravity * depth))
    for _ in range(60):  # Newton on f(k) = g k tanh(kd) - omega^2, monotone and convex
        t = np.tanh(k * depth)
        f = gravity * k * t - omega * omega
        df = gravity * (t + k * depth * (1.0 - t * t))
        step = f / df
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return float(k)


def ring_wave(alpha, speed: float, omega: float, depth: float | None = None,
              gravity: float = GRAVITY_M_S2) -> RingWave:
    """Solve eq 10-13 for the ring-wave ``k_s`` and ``theta`` at polar angles ``alpha``.

    Parameters
    ----------
    alpha : array_like
        Polar angle of each control-surface point seen from the source, rad, measured from the
        direction of advance (+x): 0 ahead, pi astern.
    speed : float
        Forward speed ``u0``, m/s (>= 0).
    omega : float
        Encounter frequency ``omega_e``, rad/s (> 0).
    depth : float, optional
        Water depth ``d``, m (None: deep water).

    Returns
    -------
    RingWave
    """
    alpha = np.atleast_1d(np.asarray(alpha, dtype=float))
    if speed == 0.0:
        k0 = finite_depth_wavenumber(omega, depth, gravity)
        return RingWave(np.full(alpha.shape, k0), np.zeros(alpha.shape),
                        np.ones(alpha.shape, dtype=bool))
    k_ref = finite_depth_wavenumber(omega, depth, gravity)
    grid = k_ref * np.logspace(-4, 4, _GRID_POINTS)
    f, valid, _ = _residual(grid[None, :], alpha[:, None], speed, omega, depth, gravity)
    change = (np.sign(f[:, :-1]) != np.sign(f[:, 1:])) & valid[:, :-1] & valid[:, 1:]
    reached = change.any(axis=1)
    first = np.argmax(change, axis=1)
    lo = np.where(reached, grid[first], k_ref)
    hi = np.where(reached, grid[np.minimum(first + 1, grid.size - 1)], k_ref)
    f_lo = _residual(lo, alpha, speed, omega, depth, gravity)[0]
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        f_mid = _residual(mid, alpha, speed, omega, depth, gravity)[0]
        same = np.sign(f_mid) == np.sign(f_lo)
        lo = np.where(same, mid, lo)
        f_lo = np.where(same, f_mid, f_lo)
        hi = np.where(same, hi, mid)
    k = 0.5 * (lo + hi)
    theta = _residual(k, alpha, speed, omega, depth, gravity)[2]
    return RingWave(np.where(reached, k, 0.0), np.where(reached, theta, 0.0), reached)


def axis_wavelengths(tau: float) -> dict[str, float | None]:
    """Dimensionless wavelengths ``gamma = lambda g / u0^2`` on the x-axis, deep water (eq 18-21).

    ``gamma1``, ``gamma2`` ahead (they exist only for ``tau < 1/4``), ``gamma3``, ``gamma4``
    astern.  ``gamma1`` and ``gamma3`` belong to the ring-wave system.
    """
    out: dict[str, float | None] = {"gamma1": None, "gamma2": None}
    if tau < 0.25:
        root = np.sqrt(1.0 - 4.0 * tau)
        out["gamma1"] = 4.0 * np.pi / (1.0 - 2.0 * tau - root)
        out["gamma2"] = 4.0 * np.pi / (1.0 - 2.0 * tau + root)
    root = np.sqrt(1.0 + 4.0 * tau)
    out["gamma3"] = 4.0 * np.pi / (1.0 + 2.0 * tau - root)
    out["gamma4"] = 4.0 * np.pi / (1.0 + 2.0 * tau + root)
    return out


def critical_angle(tau: float) -> float | None:
    """Eq 24 (deep water): ``cos(theta_c) = 1 / (4 tau)``; None for ``tau < 1/4``."""
    if tau < 0.25:
        return None
    return float(np.arccos(1.0 / (4.0 * tau)))
