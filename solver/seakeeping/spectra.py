"""Wave spectra of a sea state: Pierson-Moskowitz, JONSWAP and the finite-depth TMA form.

All spectra are one-sided energy spectra of the surface elevation in angular frequency,
``S(omega)`` in m^2 s/rad, with ``m0 = int S d omega = Hs^2 / 16``.

- **Pierson-Moskowitz** in the two-parameter Bretschneider / ITTC form with the peak period
  (ITTC 1978; Bretschneider 1959)::

      S_PM(omega) = (5/16) Hs^2 omega_p^4 omega^-5 exp(-(5/4) (omega_p/omega)^4)

  whose ``m0`` is exactly ``Hs^2/16`` (``int A w^-5 exp(-B w^-4) dw = A/(4B)``).
- **JONSWAP** (Hasselmann et al. 1973, in the Pierson-Moskowitz shape above)::

      S_J(omega) = C(gamma) S_PM(omega) gamma^r,
      r = exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)),
      sigma = 0.07 (omega <= omega_p), 0.09 (omega > omega_p).

  ``C(gamma)`` restores ``m0 = Hs^2/16``.  By default it is computed **numerically** (the
  integral of ``S_PM gamma^r / S_PM``-weighted shape depends on ``gamma`` alone; adaptive
  quadrature to 1e-12, cached per ``gamma``), so ``m0`` is exact; ``normalisation="goda"``
  uses Goda's approximation ``C = 1 - 0.287 ln(gamma)`` (as in DNV-RP-C205 2010, sec. 3.5.5;
  about 0.3 % high in ``m0`` at ``gamma = 3.3``, several per cent off for ``gamma > 7``).
- **TMA** (Bouws, Guenther, Rosenthal & Vincent 1985): the JONSWAP spectrum times
  Kitaigorodskii's depth factor (Kitaigorodskii, Krasitskii & Zaslavskii 1975)::

      phi_K(omega, h) = tanh^2(kh) / (1 + 2 kh / sinh(2 kh)),    omega^2 = g k tanh(kh),

  the exact ratio ``[k^-3 dk/d omega]_h / [k^-3 dk/d omega]_deep`` (-> 1 in deep water,
  ``-> omega^2 h / (2 g)`` in shallow water).  Two choices of what ``Hs`` means (flag
  ``hs_is_local``): **local** (default: the user gives the Hs measured or forecast at the
  place; the TMA spectrum is rescaled numerically to ``m0 = Hs^2/16``) or **deep-water**
  (the JONSWAP of the given Hs is multiplied by ``phi_K`` unchanged, so the local Hs is
  smaller: ``4 sqrt(m0_TMA) < Hs``).

Sea-state checks (:func:`check_component`): ``Hs >= 0``, ``Tp > 0``, ``1 <= gamma <= 50``,
the steepness of the peak wave ``Hs / L_p <= 1/7`` with ``L_p`` the finite-depth wavelength at
``Tp`` (Michell's limiting steepness; Miche 1944 in finite depth), and the depth-limited
breaking ``Hs <= 0.78 h`` (McCowan 1894's breaker index).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy import integrate

from solver.constants import GRAVITY_M_S2
from solver.dispersion import wavenumber
from solver.errors import InputError, PhysicsError

SIGMA_BELOW = 0.07
"""JONSWAP peak width below the peak frequency (Hasselmann et al. 1973)."""
SIGMA_ABOVE = 0.09
"""JONSWAP peak width above the peak frequency."""
BREAKING_STEEPNESS = 1.0 / 7.0
"""Largest ``Hs / L_p`` accepted (Michell 1893 limiting steepness)."""
BREAKER_INDEX = 0.78
"""Largest ``Hs / h`` accepted (depth-limited breaking, McCowan 1894)."""
GAMMA_RANGE = (1.0, 50.0)
"""Accepted JONSWAP peak-enhancement factors."""
SPECTRA = ("jonswap", "pierson_moskowitz")


def _omega(omega) -> np.ndarray:
    return np.asarray(omega, dtype=float)


def pierson_moskowitz(omega, hs_m: float, tp_s: float) -> np.ndarray:
    """Two-parameter Pierson-Moskowitz (Bretschneider / ITTC) spectrum, m^2 s/rad.

    ``S(omega) = (5/16) Hs^2 omega_p^4 omega^-5 exp(-(5/4)(omega_p/omega)^4)``,
    ``omega_p = 2 pi / Tp`` (ITTC 1978); ``m0 = Hs^2 / 16`` exactly.

    Parameters
    ----------
    omega : array_like
        Angular frequency, rad/s (values <= 0 give 0).
    hs_m : float
        Significant wave height, m.
    tp_s : float
        Peak period, s.
    """
    w = _omega(omega)
    wp = 2.0 * math.pi / tp_s
    out = np.zeros_like(w)
    pos = w > 0.0
    x = wp / w[pos]
    x4 = x ** 4
    out[pos] = (5.0 / 16.0) * hs_m ** 2 / wp * x4 * x * np.exp(-1.25 * x4)
    return out


def _peak_shape(x, gamma: float):
    """``gamma^r`` at ``x = omega / omega_p``."""
    sigma = np.where(x <= 1.0, SIGMA_BELOW, SIGMA_ABOVE)
    return gamma ** np.exp(-((x - 1.0) ** 2) / (2.0 * sigma * sigma))


@lru_cache(maxsize=256)
def jonswap_normalisation(gamma: float) -> float:
    """``C(gamma)`` with ``int C S_PM gamma^r d omega = Hs^2/16`` (numerical, exact).

    In ``x = omega / omega_p`` the PM shape is ``(5/16) x^-5 exp(-1.25 x^-4)`` (times
    ``Hs^2 / omega_p``), so ``C`` depends on ``gamma`` alone; adaptive quadrature, split at
    the peak.
    """
    gamma = float(gamma)

    def shape(x):
        return (5.0 / 16.0) * x ** -5 * math.exp(-1.25 * x ** -4) * float(_peak_shape(x, gamma))

    total = 0.0
    for a, b in ((0.05, 0.8), (0.8, 1.0), (1.0, 1.25), (1.25, 3.0), (3.0, math.inf)):
        value, _ = integrate.quad(shape, a, b, epsabs=0.0, epsrel=1e-13, limit=200)
        total += value
    return (1.0 / 16.0) / total


def goda_normalisation(gamma: float) -> float:
    """Goda's approximation of ``C(gamma)``: ``1 - 0.287 ln(gamma)`` (DNV-RP-C205 2010)."""
    return 1.0 - 0.287 * math.log(gamma)


def jonswap(omega, hs_m: float, tp_s: float, gamma: float = 3.3,
            normalisation: str = "numerical") -> np.ndarray:
    """JONSWAP spectrum (Hasselmann et al. 1973), m^2 s/rad.

    ``S(omega) = C(gamma) S_PM(omega) gamma^exp(-(omega - omega_p)^2 / (2 sigma^2
    omega_p^2))``, ``sigma`` 0.07 below and 0.09 above the peak; ``S_PM`` of
    :func:`pierson_moskowitz`.

    Parameters
    ----------
    omega : array_like
        Angular frequency, rad/s.
    hs_m, tp_s : float
        Significant height (m) and peak period (s).
    gamma : float
        Peak enhancement factor (1 gives Pierson-Moskowitz).
    normalisation : {"numerical", "goda"}
        ``C(gamma)`` from quadrature (``m0 = Hs^2/16`` exactly; default) or Goda's
        ``1 - 0.287 ln(gamma)``.
    """
    if normalisation == "numerical":
        c = jonswap_normalisation(float(gamma))
    elif normalisation == "goda":
        c = goda_normalisation(float(gamma))
    else:
        raise InputError("normalisation", f"must be 'numerical' or 'goda' (got {normalisation!r})")
    w = _omega(omega)
    wp = 2.0 * math.pi / tp_s
    return c * pierson_moskowitz(w, hs_m, tp_s) * _peak_shape(w / wp, float(gamma))


def kitaigorodskii_factor(omega, depth_m: float | None, gravity: float = GRAVITY_M_S2, *,
                          wavenumber_rad_m=None) -> np.ndarray:
    """Kitaigorodskii's depth factor ``phi_K = tanh^2(kh) / (1 + 2kh / sinh(2kh))``.

    The exact ratio of ``k^-3 dk/d omega`` in depth ``h`` to its deep-water value (Bouws et al.
    1985; Kitaigorodskii et al. 1975), with ``k`` of ``omega^2 = g k tanh(kh)``.  1 in
    deep water (``depth_m`` None or infinite).  ``wavenumber_rad_m``: ``k(omega)`` when the
    caller has it.
    """
    w = _omega(omega)
    if depth_m is None or not np.isfinite(depth_m):
        return np.ones_like(w)
    k = wavenumber(w, depth_m, gravity) if wavenumber_rad_m is None else np.asarray(
        wavenumber_rad_m, dtype=float)
    kh = k * float(depth_m)
    out = np.ones_like(w)
    small = kh < 1e-8
    big = kh > 350.0
    mid = ~(small | big)
    out[small] = kh[small] ** 2 / 2.0          # tanh^2 ~ kh^2, 1 + 2kh/sinh 2kh ~ 2
    out[mid] = np.tanh(kh[mid]) ** 2 / (1.0 + 2.0 * kh[mid] / np.sinh(2.0 * kh[mid]))
    return out


def tma(omega, hs_m: float, tp_s: float, depth_m: float | None, gamma: float = 3.3,
        hs_is_local: bool = True, gravity: float = GRAVITY_M_S2, *,
        wavenumber_rad_m=None) -> np.ndarray:
    """TMA spectrum (Bouws, Guenther, Rosenthal & Vincent 1985): JONSWAP times ``phi_K``.

    Parameters
    ----------
    omega : array_like
        Angular frequency, rad/s.
    hs_m, tp_s, gamma : float
        As :func:`jonswap`.
    depth_m : float or None
        Water depth, m (None: deep water, the JONSWAP spectrum).
    hs_is_local : bool
        True (default): ``hs_m`` is the local significant height; the spectrum is rescaled so
        that its ``m0`` is ``hs_m^2 / 16`` (:func:`tma_rescale`).  False: ``hs_m`` is the deep-water
        height and the spectrum is ``S_J phi_K`` as it stands.
    wavenumber_rad_m : array_like, optional
        ``k(omega)`` in this depth when the caller has it.
    """
    w = _omega(omega)
    spectrum = jonswap(w, hs_m, tp_s, gamma) * kitaigorodskii_factor(
        w, depth_m, gravity, wavenumber_rad_m=wavenumber_rad_m)
    if hs_is_local and depth_m is not None and np.isfinite(depth_m) and hs_m > 0.0:
        spectrum = spectrum * tma_rescale(hs_m, tp_s, depth_m, gamma, gravity)
    return spectrum


@lru_cache(maxsize=1024)
def tma_rescale(hs_m: float, tp_s: float, depth_m: float, gamma: float,
                gravity: float = GRAVITY_M_S2) -> float:
    """Factor that brings ``int S_J phi_K d omega`` to ``Hs^2/16`` (>= 1).

    ``int S_J phi_K = Hs^2/16 - int S_J (1 - phi_K)``: the deficit, which vanishes at high
    frequencies (``phi_K -> 1``), by Simpson's rule on 4000 points over ``0.05-12 omega_p``.
    """
    wp = 2.0 * math.pi / tp_s
    grid = wp * np.geomspace(0.05, 12.0, 4000)
    deficit = jonswap(grid, 1.0, tp_s, gamma) * (1.0 - kitaigorodskii_factor(grid, depth_m,
                                                                              gravity))
    return (1.0 / 16.0) / (1.0 / 16.0 - float(integrate.simpson(deficit, x=grid)))


def spectral_moment(omega, spectrum, order: int = 0) -> float:
    """``m_n = int omega^n S(omega) d omega`` by the trapezoidal rule on the given points."""
    w = _omega(omega)
    return float(np.trapezoid(w ** order * np.asarray(spectrum, dtype=float), w))


def check_component(hs_m, tp_s, direction_deg, spectrum: str, gamma, depth_m: float | None,
                    field: str = "waves", gravity: float = GRAVITY_M_S2) -> None:
    """Refuse a sea-state component that cannot exist (field names of the API).

    Raises
    ------
    InputError
        ``{field}.significant_height_m`` negative or not finite, ``{field}.peak_period_s``
        not positive, ``{field}.direction_deg`` not finite, ``{field}.spectrum`` unknown,
        ``{field}.gamma`` outside ``[1, 50]``.
    PhysicsError
        ``{field}.peak_period_s`` too short for the height: the peak wave (finite-depth
        wavelength ``L_p`` at ``Tp``) steeper than ``Hs/L_p = 1/7``;
        ``{field}.significant_height_m`` above the depth-limited ``0.78 h``.
    """
    for name, value in (("significant_height_m", hs_m), ("peak_period_s", tp_s),
                        ("direction_deg", direction_deg), ("gamma", gamma)):
        if isinstance(value, bool) or not isinstance(value, int | float | np.floating):
            raise InputError(f"{field}.{name}", f"must be a number (got {value!r})")
        if not math.isfinite(value):
            raise InputError(f"{field}.{name}", f"must be a finite number (got {value})")
    if hs_m < 0.0:
        raise InputError(f"{field}.significant_height_m", f"must not be negative (got {hs_m:g})")
    if tp_s <= 0.0:
        raise InputError(f"{field}.peak_period_s", f"must be positive (got {tp_s:g})")
    if spectrum not in SPECTRA:
        raise InputError(f"{field}.spectrum",
                         f"must be one of {', '.join(SPECTRA)} (got {spectrum!r})")
    if not GAMMA_RANGE[0] <= gamma <= GAMMA_RANGE[1]:
        raise InputError(f"{field}.gamma", f"must lie in [{GAMMA_RANGE[0]:g}, "
                         f"{GAMMA_RANGE[1]:g}] (got {gamma:g})")
    if depth_m is not None and np.isfinite(depth_m) and hs_m > BREAKER_INDEX * depth_m:
        raise PhysicsError(f"{field}.significant_height_m",
                           f"{hs_m:g} m exceeds the depth-limited breaking height "
                           f"{BREAKER_INDEX:g} h = {BREAKER_INDEX * depth_m:.3g} m "
                           f"(depth {depth_m:g} m): such waves have broken")
    k = float(wavenumber(2.0 * math.pi / tp_s, depth_m, gravity))
    length = 2.0 * math.pi / k
    if hs_m > BREAKING_STEEPNESS * length:
        raise PhysicsError(f"{field}.peak_period_s",
                           f"{tp_s:g} s is too short for Hs = {hs_m:g} m: the peak wave "
                           f"(length {length:.3g} m"
                           + (f" in {depth_m:g} m of water" if depth_m is not None else "")
                           + f") would be steeper than Hs/L = 1/7 (it is 1/{length / hs_m:.3g})"
                           " and break")
