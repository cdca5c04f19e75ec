"""Quadrature of the slender-body force integrals.

Every vertical force and trim moment in the theory has the form of the double integral

    I[w] = int w(x) int S'(xi) K(x - xi) dxi dx                                  (*)

over the hull (Gourlay 2009, eq 1 and 6-7 with eq 3 or 18 for the pressure), where ``w(x)`` is
the waterline beam ``B(x)`` (force) or ``(x - x_LCF) B(x)`` (moment) and ``K`` a kernel:

- ``K(a) = 1/a`` (principal value) for the ship's own field in open water (eq 1 at y = 0);
- ``K(a) = a / (a^2 + c^2)`` for a field seen from a lateral distance ``c / sqrt(1 - F^2)``
  (eq 1 and the second term of eq 3);
- the image sums of a canal, which are ``1/a`` plus a smooth remainder.

With ``w`` piecewise linear (hat functions on the nodes) and ``S'`` piecewise constant on the
cells (:mod:`solver.squat.sources`), the singular part is integrated exactly in closed form:
for a hat ``phi_i`` and a cell ``[x_j, x_j+1]``

    int phi_i(x) int_cell S'(xi)/(x - xi) dxi dx = dS_j (H(j; i) - H(j+1; i)),
    H(c; i) = int phi_i(u) ln|u - c| du,

in node units ``u = x / dx`` (the double integral is scale-free), with
``H = F2(i+1-c) - 2 F2(i-c) + F2(i-1-c)`` and ``F2(t) = t^2 ln|t| / 2 - 3 t^2 / 4`` the second
antiderivative of ``ln|t|`` (half hats at the two end nodes are integrated by parts the same
way).  Smooth kernels are integrated by the trapezoid rule in ``x`` and the midpoint rule in
``xi``, which is second-order accurate.  Both are vectorised: one matrix per hull, applied by
matrix products.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def _t_log_t(t: np.ndarray) -> np.ndarray:
    """``t ln|t|`` with its limit 0 at ``t = 0``."""
    out = np.zeros_like(t)
    nz = t != 0.0
    out[nz] = t[nz] * np.log(np.abs(t[nz]))
    return out


def _f1(t: np.ndarray) -> np.ndarray:
    """First antiderivative of ``ln|t|``: ``t ln|t| - t``."""
    return _t_log_t(t) - t


def _f2(t: np.ndarray) -> np.ndarray:
    """Second antiderivative of ``ln|t|``: ``t^2 ln|t| / 2 - 3 t^2 / 4``."""
    return 0.5 * t * _t_log_t(t) - 0.75 * t * t


@lru_cache(maxsize=16)
def hilbert_matrix(n: int) -> np.ndarray:
    """Exact weights of the principal-value double integral on ``n`` uniform nodes.

    Returns ``T`` of shape ``(n, n - 1)`` with

        int w(x) PV int S'(xi) / (x - xi) dxi dx = w_nodes @ T @ dS_cells,

    exact for ``w`` piecewise linear on the nodes and ``S`` piecewise linear (``dS`` its
    change across each cell).  Independent of the node spacing.
    """
    u = np.arange(n, dtype=float)
    c = np.arange(n, dtype=float)  # the cell ends c = 0 .. n-1
    t = u[:, None] - c[None, :]
    h = _f2(t + 1.0) - 2.0 * _f2(t) + _f2(t - 1.0)  # interior hats
    # Half hats: node 0 on [0, 1] with weight 1 - u; node n-1 on [n-2, n-1] with weight u-(n-2).
    t0 = -c
    h[0] = -_f1(t0) + _f2(t0 + 1.0) - _f2(t0)
    tn = (n - 1.0) - c
    h[-1] = _f1(tn) - (_f2(tn) - _f2(tn - 1.0))
    matrix = h[:, :-1] - h[:, 1:]
    matrix.setflags(write=False)
    return matrix


def singular_integral(dist, weight: np.ndarray) -> float:
    """``int w(x) PV int S'(xi) / (x - xi) dxi dx`` for nodal weight function ``w`` (m^2)."""
    return float(weight @ (hilbert_matrix(dist.n) @ dist.d_area))


def smooth_matrix(dist_eval, dist_source, kernel, offset: float | np.ndarray = 0.0):
    """Quadrature matrix of a smooth kernel between two source distributions.

    ``M[i, j] = dx_i-weight * K(x_i - xi_j - offset)`` so that
    ``w @ M @ dS ~ int w(x) int S'(xi) K(x - xi - offset) dxi dx``.

    Parameters
    ----------
    dist_eval, dist_source : SourceDistribution
        Where the pressure is integrated, and whose sources make it.
    kernel : callable
        ``K(a)`` for an array of longitudinal distances ``a`` (m), vectorised.
    offset : float
        Longitudinal shift of the source hull relative to the evaluation hull, m.
    """
    a = dist_eval.x[:, None] - dist_source.cell_mid[None, :] - offset
    return dist_eval.weights[:, None] * kernel(a)


def self_smooth_matrix(dist, kernel) -> np.ndarray:
    """:func:`smooth_matrix` of a distribution with itself, from ``2n - 2`` kernel values.

    On the uniform grid ``x_i - xi_j = (i - j - 1/2) dx`` depends on ``i - j`` only, so the
    kernel is evaluated once per distinct separation and the matrix gathered from them.
    """
    n = dist.n
    lags = np.arange(-(n - 2), n)  # i - j for i in [0, n), j in [0, n-1)
    values = kernel((lags - 0.5) * dist.spacing)
    index = np.arange(n)[:, None] - np.arange(n - 1)[None, :] + (n - 2)
    return dist.weights[:, None] * values[index]


def weight_antiderivative(x: np.ndarray, weight: np.ndarray):
    """Exact antiderivative of the piecewise-linear nodal function ``w`` on nodes ``x``.

    Returns a vectorised ``F(a) = int_{x_0}^{a} w dx`` (clipped to the nodes' span), a
    piecewise quadratic.
    """
    steps = np.diff(x)
    cumulative = np.concatenate(([0.0], np.cumsum(0.5 * (weight[1:] + weight[:-1]) * steps)))

    def antiderivative(a):
        a = np.clip(a, x[0], x[-1])
        i = np.clip(np.searchsorted(x, a) - 1, 0, x.size - 2)
        frac = (a - x[i]) / steps[i]
        wi, wj = weight[i], weight[i + 1]
        return cumulative[i] + steps[i] * (wi * frac + 0.5 * (wj - wi) * frac * frac)

    return antiderivative


def shifted_integral(dist, weight: np.ndarray, shift: float) -> float:
    """``int w(x) S'(x + shift) dx`` exactly for piecewise-linear ``w`` and ``S``.

    Used by the supercritical (hyperbolic) theory, where the pressure at ``x`` is set by the
    slope of the section-area curve at the upstream point ``x + shift`` (Tuck 1967).
    """
    x = dist.x
    w_integral = weight_antiderivative(x, weight)
    slopes = dist.d_area / np.diff(x)
    return float(slopes @ (w_integral(x[1:] - shift) - w_integral(x[:-1] - shift)))
