"""The vertical force and trim moment one ship's pressure field exerts on another.

Linear superposition (Yeung 1978; Gourlay 2009 eq 3 and 18): the pressure on the evaluation ship
is its own steady field plus the field of the source ship, which in the source ship's frame is
the far field of its slender-body source line (Gourlay 2009 eq 1), seen from the lateral
distance ``dy`` between the two tracks:

    p(x_s) = -rho U_s^2 / (2 pi h beta_s)
             int S_s'(xi) (x_s - xi) / ((x_s - xi)^2 + beta_s^2 dy^2) dxi

with ``x_s`` the source ship's own coordinate of the point (forward from its AP) and
``beta_s = sqrt(1 - F_s^2)``.  Force and bow-down moment on the evaluation ship, eq 6-7:
``Z = int p B dx``, ``M_LCF = -int p (x - x_LCF) B dx``.

Relative position
-----------------
``d`` is how far the source ship's submerged midships lies ahead of the evaluation ship's,
along the evaluation ship's heading; ``sigma = +1`` when both head the same way (overtaking),
``-1`` when they head opposite ways (head-on).  A point ``x`` of the evaluation hull is at

    x_s = m_s + sigma (x - m_e - d)

in the source ship's coordinates (``m`` the submerged midships of each).  For head-on
encounters ``d = x_cc`` (eq 5); for overtaking the signs follow eq 19 (see
:mod:`solver.passing.encounter`).

Quadrature: one matrix product per ship
---------------------------------------
Both hulls are sampled at one node spacing ``dx`` (:func:`solver.squat.source_distribution`
with ``spacing``).  With the evaluation weights ``W_i`` (``B dx`` or ``(x - x_LCF) B dx`` at the
nodes) and the source cell increments ``dS_j``, the argument of the kernel is
``base(d) + (sigma i - j) dx``: it depends on ``i`` and ``j`` only through ``sigma i - j``.  So
the double sum collapses to a correlation (overtaking) or convolution (head-on) of ``W`` with
``dS``, computed once, and each position costs one row of kernel values:

    Z(d) = -C sum_k c_k K(base(d) + k dx),      c = W (*) dS,

an ``(n_positions x (n_e + n_s))`` kernel matrix applied to ``c`` -- no loop over positions or
stations.  The kernel is smooth on the scale of ``dx`` (the ships are apart), so this
trapezoid-midpoint rule is second-order accurate.

Channels: a canal replaces the kernel by its image sum (periodic images of the source track
``e_s`` at ``e_s + 2nW``, reflected ones at ``W - e_s + 2nW``, seen from ``e_e``); a dredged
channel adds the Fourier-space trench correction of :mod:`solver.squat.channels`.  A
supercritical source ship (Tuck 1967) acts along its Mach lines only: the pressure at
lateral distance ``dy`` is ``-rho U^2 S'(x_s + m dy) / (2 h m)``, ``m = sqrt(F^2 - 1)``,
summed over the canal images.
"""

from __future__ import annotations

import math

import numpy as np

from solver.squat.channels import canal_image_distances, dredged_correction
from solver.squat.kernels import weight_antiderivative
from solver.squat.water import Canal, DredgedChannel, Water


def open_far_field_kernel(beta: float, lateral: float):
    """``K(a) = a / (a^2 + beta^2 dy^2)`` (Gourlay 2009 eq 1 off the ship's track)."""
    c2 = (beta * lateral) ** 2
    return lambda a: a / (a * a + c2)


def canal_far_field_kernel(beta: float, width: float, y_eval: float, y_source: float):
    """Image sum of :func:`open_far_field_kernel` in a canal of width ``W`` (walls at +-W/2).

    ``K(a) = (pi / (2 beta W)) [sinh 2z / (cosh 2z - cos(pi (e_e - e_s) / W))
    + sinh 2z / (cosh 2z + cos(pi (e_e + e_s) / W))]``, ``z = pi a / (2 beta W)``
    (closed form of the sums over periodic and reflected images; see
    :mod:`solver.squat.channels`).
    """
    scale = np.pi / (2.0 * beta * width)
    c_periodic = math.cos(np.pi * (y_eval - y_source) / width)
    c_reflected = -math.cos(np.pi * (y_eval + y_source) / width)

    def kernel(a):
        two_z = 2.0 * scale * a
        decay = np.exp(-np.abs(two_z))
        sech = 2.0 * decay / (1.0 + decay * decay)
        tanh = np.tanh(two_z)
        return scale * (tanh / (1.0 - c_periodic * sech) + tanh / (1.0 - c_reflected * sech))

    return kernel


def _lag_weights(weights: np.ndarray, d_area: np.ndarray, sigma: int):
    """``c_k = sum over sigma i - j = k of W_i dS_j`` and the lags ``k``."""
    if sigma > 0:
        c = np.correlate(weights, d_area, mode="full")
        lags = np.arange(c.size) - (d_area.size - 1)
    else:
        c = np.convolve(weights, d_area)
        lags = -np.arange(c.size)
    return c, lags


def interaction_integrals(dist_eval, dist_source, sigma: int, d: np.ndarray, kernel):
    """``sum_i W_i sum_j dS_j K(x_s(x_i) - xi_j)`` for the force and moment weights.

    Returns ``(I_Z, I_M)``, arrays over the positions ``d`` (m^2 and m^3), such that
    ``Z = -C I_Z`` and ``M_LCF = C I_M`` with ``C = rho U_s^2 / (2 pi h beta_s)``.
    """
    h = dist_eval.spacing
    if not math.isclose(h, dist_source.spacing, rel_tol=1e-12):
        raise ValueError("both hulls must be sampled at one spacing")
    m_e, m_s = _midships(dist_eval), _midships(dist_source)
    w_force = dist_eval.weights * dist_eval.beam
    w_moment = w_force * dist_eval.lever
    c_force, lags = _lag_weights(w_force, dist_source.d_area, sigma)
    c_moment, _ = _lag_weights(w_moment, dist_source.d_area, sigma)
    base = m_s + sigma * (dist_eval.x[0] - m_e - np.asarray(d)) - dist_source.cell_mid[0]
    values = kernel(base[:, None] + lags[None, :] * h)
    return values @ c_force, values @ c_moment


def _midships(dist) -> float:
    return dist.midships


def supercritical_integrals(dist_eval, dist_source, sigma: int, d: np.ndarray,
                            shifts: np.ndarray):
    """``sum over shifts of int W(x) S_s'(x_s(x) + shift) dx`` (Tuck 1967 Mach lines).

    Exact for piecewise-linear ``W`` and ``S_s``: substituting ``u = x_s(x) + shift``, each
    source cell contributes its slope times the integral of ``W`` over the image of the cell.
    Returns ``(I_Z, I_M)`` with ``Z = -C I_Z``, ``M_LCF = C I_M``, ``C = rho U^2 / (2 h m)``.
    """
    m_e, m_s = _midships(dist_eval), _midships(dist_source)
    slopes = dist_source.d_area / dist_source.spacing
    out = []
    for weight in (dist_eval.beam, dist_eval.beam * dist_eval.lever):
        antiderivative = weight_antiderivative(dist_eval.x, weight)
        total = np.zeros(np.shape(d))
        for shift in np.atleast_1d(shifts):
            # x(u) = m_e + d + sigma (u - shift - m_s) at the source cell ends u; dF/du = B sigma
            # with F the antiderivative of W, so int W S'(u) dx = sum_j slope_j dF_j.
            ends = dist_source.x[None, :] - shift - m_s
            x_ends = m_e + np.asarray(d)[:, None] + sigma * ends
            integrals = antiderivative(x_ends[:, 1:]) - antiderivative(x_ends[:, :-1])
            total += integrals @ slopes
        out.append(total)
    return out[0], out[1]


def cross_force_moment(dist_eval, dist_source, speed_source: float, water: Water,
                       sigma: int, d: np.ndarray, y_eval: float, y_source: float):
    """Force ``Z`` (N, up) and bow-down moment ``M_LCF`` (N m) of the source ship's field.

    Parameters
    ----------
    dist_eval, dist_source : SourceDistribution
        The two hulls on one node spacing.
    speed_source : float
        Speed of the source ship, m/s (0: it makes no field).
    water : Water
    sigma : {+1, -1}
        Same heading (overtaking) or opposite headings (head-on).
    d : ndarray
        Positions of the source ship's midships ahead of the evaluation ship's, m.
    y_eval, y_source : float
        Lateral positions of the two tracks, m (from the channel centreline).

    Returns
    -------
    (Z, M) : ndarray, ndarray
    """
    d = np.asarray(d, dtype=float)
    if speed_source == 0.0:
        return np.zeros_like(d), np.zeros_like(d)
    rho, depth = water.density_kg_m3, water.depth_m
    froude = water.depth_froude(speed_source)
    lateral = abs(y_eval - y_source)
    channel = water.channel
    if froude > 1.0:
        mach = math.sqrt(froude ** 2 - 1.0)
        if isinstance(channel, Canal):
            reach = (dist_eval.length + dist_source.length + np.max(np.abs(d), initial=0.0)) / mach
            shifts = mach * _canal_cross_distances(channel.width_m, y_eval, y_source, reach)
        else:
            shifts = np.array([mach * lateral])
        i_z, i_m = supercritical_integrals(dist_eval, dist_source, sigma, d, shifts)
        scale = rho * speed_source ** 2 / (2.0 * depth * mach)
        return -scale * i_z, scale * i_m
    beta = math.sqrt(1.0 - froude ** 2)
    if isinstance(channel, Canal):
        kernel = canal_far_field_kernel(beta, channel.width_m, y_eval, y_source)
    else:
        kernel = open_far_field_kernel(beta, lateral)
    i_z, i_m = interaction_integrals(dist_eval, dist_source, sigma, d, kernel)
    if isinstance(channel, DredgedChannel):
        dz, dm = _dredged_cross(dist_eval, dist_source, water, beta, speed_source, sigma, d,
                                y_eval, y_source)
        i_z, i_m = i_z + dz, i_m + dm
    scale = rho * speed_source ** 2 / (2.0 * math.pi * depth * beta)
    return -scale * i_z, scale * i_m


def _canal_cross_distances(width, y_eval, y_source, reach):
    """Lateral distances from the evaluation track to all images of the source track."""
    n_max = int(np.ceil(reach / (2.0 * width))) + 1
    n = np.arange(-n_max, n_max + 1)
    periodic = np.abs(y_eval - (y_source + 2.0 * n * width))
    reflected = np.abs(y_eval - (width - y_source + 2.0 * n * width))
    distances = np.concatenate((periodic, reflected))
    return np.sort(distances[distances <= reach])


def _dredged_cross(dist_eval, dist_source, water, beta, speed, sigma, d, y_eval, y_source):
    """Trench correction of the cross integrals: the correction field of the source ship,
    evaluated at every position of every node of the evaluation hull."""
    channel = water.channel
    outer_froude = water.outer_depth_froude(speed)
    m_e, m_s = _midships(dist_eval), _midships(dist_source)
    x_source = m_s + sigma * (dist_eval.x[None, :] - m_e - d[:, None])
    field = dredged_correction(dist_source, beta, water.depth_m, channel.outer_depth_m,
                               outer_froude, channel.width_m, y_eval, y_source,
                               x_eval=x_source.ravel()).reshape(x_source.shape)
    w_force = dist_eval.weights * dist_eval.beam
    return field @ w_force, field @ (w_force * dist_eval.lever)


__all__ = ["canal_far_field_kernel", "canal_image_distances", "cross_force_moment",
           "interaction_integrals", "open_far_field_kernel", "supercritical_integrals"]
