"""Influence coefficients of source panels between a rigid lid and the seabed (the double body
in water of finite depth).

The Green function
------------------
With a rigid lid at ``z = 0`` (the zero-Froude-number free surface) and the seabed at
``z = -h``, both impermeable, a unit source at ``xi = (xi, eta, zeta)`` has the potential of
its images in both planes (Yuan, Incecik & Day 2014 eq 39 for the seabed, the lid's image alike),
two lattices of period ``2 h`` (images at ``zeta + 2 n h`` and ``-zeta + 2 n h``):

    ``G = sum_{Z = z - zeta, z + zeta} sum_n [1 / sqrt(R^2 + (Z + 2 n h)^2) - 1 / (2 |n| h)]``

(``R`` the horizontal distance, the term ``1/(2 |n| h)`` left out at ``n = 0``).  The series
of ``1/r`` alone diverges (the flow of a net source between two walls is two-dimensional far
away); the subtracted constants make it converge and change the potential only by a constant
times each panel's net source strength, which is zero for a body in steady translation (its
normal velocity carries no net flux).  The same function, summed over ``n`` by Poisson's
formula (checked against the direct sum to 1e-11 in the tests), is the eigenfunction
expansion

    ``G = (2/h) [-ln(R / (4 h)) - gamma] + (4/h) sum_{m >= 1} K0(m pi R / h)
    cos(m pi z / h) cos(m pi zeta / h)``

(``gamma`` Euler's constant, ``K0`` the modified Bessel function), whose modes decay like
``exp(-m pi R / h)``.

How the coefficients are evaluated
----------------------------------
A panel ``j`` of area ``A_j`` and diameter ``D_j`` seen from a field point at horizontal
distance ``R``:

- far, ``R >= max(2 h, monopole_factor D_j)``: the eigenfunction expansion of a point source
  ``A_j`` at the centroid, with the modes ``m pi R / h < 18`` (the rest are below 5e-9 of the
  logarithm), velocity from its analytic gradient (``K0' = -K1``);
- near: the images ``|n| <= N`` of both lattices, each panel image by the exact integrals,
  the quadrupole or the monopole of :mod:`solver.panel.influence` by its distance, plus the
  sum of the images ``|n| > N`` from the axial multipole expansion of ``1/|x - u e_z|``
  (``sum_l r^l P_l(cos theta) / |u|^(l+1)``, even ``l`` left by the pairs ``+-n``), harmonic
  polynomials for each lattice (``r^2 = R^2 + Z^2``):
  ``(2 Z^2 - R^2) (zeta(3) - H_N^(3)) / (8 h^3) + (35 Z^4 - 30 Z^2 r^2 + 3 r^4)
  (zeta(5) - H_N^(5)) / (128 h^5) + O(r^6 / (h^7 N^6))``, ``H_N^(p) = sum_{n<=N} n^-p``,
  with ``N = max(8, 3 R_s / h)`` for the largest near radius ``R_s``; the two forms meet
  within 1e-7 of ``G`` at the switch (tests).

Compared with :class:`solver.panel.influence.ImageSystem` (``rigid_lid`` with a depth), whose
truncated image series loses accuracy like ``R^2 / (N^2 h^3)`` at horizontal distances of many
depths, this form is exact at any distance and costs little there: for two ships a ship length
apart in shallow water only the logarithm is left.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import k0, k1, zeta

from solver.errors import InputError
from solver.panel.influence import (
    BLOCK_PAIRS,
    MONOPOLE_FACTOR,
    NEAR_FIELD_FACTOR,
    ImageSystem,
    InfluenceMatrices,
    _check_sides,
    _exact,
    _Panels,
    _quadrupole,
    field_point_arguments,
)
from solver.panel.mesh import PanelMesh
from solver.validation import positive

FAR_DEPTHS = 2.0
"""The eigenfunction expansion is used beyond this many depths (and monopole_factor D)."""
MODE_CUTOFF = 18.0
"""Modes with ``m pi R / h`` beyond this are dropped (``K0 < 5e-9``; the logarithm is O(1))."""
MIN_LATTICE = 8


def lattice_tail_coefficient(n_lattice: int, power: int = 3) -> float:
    """``zeta(p) - sum_{n=1}^{N} n^-p``: the weight of the images beyond ``|n| = N``."""
    n = np.arange(1, int(n_lattice) + 1, dtype=float)
    return float(zeta(float(power)) - np.sum(n ** -float(power)))


def layer_green_function(points, sources, depth_m: float, *, modes: int | None = None
                         ) -> np.ndarray:
    """``G`` of unit point sources between a rigid lid and the seabed (eigenfunction form).

    Parameters
    ----------
    points, sources : array_like, shape (k, 3)
        Field points and source positions, pairwise, m, in ``-h <= z <= 0``.
    depth_m : float
        ``h``, m.
    modes : int, optional
        Modes summed; default enough for ``m pi R / h`` to reach 40 at the smallest ``R``
        (which must not be zero).

    Returns
    -------
    ndarray, shape (k,)
        ``G``, 1/m (module notes).
    """
    h = positive(depth_m, "depth_m")
    p, s = np.atleast_2d(points).astype(float), np.atleast_2d(sources).astype(float)
    radius = np.hypot(p[:, 0] - s[:, 0], p[:, 1] - s[:, 1])
    if modes is None:
        modes = max(60, math.ceil(40.0 * h / (math.pi * radius.min())))
    m = np.arange(1, int(modes) + 1)[:, None]
    series = (k0(m * math.pi * radius / h) * np.cos(m * math.pi * p[:, 2] / h)
              * np.cos(m * math.pi * s[:, 2] / h)).sum(axis=0)
    return (2.0 / h) * (-np.log(radius / (4.0 * h)) - np.euler_gamma) + (4.0 / h) * series


def _pairwise(points, ii, panels: _Panels, jj, own, near_factor, monopole_factor):
    """Potential (p,) and gradient (p, 3) of panel images ``jj`` at points ``ii``, pairwise."""
    c = panels.centroids[jj]
    area = panels.areas[jj]
    rv = points[ii] - c
    r2 = np.einsum("pj,pj->p", rv, rv)
    size2 = panels.sizes[jj] ** 2
    exact = r2 < near_factor * near_factor * size2
    if own is not None:
        exact |= own
    r2 = np.where(exact, 1.0, r2)
    inv_r = 1.0 / np.sqrt(r2)
    potential = area * inv_r
    gradient = -(area * inv_r ** 3)[:, None] * rv
    band = ~exact & (r2 < monopole_factor * monopole_factor * size2)
    b = np.flatnonzero(band)
    if b.size:
        dp, dg = _quadrupole(rv[b], r2[b], panels.moments[jj[b]])
        potential[b] += dp
        gradient[b] += dg
    e = np.flatnonzero(exact)
    if e.size:
        on = None if own is None else own[e]
        pe, ge = _exact(points[ii[e]], panels.corners[jj[e]], panels.normals[jj[e]], c[e], on)
        potential[e] = pe
        gradient[e] = ge
    if panels.offset is not None:
        potential -= panels.offset[jj]
    return panels.sign * potential, panels.sign * gradient


def layer_influence(mesh: PanelMesh, depth_m: float, field_points=None, *, self_panel=None,
                    normals=None, near_factor: float = NEAR_FIELD_FACTOR,
                    monopole_factor: float = MONOPOLE_FACTOR) -> InfluenceMatrices:
    """Influence coefficients of a mesh's source panels between a rigid lid and the seabed.

    The potential ``S_ij = int_j G dA`` and its gradient at the field points for the Green
    function of the module notes; same layout and meaning as
    :func:`solver.panel.influence.influence_matrices` (principal values on a point's own
    panel; :meth:`InfluenceMatrices.normal_derivative` adds the jump).

    Parameters
    ----------
    mesh : PanelMesh
        Source panels, all in ``-h < z <= 0`` (none lying in either plane).
    depth_m : float
        Water depth ``h``, m.
    field_points : array_like, shape (k, 3), optional
        Default: the panel centroids, each on its own panel.
    self_panel : array_like of int, shape (k,), optional
        The panel each point lies on (``-1``: none).
    normals : array_like, shape (k, 3), optional
        Field normals (default the panel normals at the centroids).
    near_factor, monopole_factor : float
        Exact integrals within ``near_factor`` panel diameters, monopole beyond
        ``monopole_factor`` (quadrupole between), as in :mod:`solver.panel.influence`.

    Returns
    -------
    InfluenceMatrices
        With the velocity (3, k, m); ``images`` records the rigid lid and the depth.
    """
    if not isinstance(mesh, PanelMesh):
        raise InputError("mesh", "must be a PanelMesh")
    h = positive(depth_m, "depth_m")
    near = positive(near_factor, "near_factor")
    mono = positive(monopole_factor, "monopole_factor")
    images = ImageSystem("rigid_lid", depth_m=h)
    _check_sides(mesh, images)
    points, own, field_normals = field_point_arguments(mesh, field_points, self_panel,
                                                       normals)
    z_points = points[:, 2]
    if (z_points > 1e-9 * h).any() or (z_points < -h * (1.0 + 1e-9)).any():
        raise InputError("field_points", f"must lie in the water, -{h:g} m <= z <= 0")

    base = _Panels.of(mesh)
    far_radius = np.maximum(FAR_DEPTHS * h, mono * base.sizes)          # (m,)
    n_lattice = max(MIN_LATTICE, math.ceil(3.0 * far_radius.max() / h))
    lattice = []
    for n in range(-n_lattice, n_lattice + 1):
        offset = None if n == 0 else base.areas / (2.0 * abs(n) * h)
        lattice.append((n, base.image(False, 2.0 * n * h, 1.0, offset)))
        lattice.append((None, base.image(True, 2.0 * n * h, 1.0, offset)))
    tail2 = base.areas * lattice_tail_coefficient(n_lattice, 3) / (8.0 * h ** 3)
    tail4 = base.areas * lattice_tail_coefficient(n_lattice, 5) / (128.0 * h ** 5)

    k, m = points.shape[0], mesh.n_panels
    potential = np.zeros((k, m))
    velocity = np.zeros((3, k, m))
    c = base.centroids
    log_constant = -np.euler_gamma + math.log(4.0 * h)
    rows = max(1, BLOCK_PAIRS // max(m, 1))
    for start in range(0, k, rows):
        block = slice(start, min(k, start + rows))
        p = points[block]
        dx = p[:, None, 0] - c[None, :, 0]
        dy = p[:, None, 1] - c[None, :, 1]
        radius = np.hypot(dx, dy)
        far = radius >= far_radius[None, :]
        # far: eigenfunction expansion of a point source at the centroid, dense (the near
        # pairs are overwritten below); the modes only where they are not negligible
        safe = np.where(far, radius, 1.0)
        area = base.areas[None, :]
        pot_block = (2.0 / h) * (log_constant - np.log(safe))
        d_radius = -(2.0 / h) / safe
        modes = int(MODE_CUTOFF * h / (math.pi * float(radius[far].min()))) if far.any() else 0
        d_z = None
        for mode in range(1, modes + 1):
            kr = mode * math.pi / h
            li, lj = np.nonzero(far & (kr * radius < MODE_CUTOFF))
            if not li.size:
                break
            if d_z is None:
                d_z = np.zeros_like(radius)
            arg = kr * radius[li, lj]
            weight = (4.0 / h) * np.cos(kr * c[lj, 2])
            zp = kr * p[li, 2]
            k0v = k0(arg) * weight
            pot_block[li, lj] += k0v * np.cos(zp)
            d_radius[li, lj] -= kr * k1(arg) * weight * np.cos(zp)
            d_z[li, lj] -= kr * k0v * np.sin(zp)
        pot_block *= area
        d_radius *= area / safe
        vx, vy = d_radius * dx, d_radius * dy
        vz = np.zeros_like(radius) if d_z is None else d_z * area
        # near: images |n| <= N, exactly or by multipoles, plus the tail beyond N
        ii, jj = np.nonzero(~far)
        if ii.size:
            own_pairs = own[block][ii] == jj
            acc_p = np.zeros(ii.size)
            acc_g = np.zeros((ii.size, 3))
            for n, panels in lattice:
                mark = own_pairs if n == 0 else None
                dp, dg = _pairwise(p, ii, panels, jj, mark, near, mono)
                acc_p += dp
                acc_g += dg
            ddx, ddy = dx[ii, jj], dy[ii, jj]
            horizontal2 = ddx ** 2 + ddy ** 2
            w2, w4 = tail2[jj], tail4[jj]
            for z_image in (c[jj, 2], -c[jj, 2]):
                big_z = p[ii, 2] - z_image
                z2 = big_z ** 2
                r2 = horizontal2 + z2
                acc_p += w2 * (2.0 * z2 - horizontal2) \
                    + w4 * (35.0 * z2 * z2 - 30.0 * z2 * r2 + 3.0 * r2 * r2)
                radial = -2.0 * w2 + w4 * (12.0 * r2 - 60.0 * z2)
                acc_g[:, 0] += radial * ddx
                acc_g[:, 1] += radial * ddy
                acc_g[:, 2] += 4.0 * w2 * big_z + w4 * (80.0 * z2 - 48.0 * r2) * big_z
            pot_block[ii, jj] = acc_p
            vx[ii, jj], vy[ii, jj], vz[ii, jj] = acc_g.T
        potential[block] = pot_block
        velocity[0, block], velocity[1, block], velocity[2, block] = vx, vy, vz
    normal = None
    if field_normals is not None:
        normal = np.einsum("kij,ik->ij", velocity, field_normals)
    for array in (potential, velocity, own) + (() if normal is None else (normal,)):
        array.setflags(write=False)
    return InfluenceMatrices(potential, velocity, normal, None, field_normals, own,
                             mesh.normals, images)
