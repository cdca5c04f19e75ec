"""Kernels of the slender-body pressure field in canals and dredged channels.

All are written relative to the open-water subcritical kernel ``1/a`` of Tuck (1966)
(Gourlay 2009, eq 1 at y = 0), so that the singular part is always integrated exactly by
:func:`solver.squat.kernels.hilbert_matrix` and only smooth remainders need quadrature.
``beta = sqrt(1 - Fh^2)`` throughout.

Canal (method of images)
------------------------
Walls at ``y = +-W/2`` reflect the ship's source line at ``y = e`` into images at
``e + 2nW`` (n != 0) and ``W - e + 2nW``.  Summing the open-water kernel
``a / (a^2 + beta^2 d^2)`` over all of them in closed form,

    sum_n a / (a^2 + beta^2 (b + nT)^2) = (pi / (beta T)) sinh(2 pi a / (beta T))
                                          / (cosh(2 pi a / (beta T)) - cos(2 pi b / T)),

with period ``T = 2W``, gives the canal kernel seen on the ship's own track

    K(a) = (pi / (2 beta W)) [coth(z) + sinh(2z) / (cosh(2z) + cos(2 pi e / W))],
    z = pi a / (2 beta W),

which tends to ``1/a`` as ``W -> inf`` and to the one-dimensional hydraulic limit
``p = -rho U^2 S(x) / (W h (1 - Fh^2))`` as ``W -> 0`` (both tested).  Supercritical flow
(Tuck 1967) reflects as Mach lines: each image at lateral distance ``d`` adds the slope of
``S`` at the upstream point ``x + d sqrt(Fh^2 - 1)``.

Dredged channel (Beck, Newman & Tuck 1975; Gourlay 2008)
--------------------------------------------------------
Inside the trench ``(1 - Fh^2) phi_xx + phi_yy = 0``; outside, over depth ``h1``,
``(1 - F1^2) phi_xx + phi_yy = 0``; at the edges the potential and the volume flux
``h phi_y = h1 phi_y`` are continuous.  Fourier-transforming in ``x`` (wavenumber ``k``), the
transverse Green function of a source at ``y_s`` seen at ``y`` is the open-water one times

    Q(k) = [(1 + r) + (1 - r) E1] [(1 + r) + (1 - r) E2] / [(1 + r)^2 - (1 - r)^2 E3],
    E1 = exp(-2 mu (y_< + W/2)),  E2 = exp(-2 mu (W/2 - y_>)),  E3 = exp(-2 mu W),

with ``mu = beta |k|`` and ``r = h1 lambda / (h mu)`` the ratio of the outer to the inner
flux per unit potential: ``lambda = sqrt(1 - F1^2) |k|`` when the shallows are subcritical,
``lambda = -i k sqrt(F1^2 - 1)`` (waves radiating away) when they are supercritical.  ``Q = 1``
for ``h1 = h`` (open water) and ``Q = coth(mu W / 2)`` type canal limits for ``h1 -> 0``.
The pressure correction ``pi |k| (Q - 1) S_hat`` decays exponentially in ``k`` and is applied
by FFT on a grid padded to many ship lengths (the wrap-around error is checked in the tests).
"""

from __future__ import annotations

import math

import numpy as np

from solver.squat.kernels import shifted_integral

FFT_PAD_LENGTHS = 32.0
FFT_MAX_POINTS = 2 ** 20
MIN_FLUX_RATIO = 1e-3
FAR_FIELD_LENGTHS = 16.0


def canal_remainder(a: np.ndarray, beta: float, width: float, offset: float) -> np.ndarray:
    """Smooth part ``K(a) - 1/a`` of the subcritical canal kernel on the ship's own track.

    Parameters
    ----------
    a : ndarray
        Longitudinal distance ``x - xi``, m.
    beta : float
        ``sqrt(1 - Fh^2)``.
    width : float
        Canal width ``W``, m.
    offset : float
        Track offset ``e`` of the ship from the centreline, m.

    Returns
    -------
    ndarray
        ``K(a) - 1/a``, 1/m.
    """
    scale = np.pi / (2.0 * beta * width)
    z = scale * a
    small = np.abs(z) < 1e-3
    zs = np.where(small, 1.0, z)
    coth_minus = np.where(small, z / 3.0 - z ** 3 / 45.0, 1.0 / np.tanh(zs) - 1.0 / zs)
    decay = np.exp(-2.0 * np.abs(z))
    sech2z = 2.0 * decay / (1.0 + decay * decay)
    reflected = np.tanh(2.0 * z) / (1.0 + np.cos(2.0 * np.pi * offset / width) * sech2z)
    return scale * (coth_minus + reflected)


def canal_image_distances(width: float, offset: float, reach: float) -> np.ndarray:
    """Lateral distances from a ship on track ``offset`` to its canal images within ``reach``.

    Images of a source at ``y = e`` in walls at ``+-W/2`` lie at ``e + 2nW`` (n != 0) and
    ``W - e + 2nW``; the distances from the ship's own track are ``|2nW|`` and
    ``|W - 2e + 2nW|``.
    """
    n_max = int(np.ceil(reach / (2.0 * width))) + 1
    n = np.arange(-n_max, n_max + 1)
    periodic = np.abs(2.0 * n[n != 0] * width)
    reflected = np.abs(width - 2.0 * offset + 2.0 * n * width)
    distances = np.concatenate((periodic, reflected))
    return np.sort(distances[distances <= reach])


def supercritical_images_integral(dist, weight, width, offset, mach) -> float:
    """``sum over canal images of int w(x) S'(x + m d) dx`` (Tuck 1967 reflected Mach lines)."""
    reach = dist.length / mach
    return sum(shifted_integral(dist, weight, mach * d)
               for d in canal_image_distances(width, offset, reach))


def flux_ratio(beta: float, depth: float, outer_depth: float, outer_froude: float) -> float:
    """``|r| = h1 |1 - F1^2|^(1/2) / (h beta)``: outer over inner lateral flux per potential.

    As ``|r| -> 0`` (very shallow or near-critical shallows) the trench edges act as walls.
    """
    return outer_depth * math.sqrt(abs(1.0 - outer_froude ** 2)) / (depth * beta)


def dredged_transfer(k: np.ndarray, beta: float, depth: float, outer_depth: float,
                     outer_froude: float, width: float, y_eval: float, y_source: float):
    """The factor ``Q(k)`` of the trench Green function over the open-water one (see module)."""
    mu = beta * np.abs(k)
    if outer_froude < 1.0:
        r = np.full(k.shape, outer_depth * np.sqrt(1.0 - outer_froude ** 2) / (depth * beta),
                    dtype=complex)
    else:
        r = -1j * np.sign(k) * outer_depth * np.sqrt(outer_froude ** 2 - 1.0) / (depth * beta)
    y_lo, y_hi = min(y_eval, y_source), max(y_eval, y_source)
    e1 = np.exp(-2.0 * mu * (y_lo + 0.5 * width))
    e2 = np.exp(-2.0 * mu * (0.5 * width - y_hi))
    e3 = np.exp(-2.0 * mu * width)
    return ((1 + r) + (1 - r) * e1) * ((1 + r) + (1 - r) * e2) / ((1 + r) ** 2 - (1 - r) ** 2 * e3)


def dredged_correction(dist, beta: float, depth: float, outer_depth: float,
                       outer_froude: float, width: float, y_eval: float, y_source: float,
                       x_eval: np.ndarray | None = None) -> np.ndarray:
    """Trench correction to ``PV int S'(xi) K(x - xi) dxi`` of the source ``dist``, m.

    The open-water kernel seen from the lateral distance ``|y_eval - y_source|`` is
    ``a / (a^2 + beta^2 dy^2)`` (``1/a`` on the ship's own track); the trench adds the inverse
    FFT of ``pi |k| exp(-beta |k| dy) (Q(k) - 1) S_hat(k)``, evaluated here at ``x_eval`` (m,
    in the source hull's own coordinates; default its nodes).  The periodic grid has the
    nodes' spacing (coarsened only when the period would need more than ``FFT_MAX_POINTS``
    points, the correction being smooth on the scale of the distance to the trench edges) and
    a period of ``FFT_PAD_LENGTHS * (L + beta W)`` plus many far-field lengths, and at least
    four times the farthest evaluation point.
    """
    x_eval = dist.x if x_eval is None else np.asarray(x_eval, dtype=float)
    ratio = flux_ratio(beta, depth, outer_depth, outer_froude)
    reach = float(np.max(np.abs(x_eval - dist.x[0]), initial=dist.length))
    # The far field turns from canal-like to open-water-like at |x| ~ beta W / (2 r): the
    # period must hold many of those lengths.
    period = max(FFT_PAD_LENGTHS * (dist.length + beta * width)
                 + FAR_FIELD_LENGTHS * beta * width / (2.0 * ratio), 4.0 * reach)
    spacing = max(dist.spacing, period / FFT_MAX_POINTS)
    n_fft = 1 << int(np.ceil(np.log2(period / spacing)))
    grid = dist.x[0] + spacing * np.arange(n_fft)
    padded = np.interp(grid, dist.x, dist.area, left=0.0, right=0.0)
    k = 2.0 * np.pi * np.fft.rfftfreq(n_fft, d=spacing)  # k >= 0: the field is real
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        q = dredged_transfer(k, beta, depth, outer_depth, outer_froude, width, y_eval, y_source)
    decay = np.exp(-beta * np.abs(k) * abs(y_eval - y_source))
    multiplier = np.pi * np.abs(k) * decay * (q - 1.0)
    multiplier[0] = 0.0  # |k| (Q - 1) -> 0 as k -> 0
    multiplier = np.nan_to_num(multiplier)
    correction = np.fft.irfft(multiplier * np.fft.rfft(padded), n_fft)
    # linear interpolation on the periodic uniform grid, by index (no search, no sort)
    position = np.mod((x_eval - dist.x[0]) / spacing, n_fft)
    i0 = np.minimum(position.astype(np.int64), n_fft - 1)
    t = position - i0
    return (1.0 - t) * correction[i0] + t * correction[(i0 + 1) % n_fft]
