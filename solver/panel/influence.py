"""Influence coefficients of constant-strength flat source panels, and a first Neumann solver.

The coefficients
----------------
A source density ``sigma_j`` spread uniformly over the flat panel ``j`` induces, at ``x``,
the potential and velocity (Yuan, Incecik & Day 2014 eq 38, with its sign and no ``1/(4 pi)``)

    ``phi(x) = sum_j S_j(x) sigma_j``,   ``S_j(x) = int_panel_j dA / |x - xi|``,
    ``grad phi(x) = sum_j grad S_j(x) sigma_j``.

Exact near field (Newman 1986, "Distributions of sources and normal dipoles over a
quadrilateral panel", J. Eng. Math. 20, 113-126; the same integrals as Hess & Smith 1964).
For a planar polygon with corners ``p_k`` counter-clockwise about its normal ``n``, edge
``k`` from ``p_k`` to ``p_k+1`` of length ``s_k``, unit tangent ``t_k`` and outward in-plane
normal ``nu_k = t_k x n``; ``a_k = p_k - x``, ``r_k = |a_k|``; ``z = (x - c) . n`` the height
of ``x`` above the panel's plane:

    ``S = sum_k d_k L_k - z Omega``,           ``d_k = a_k . nu_k``,
    ``grad S = -sum_k nu_k L_k - Omega n``,
    ``L_k = ln[(r_k + r_k+1 + s_k) / (r_k + r_k+1 - s_k)]`` (the integral of ``1/r`` along
    the edge), ``Omega = int z / r^3 dA`` the solid angle the panel subtends at ``x``, signed
    like ``z``.

The first form follows from ``1/r = div_2[(r - |z|) rho / rho^2]`` in the panel's plane, the
second from ``d(1/r)/dx = -d(1/r)/dxi`` and the divergence theorem; ``Omega`` is summed over
the triangles (p0 p1 p2) and (p0 p2 p3), each by van Oosterom & Strackee (1983),
``tan(Omega_t / 2) = -a.(b x c) / (a b c + (a.b) c + (a.c) b + (b.c) a)``, which is exact and
robust everywhere (``Omega -> 0`` in the plane outside the panel).  ``L_k`` is evaluated as
``ln[(R + s)^2 / (2 (r_k r_k+1 + a_k . a_k+1))]`` (``R = r_k + r_k+1``), and the bracket as
``|a_k x a_k+1|^2 / (r_k r_k+1 - a_k . a_k+1)`` where ``a_k . a_k+1 < 0``, which avoids the
cancellation close to an edge.

On its own panel (``x`` at the centroid, ``z = 0``) the potential is finite and the tangential
velocity is the principal value above; the normal velocity jumps across the sheet:
``d S / d n -> -2 pi`` on the side the normal points to (``+2 pi`` on the other).  The matrices
hold the principal value (``Omega = 0``); :meth:`InfluenceMatrices.normal_derivative` adds the
jump for the side asked for.

Far field.  Beyond a few panel diameters ``D`` (:attr:`PanelMesh.sizes`) the panel acts as its
multipole expansion about the centroid ``c`` (``r = x - c``; the dipole term vanishes about the
centroid):

    ``S ~ A / r + (1/2) [3 r.Q.r / r^5 - tr(Q) / r^3]``,   ``Q = int xi xi^T dA``,

(monopole plus quadrupole) for ``r >= near_factor D``, the monopole ``A / r`` alone for
``r >= monopole_factor D``.  With the defaults ``near_factor = 4`` and ``monopole_factor = 10``
the relative errors just past the switches, measured over all directions on squares,
trapezoids and triangles (tests), are at most ``1e-4`` in the potential and ``4e-4`` in the
velocity at the quadrupole switch (the octupole term, ``~ (D/r)^3``; triangles are the
worst, squares ``1.4e-5`` / ``7e-5``), and ``4.5e-4`` / ``1.3e-3`` at the monopole switch
(``~ (D/r)^2 / 24``), decreasing beyond.  Beyond a fixed number of diameters the monopole is
the midpoint rule of the surface integral, whose error is of the same second order as the
method's own; in practice the added masses of a Wigley hull change by 7e-5 (relative) between
these defaults and exact integration of every pair.  ``r^2`` of the far pairs is computed as
``|x|^2 + |c|^2 - 2 x . c`` (a matrix product) in coordinates centred on the mesh.

Images
------
The Green function may carry images (Yuan, Incecik & Day 2014 eq 39), applied to every panel:

- the seabed ``z = -h``: the image ``z -> -2h - z``, sign ``+1`` (eq 39);
- the free surface ``z = 0``: ``z -> -z``, sign ``+1`` (rigid lid, the zero-frequency limit:
  the double body) or ``-1`` (``phi = 0`` on ``z = 0``, the infinite-frequency limit).

With both, the two mirrors reflect each other's images without end.  Numbered by their
distance ``q h`` from mid-depth (for a source at mid-depth), image ``q`` is the translation
``z -> z + q h`` for even ``q`` and the reflection ``z -> -z + (q - 1) h`` for odd ``q``, with
sign ``s^ceil(q/2)`` above (``q > 0``) and ``s^floor(|q|/2)`` below (``s`` the free-surface
sign).  The series is cut at ``|q| <= 4 n_periods`` and averaged over the last period of its
sign pattern (the mean of the last four partial sums).  For ``s = -1`` it alternates; the
error left is nearly uniform in space (a constant potential), measured against the
eigenfunction expansion of the layer's Green function (tests): ``6e-4 / h`` with 4 periods,
``7e-5 / h`` with the default 8, per unit source strength, falling like ``n_periods^-3``; it is
largest relative to ``G`` far away (``R > h``), where ``G`` itself decays exponentially.  For
``s = +1`` (two rigid walls) the series diverges like ``sum 1/(|q| h)``: the flow of a net
source between two walls is two-dimensional far away, with a potential growing like ``ln R``.
Each image ``|q| >= 2`` is then replaced by itself minus ``A / (|q| h)`` (a constant per
panel), which makes the series converge (``dG/dR`` within ``3e-3`` at ``R <= 2h``) and changes
the potential by a constant times each panel's source strength -- harmless for modes that
carry no net flux (surge, sway, roll, yaw of a body on an even keel ...), meaningless for those
that do (heave: the rigid-lid heave added mass in finite depth is infinite), which
:func:`rigid_body_added_mass` refuses.

The Neumann problem
-------------------
For a rigid body moving in mode ``k`` (generalised normal ``n_k``,
:meth:`PanelMesh.rigid_body_modes`), at the panel centroids ``x_i`` approached from the fluid:
either the source distribution of Yuan, Incecik & Day 2014 (eq 38-41),

    ``-2 pi sigma_i + sum_j (dS_ij / dn_i) sigma_j = n_k,i``,   ``phi = S sigma``,

or Green's second identity with the potential as unknown (the "direct" method),

    ``2 pi phi_i - sum_j D_ij phi_j = -sum_j S_ij n_k,j``,
    ``D_ij = int_j d(1/r)/dn_xi dA`` (the solid angle of panel ``j`` seen from ``x_i``),

both with the images in ``S`` and ``D`` (the mirror planes drop out of the identity: there
``G`` or ``dG/dn`` and ``phi`` or ``d phi/dn`` vanish); then
``A_kl = -rho sum_i phi_l(x_i) n_k,i A_i`` (see :mod:`solver.panel.mesh` for the sign).  The
source form is what the free-surface problems need (velocities anywhere from ``sigma``), but
with flat panels it converges at first order on curved bodies; the direct form at second
order (measured on the sphere: 2.8 % against 0.11 % at 2048 panels).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from solver.constants import SEAWATER_DENSITY_KG_M3
from solver.errors import InputError, PhysicsError
from solver.panel.mesh import PanelMesh, _reference_points
from solver.validation import positive

NEAR_FIELD_FACTOR = 4.0
"""Exact integration within this many panel diameters of the centroid."""
MONOPOLE_FACTOR = 10.0
"""Monopole only beyond this many panel diameters (monopole plus quadrupole in between)."""
BLOCK_PAIRS = 1 << 16
"""Field point-panel pairs evaluated at once (bounds the memory of the work arrays)."""
DEFAULT_PERIODS = 8
"""Periods (4 images each way, ``4 h``) of the two-mirror image series summed by default."""


# ====================================================================== panel sets
@dataclass(frozen=True)
class _Panels:
    """Geometry of a set of planar panels (the mesh's, or one of its images)."""

    corners: np.ndarray    # (m, 4, 3) planar corners, counter-clockwise about `normals`
    centroids: np.ndarray  # (m, 3)
    normals: np.ndarray    # (m, 3)
    areas: np.ndarray      # (m,)
    sizes: np.ndarray      # (m,)
    moments: np.ndarray    # (m, 3, 3) second moments about the centroid
    dipole_normals: np.ndarray  # (m, 3) the body normal carried to the image (M n)
    sign: float = 1.0      # strength of the image relative to the panel
    offset: np.ndarray | None = None  # (m,) constant subtracted from the potential (regularised)

    @classmethod
    def of(cls, mesh: PanelMesh) -> _Panels:
        return cls(mesh.planar_corners, mesh.centroids, mesh.normals, mesh.areas, mesh.sizes,
                   mesh.second_moments, mesh.normals)

    def shifted(self, offset) -> _Panels:
        """The panels moved by ``offset`` (3,)."""
        return _Panels(self.corners + offset, self.centroids + offset, self.normals,
                       self.areas, self.sizes, self.moments, self.dipole_normals, self.sign,
                       self.offset)

    def image(self, flip: bool, shift: float, sign: float, offset=None) -> _Panels:
        """The panels mapped by ``z -> -z + shift`` (``flip``) or ``z -> z + shift``."""
        corners = self.corners.copy()
        centroids = self.centroids.copy()
        normals = self.normals.copy()
        moments = self.moments.copy()
        mirrored = self.dipole_normals.copy()
        if flip:
            corners[..., 2] = shift - corners[..., 2]
            centroids[:, 2] = shift - centroids[:, 2]
            # A mirror reverses the sense of the corners: their right-hand normal is -M n,
            # while the body's normal is carried to M n.
            normals[:, :2] *= -1.0
            mirrored[:, 2] *= -1.0
            moments[:, 2, :2] *= -1.0
            moments[:, :2, 2] *= -1.0
        else:
            corners[..., 2] += shift
            centroids[:, 2] += shift
        return _Panels(corners, centroids, normals, self.areas, self.sizes, moments, mirrored,
                       float(sign), offset)


# ====================================================================== image systems
@dataclass(frozen=True)
class ImageSystem:
    """Mirror planes of the Green function.

    Parameters
    ----------
    free_surface : {None, "rigid_lid", "infinite_frequency"} or {+1, -1}
        Image in ``z = 0``: none, ``+1`` (rigid lid, zero frequency: the double body) or
        ``-1`` (``phi = 0`` on ``z = 0``, infinite frequency).
    depth_m : float, optional
        Water depth ``h``: image in the seabed ``z = -h`` with sign ``+1``
        (Yuan, Incecik & Day 2014 eq 39).
    n_periods : int
        Periods of the series when both mirrors are present (see the module notes).
    """

    free_surface: object = None
    depth_m: float | None = None
    n_periods: int = DEFAULT_PERIODS
    sign: int | None = field(default=None, init=False)

    def __post_init__(self):
        aliases = {None: None, "none": None, "rigid_lid": 1, "infinite_frequency": -1,
                   1: 1, -1: -1}
        key = self.free_surface.lower() if isinstance(self.free_surface, str) else \
            self.free_surface
        if isinstance(key, bool) or key not in aliases:
            raise InputError("free_surface", "must be None, 'rigid_lid' (+1) or "
                             f"'infinite_frequency' (-1) (got {self.free_surface!r})")
        object.__setattr__(self, "sign", aliases[key])
        if self.depth_m is not None:
            object.__setattr__(self, "depth_m", positive(self.depth_m, "depth_m"))
        n = self.n_periods
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise InputError("n_periods", f"must be a whole number >= 1 (got {n!r})")

    @property
    def label(self) -> str:
        """Plain-words name of the condition (for results)."""
        surface = {None: "unbounded above", 1: "rigid lid (zero frequency)",
                   -1: "phi = 0 on z = 0 (infinite frequency)"}[self.sign]
        bottom = "infinite depth" if self.depth_m is None else f"depth {self.depth_m:g} m"
        return f"{surface}, {bottom}"

    @property
    def regularised(self) -> bool:
        """True for the two rigid walls, whose series is made convergent by constants."""
        return self.sign == 1 and self.depth_m is not None

    def images(self, panels: _Panels) -> list[_Panels]:
        """The panels themselves and all their images, as panel sets with signs."""
        sets = [panels]
        h, s = self.depth_m, self.sign
        if h is None:
            if s is not None:
                sets.append(panels.image(True, 0.0, s))
            return sets
        if s is None:
            sets.append(panels.image(True, -2.0 * h, 1.0))
            return sets
        # Image q (q = +-1, +-2, ...) lies q h from mid-depth for a source at mid-depth:
        # even q the translation z -> z + q h, odd q the reflection z -> -z + (q - 1) h.
        # Signs: s^ceil(q/2) above (q > 0), s^floor(|q|/2) below.  The series is cut at
        # |q| <= 4 N and averaged over the last period of its sign pattern (4 partial sums).
        q_max = 4 * int(self.n_periods)
        for q in range(-q_max, q_max + 1):
            if q == 0:
                continue
            weight = min(1.0, (q_max - abs(q) + 1) / 4.0)
            power = (q + 1) // 2 if q > 0 else (-q) // 2
            sign = weight * float(s) ** power
            offset = (panels.areas / (abs(q) * h)
                      if (self.regularised and abs(q) > 1) else None)
            if q % 2 == 0:
                sets.append(panels.image(False, q * h, sign, offset))
            else:
                sets.append(panels.image(True, (q - 1) * h, sign, offset))
        return sets


# ====================================================================== kernels
def _exact(points, corners, normals, centroids, on_panel=None):
    """Exact potential (k,) and gradient (k, 3) of unit-density panels at points, pairwise.

    ``points`` (k, 3), ``corners`` (k, 4, 3), ``normals`` and ``centroids`` (k, 3);
    ``on_panel`` (k,) marks points lying on their panel (principal value: ``Omega = 0``).
    """
    a = corners - points[:, None, :]                       # (k, 4, 3)
    r = np.sqrt(np.einsum("kvj,kvj->kv", a, a))            # (k, 4)
    b = np.roll(a, -1, axis=1)                             # a_k+1
    rb = np.roll(r, -1, axis=1)
    edge = b - a
    s = np.sqrt(np.einsum("kvj,kvj->kv", edge, edge))
    dot = np.einsum("kvj,kvj->kv", a, b)
    cross = np.cross(a, b)
    cross2 = np.einsum("kvj,kvj->kv", cross, cross)
    rr = r * rb
    with np.errstate(divide="ignore", invalid="ignore"):
        bracket = np.where(dot >= 0.0, rr + dot, cross2 / (rr - dot))
        log = np.log((r + rb + s) ** 2 / (2.0 * bracket))
    real_edge = s > 0.0
    log = np.where(real_edge, log, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        tangent = np.where(real_edge[..., None], edge / s[..., None], 0.0)
    nu = np.cross(tangent, normals[:, None, :])           # outward in-plane edge normals
    d = np.einsum("kvj,kvj->kv", a, nu)
    # d * log: an edge whose line passes through the point (d = 0) contributes nothing to S
    potential_edges = (d * np.where(d == 0.0, 0.0, log)).sum(axis=1)
    z = np.einsum("kj,kj->k", points - centroids, normals)
    omega = _solid_angle(a, r)
    if on_panel is not None:
        omega = np.where(on_panel, 0.0, omega)
    potential = potential_edges - z * omega
    gradient = -np.einsum("kv,kvj->kj", log, nu) - omega[:, None] * normals
    return potential, gradient


def _solid_angle(a, r):
    """Signed solid angle ``int z / r^3 dA`` of the quadrilaterals (fan of two triangles)."""
    total = np.zeros(a.shape[0])
    for i, j, k in ((0, 1, 2), (0, 2, 3)):
        p, q, w = a[:, i], a[:, j], a[:, k]
        triple = np.einsum("kj,kj->k", p, np.cross(q, w))
        denominator = (r[:, i] * r[:, j] * r[:, k]
                       + np.einsum("kj,kj->k", p, q) * r[:, k]
                       + np.einsum("kj,kj->k", p, w) * r[:, j]
                       + np.einsum("kj,kj->k", q, w) * r[:, i])
        total += -2.0 * np.arctan2(triple, denominator)
    return total


def _quadrupole(rvec, r2, moments):
    """Quadrupole corrections of the potential (k,) and gradient (k, 3), pairwise.

    ``rvec`` (k, 3) from the centroids to the points, ``r2`` (k,) its square length,
    ``moments`` (k, 3, 3) the panels' second moments about their centroids.
    """
    qr = np.einsum("kab,kb->ka", moments, rvec)
    rqr = np.einsum("ka,ka->k", rvec, qr)
    trace = np.einsum("kaa->k", moments)
    inv_r2 = 1.0 / r2
    inv_r3 = np.sqrt(inv_r2) * inv_r2
    inv_r5 = inv_r3 * inv_r2
    potential = 1.5 * rqr * inv_r5 - 0.5 * trace * inv_r3
    gradient = 3.0 * inv_r5[:, None] * qr + (inv_r5 * (1.5 * trace - 7.5 * rqr * inv_r2)
                                             )[:, None] * rvec
    return potential, gradient


def _accumulate(points, field_normals, panels: _Panels, self_panel, near_factor,
                monopole_factor, out: dict):
    """Add one panel set's influence at ``points`` (b, 3) to the output blocks, in place.

    Monopole for every pair first (``r^2`` from a matrix product), then the quadrupole
    correction for pairs within ``monopole_factor`` diameters, then the exact integrals within
    ``near_factor`` diameters (and on a point's own panel) in place of both.  ``out`` holds
    the blocks to fill: ``"potential"`` (b, m), ``"velocity"`` (3, b, m), ``"normal"`` (b, m,
    the velocity along ``field_normals``), ``"dipole"`` (b, m, the derivative along the
    source normal, ``-grad S . n_j``).  Coordinates should be centred on the mesh (the
    distances of far pairs come from ``|x|^2 + |c|^2 - 2 x.c``).
    """
    c = panels.centroids
    area = panels.areas
    source_normals = panels.dipole_normals
    r2 = (np.einsum("bj,bj->b", points, points)[:, None] + np.einsum("mj,mj->m", c, c)[None, :]
          - 2.0 * (points @ c.T))
    np.maximum(r2, 1e-300, out=r2)
    size2 = panels.sizes ** 2
    near = r2 < (near_factor * near_factor) * size2
    if self_panel is not None:
        own = np.flatnonzero(self_panel >= 0)
        near[own, self_panel[own]] = True
    band = ~near
    band &= r2 < (monopole_factor * monopole_factor) * size2
    near_i, near_j = np.nonzero(near)
    r2[near_i, near_j] = 1.0  # a harmless monopole there, replaced by the exact value below
    inv_r = 1.0 / np.sqrt(r2)
    factor = inv_r * inv_r * inv_r
    factor *= -panels.sign * area              # d(A/r)/dx = -A r_vec / r^3
    potential = inv_r
    potential *= area
    velocity, normal, dipole = out.get("velocity"), out.get("normal"), out.get("dipole")
    if velocity is not None:
        for k in range(3):
            velocity[k] += factor * (points[:, k:k + 1] - c[None, :, k])
    if normal is not None:
        projection = np.einsum("bj,bj->b", points, field_normals)[:, None] - field_normals @ c.T
        projection *= factor
        normal += projection
    if dipole is not None:
        projection = (points @ source_normals.T
                      - np.einsum("mj,mj->m", c, source_normals)[None, :])
        projection *= factor
        dipole -= projection
    corrections = []
    ii, jj = np.nonzero(band)
    if ii.size:
        rv = points[ii] - c[jj]
        corrections.append((ii, jj) + _quadrupole(rv, np.einsum("kj,kj->k", rv, rv),
                                                  panels.moments[jj]))
    ii, jj = near_i, near_j
    if ii.size:
        on = None if self_panel is None else self_panel[ii] == jj
        pe, ge = _exact(points[ii], panels.corners[jj], panels.normals[jj], c[jj], on)
        rv = points[ii] - c[jj]
        # replace the monopole added above (with r^2 = 1) by the exact value
        corrections.append((ii, jj, pe - potential[ii, jj], ge + area[jj, None] * rv))
    sign = panels.sign
    for ii, jj, dp, dg in corrections:
        potential[ii, jj] += dp
        dg = sign * dg
        if velocity is not None:
            for k in range(3):
                velocity[k][ii, jj] += dg[:, k]
        if normal is not None:
            normal[ii, jj] += np.einsum("kj,kj->k", dg, field_normals[ii])
        if dipole is not None:
            dipole[ii, jj] -= np.einsum("kj,kj->k", dg, source_normals[jj])
    if panels.offset is not None:
        potential -= panels.offset
    potential *= sign
    out["potential"] += potential


# ====================================================================== matrices
@dataclass(frozen=True, eq=False)
class InfluenceMatrices:
    """Influence coefficients of a mesh's source panels at a set of field points.

    Built once per geometry (:func:`influence_matrices`) and reused for every frequency and
    problem.  Entry ``[i, j]``: at field point ``i``, the effect of a unit density on panel
    ``j`` together with all its images.

    Attributes
    ----------
    potential : ndarray, shape (n_points, n_panels)
        ``S_ij``, m.
    velocity : ndarray, shape (3, n_points, n_panels) or None
        ``grad_x S_ij`` (dimensionless), principal value on a point's own panel.
    normal_velocity : ndarray, shape (n_points, n_panels) or None
        ``grad S_ij . n_i`` for the field normals, principal value.
    dipole : ndarray, shape (n_points, n_panels) or None
        ``D_ij = int_j d(1/r)/dn_xi dA`` (images with their normals mirrored), the potential of
        a unit normal dipole density (Green's identity), principal value (0 on the own panel).
    field_normals : ndarray, shape (n_points, 3) or None
    self_panel : ndarray of int, shape (n_points,)
        The panel each point lies on (``-1``: none).
    panel_normals : ndarray, shape (n_panels, 3)
    images : ImageSystem
    """

    potential: np.ndarray
    velocity: np.ndarray | None
    normal_velocity: np.ndarray | None
    dipole: np.ndarray | None
    field_normals: np.ndarray | None
    self_panel: np.ndarray
    panel_normals: np.ndarray
    images: ImageSystem

    @property
    def shape(self) -> tuple[int, int]:
        return self.potential.shape

    def normal_derivative(self, normals=None, side: int = 1) -> np.ndarray:
        """``d S_ij / d n_i`` at the points, with the source sheet's jump.

        On a point's own panel ``j``: the principal value plus ``-2 pi side (n_i . n_j)``, the
        limit on the side the panel normal points to (``side = +1``, the fluid side of a body)
        or on the other (``side = -1``).

        Parameters
        ----------
        normals : array_like, shape (n_points, 3), optional
            Default: the field normals given at construction.
        side : {+1, -1}

        Returns
        -------
        ndarray, shape (n_points, n_panels)
            A new array.
        """
        if side not in (1, -1):
            raise InputError("side", f"must be +1 or -1 (got {side!r})")
        if normals is None:
            if self.normal_velocity is None:
                raise InputError("normals", "are needed: the matrices were built without")
            n = self.field_normals
            matrix = self.normal_velocity.copy()
        else:
            n = np.asarray(normals, dtype=float)
            if n.shape != (self.shape[0], 3):
                raise InputError("normals", f"must have shape ({self.shape[0]}, 3)")
            if self.velocity is None:
                raise InputError("normals", "other normals need the velocity (velocity=True)")
            matrix = np.einsum("kij,ik->ij", self.velocity, n)
        rows = np.flatnonzero(self.self_panel >= 0)
        cols = self.self_panel[rows]
        matrix[rows, cols] += -2.0 * math.pi * side * np.einsum(
            "ij,ij->i", n[rows], self.panel_normals[cols])
        return matrix


def field_point_arguments(mesh: PanelMesh, field_points=None, self_panel=None, normals=None):
    """Checked field points (k, 3), the panel each lies on (k,) int, and field normals.

    Defaults: the panel centroids, each on its own panel, with the panel normals; given points
    lie on no panel unless ``self_panel`` says so.  Raises :class:`InputError` naming the
    argument.
    """
    if field_points is None:
        points = np.array(mesh.centroids)
        own = np.arange(mesh.n_panels) if self_panel is None else None
        if normals is None:
            normals = mesh.normals
    else:
        points = np.array(field_points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3 or not np.isfinite(points).all():
            raise InputError("field_points", "must be a (k, 3) array of finite numbers")
        own = None
    if self_panel is not None:
        own = np.array(self_panel).reshape(-1)
        if own.size != points.shape[0] or not np.issubdtype(own.dtype, np.integer) \
                or (own >= mesh.n_panels).any() or (own < -1).any():
            raise InputError("self_panel", "must give a panel index (or -1) for each point")
    if own is None:
        own = np.full(points.shape[0], -1)
    field_normals = None
    if normals is not None:
        field_normals = np.array(normals, dtype=float)
        if field_normals.shape != points.shape or not np.isfinite(field_normals).all():
            raise InputError("normals", f"must be finite, of shape {points.shape}")
    return points, own.astype(np.int64), field_normals


def influence_matrices(mesh: PanelMesh, field_points=None, *, images: ImageSystem | None = None,
                       self_panel=None, normals=None, velocity: bool = True,
                       dipole: bool = False, near_factor: float = NEAR_FIELD_FACTOR,
                       monopole_factor: float = MONOPOLE_FACTOR) -> InfluenceMatrices:
    """Potential and velocity influence coefficients of a mesh's panels (and their images).

    Vectorised over all (field point, panel) pairs in blocks of about :data:`BLOCK_PAIRS`;
    exact integrals within ``near_factor`` panel diameters, multipoles beyond (module notes).

    Parameters
    ----------
    mesh : PanelMesh
        The source panels.
    field_points : array_like, shape (k, 3), optional
        Where the influence is wanted, m.  Default: the panel centroids (collocation points),
        each on its own panel.
    images : ImageSystem, optional
        Mirror planes; default none (unbounded fluid).
    self_panel : array_like of int, shape (k,), optional
        The panel each field point lies on (``-1``: none); default ``arange(m)`` at the
        centroids, all ``-1`` elsewhere.
    normals : array_like, shape (k, 3), optional
        Field normals for :attr:`InfluenceMatrices.normal_velocity`; default the panel normals
        at the centroids.
    velocity : bool
        Keep the three velocity components (three matrices); otherwise only their projection
        on the field normals.
    dipole : bool
        Also build the dipole matrix (Green's identity, :func:`rigid_body_added_mass` with
        ``formulation="direct"``).
    near_factor, monopole_factor : float
        Switch distances in panel diameters (module notes); with ``monopole_factor <=
        near_factor`` there is no quadrupole band.

    Returns
    -------
    InfluenceMatrices
        Read-only arrays.
    """
    if not isinstance(mesh, PanelMesh):
        raise InputError("mesh", "must be a PanelMesh")
    images = ImageSystem() if images is None else images
    if not isinstance(images, ImageSystem):
        raise InputError("images", "must be an ImageSystem")
    near = positive(near_factor, "near_factor")
    mono = positive(monopole_factor, "monopole_factor")
    points, own, field_normals = field_point_arguments(mesh, field_points, self_panel, normals)

    _check_sides(mesh, images)
    origin = mesh.centroids.mean(axis=0)
    sets = [p.shifted(-origin) for p in images.images(_Panels.of(mesh))]
    points = points - origin
    k, m = points.shape[0], mesh.n_panels
    arrays = {"potential": np.zeros((k, m))}
    if velocity:
        arrays["velocity"] = np.zeros((3, k, m))
    elif field_normals is not None:
        arrays["normal"] = np.zeros((k, m))
    if dipole:
        arrays["dipole"] = np.zeros((k, m))
    rows = max(1, BLOCK_PAIRS // max(m, 1))
    any_own = bool((own >= 0).any())
    for start in range(0, k, rows):
        block = slice(start, min(k, start + rows))
        fn = None if field_normals is None else field_normals[block]
        out = {name: (a[:, block] if name == "velocity" else a[block])
               for name, a in arrays.items()}
        for index, panels in enumerate(sets):
            sp = own[block] if (index == 0 and any_own) else None
            _accumulate(points[block], fn, panels, sp, near, mono, out)
    if velocity and field_normals is not None:
        arrays["normal"] = np.einsum("kij,ik->ij", arrays["velocity"], field_normals)
    for array in list(arrays.values()) + [own]:
        array.setflags(write=False)
    return InfluenceMatrices(arrays["potential"], arrays.get("velocity"), arrays.get("normal"),
                             arrays.get("dipole"), field_normals, own, mesh.normals, images)


def _check_sides(mesh: PanelMesh, images: ImageSystem) -> None:
    """Refuse panels beyond a mirror plane or lying in it (their image would coincide)."""
    tol = 1e-9 * mesh.extent
    z = mesh.corners[..., 2]
    planes = []
    if images.sign is not None:
        planes.append(("the free surface z = 0", 0.0, 1.0))
    if images.depth_m is not None:
        planes.append((f"the seabed z = {-images.depth_m:g} m", -images.depth_m, -1.0))
    for name, level, side in planes:
        beyond = np.flatnonzero(((z - level) * side > tol).any(axis=1))
        if beyond.size:
            raise InputError("mesh", f"panel {beyond[0]} reaches beyond {name}, a mirror plane "
                             "of the Green function")
        inside = np.flatnonzero((np.abs(z - level) <= tol).all(axis=1))
        if inside.size:
            raise InputError("mesh", f"panel {inside[0]} lies in {name}, a mirror plane of the "
                             "Green function (the plane is represented by the image)")


# ====================================================================== Neumann problem
@dataclass(frozen=True)
class AddedMass:
    """An added-mass matrix with its labels.

    Attributes
    ----------
    matrix : ndarray, shape (6 nb, 6 nb)
        ``A_ij``: force (moment) in mode ``i`` per unit acceleration in mode ``j``; kg, kg m,
        kg m^2.
    dofs : tuple of str
        Mode labels (``"surge"`` ..., or ``"body__surge"`` ... for several bodies).
    condition : str
        The boundary condition (:attr:`ImageSystem.label`) and formulation.
    rho : float
        Water density, kg/m^3.
    reference_points : ndarray, shape (nb, 3)
        Centres of rotation, m.
    """

    matrix: np.ndarray
    dofs: tuple[str, ...]
    condition: str
    rho: float
    reference_points: np.ndarray

    def __getitem__(self, key) -> float:
        """``added_mass["heave", "heave"]``: one coefficient by mode labels."""
        i, j = key
        try:
            return float(self.matrix[self.dofs.index(i), self.dofs.index(j)])
        except ValueError:
            raise InputError("dof", f"must be one of {list(self.dofs)} (got {key!r})") from None

    def as_dict(self) -> dict:
        """Plain dict (lists), for JSON."""
        return {"dofs": list(self.dofs), "matrix": self.matrix.tolist(),
                "condition": self.condition, "rho_kg_m3": self.rho,
                "reference_points_m": self.reference_points.tolist()}


@dataclass(frozen=True, eq=False)
class RigidBodySolution:
    """Solution of the rigid-body Neumann problems of a mesh, one column per mode.

    Attributes
    ----------
    potential : ndarray, shape (m, 6 nb)
        Potential at the panel centroids per unit velocity of each mode, m^2/s per (m/s).
    sigma : ndarray, shape (m, 6 nb) or None
        Source densities (source formulation), m/s per (m/s).
    added_mass : AddedMass
    formulation : str
    """

    potential: np.ndarray
    sigma: np.ndarray | None
    added_mass: AddedMass
    formulation: str

    @property
    def dofs(self) -> tuple[str, ...]:
        return self.added_mass.dofs


def rigid_body_added_mass(mesh: PanelMesh, images: ImageSystem | None = None, *,
                          formulation: str = "direct", reference_points=None,
                          rho: float = SEAWATER_DENSITY_KG_M3, dofs=None,
                          influence: InfluenceMatrices | None = None) -> RigidBodySolution:
    """Added masses of the rigid-body modes in a frequency-independent limit.

    Each body moves in each of its six modes with the others fixed (Yuan, Incecik & Day 2014 eq 4-7,
    no waves: unbounded fluid, a wall, a rigid lid or ``phi = 0`` on ``z = 0``, see
    :class:`ImageSystem`).  Two discretisations of the same problem, at the panel centroids
    ``x_i`` approached from the fluid, for the generalised normals ``n_k``:

    - ``"source"`` (Yuan, Incecik & Day 2014 eq 38-41):
      ``-2 pi sigma_i + sum_j (dS_ij/dn_i) sigma_j = n_k,i``, then ``phi = S sigma``.  Flat panels
      miss the surface's curvature on their own panel, which leaves an error of first order in the
      panel size on curved bodies (about ``rho_p / (4 R)`` in the normal velocity for a panel of
      equivalent radius ``rho_p`` on a sphere of radius ``R``);
    - ``"direct"`` (Green's second identity, the potential as unknown):
      ``2 pi phi_i - sum_j D_ij phi_j = -sum_j S_ij n_k,j``, which is second order
      (the dipole matrix ``D`` sums exactly to ``-4 pi`` over a closed polyhedron).

    Then ``A_kl = -rho sum_i phi_l,i n_k,i A_i``.

    Parameters
    ----------
    mesh : PanelMesh
        Wetted surface(s): closed for a body in unbounded fluid or near a wall; open at
        ``z = 0`` for a floating body with a free-surface image.
    images : ImageSystem, optional
        The boundary condition (default: unbounded fluid).
    formulation : {"direct", "source"}
    reference_points : array_like, shape (3,) or (nb, 3), optional
        Centres of rotation, m; default the origin.
    rho : float
        Water density, kg/m^3.
    dofs : sequence of str, optional
        The modes to solve for, among :attr:`PanelMesh.dof_names`; default all.
    influence : InfluenceMatrices, optional
        Matrices already built for this mesh at its centroids with the same images (with the
        dipole matrix for the direct formulation).

    Returns
    -------
    RigidBodySolution
        Columns (and the added-mass matrix) in the order of ``dofs``.

    Raises
    ------
    PhysicsError
        With two rigid walls (rigid lid and seabed), for a mode with a net flux through the
        body (heave ...): its added mass is infinite (module notes).
    """
    images = ImageSystem() if images is None else images
    if formulation not in ("direct", "source"):
        raise InputError("formulation", f"must be 'direct' or 'source' (got {formulation!r})")
    density = positive(rho, "rho")
    refs = _reference_points(reference_points, mesh.n_bodies)
    names = mesh.dof_names if dofs is None else tuple(dofs)
    unknown = [d for d in names if d not in mesh.dof_names]
    if unknown or not names:
        raise InputError("dofs", f"must be among {list(mesh.dof_names)} (got {list(names)})")
    chosen = [mesh.dof_names.index(d) for d in names]
    modes = mesh.rigid_body_modes(refs)[:, chosen]
    if images.regularised:
        flux = np.abs(modes.T @ mesh.areas)
        # scale of each mode's flux: the wetted area (times the body's size for rotations)
        lever = np.tile(np.repeat([1.0, mesh.extent], 3), mesh.n_bodies)[chosen]
        carrying = np.flatnonzero(flux > 1e-6 * mesh.areas.sum() * lever)
        if carrying.size:
            names_flux = [names[i] for i in carrying]
            raise PhysicsError("images", "between a rigid lid and the seabed a mode with a net "
                               f"flux through the body has an infinite added mass: "
                               f"{names_flux}; leave it out (dofs), drop the rigid lid or take "
                               "the infinite-frequency limit")
    direct = formulation == "direct"
    if influence is None:
        influence = influence_matrices(mesh, images=images, velocity=False, dipole=direct)
    elif influence.shape != (mesh.n_panels, mesh.n_panels) \
            or not np.array_equal(influence.self_panel, np.arange(mesh.n_panels)):
        raise InputError("influence", "must be built for this mesh at its centroids")
    if direct:
        if influence.dipole is None:
            raise InputError("influence", "the direct formulation needs the dipole matrix "
                             "(dipole=True)")
        matrix = -np.array(influence.dipole)
        matrix[np.diag_indices_from(matrix)] += 2.0 * math.pi
        potential = np.linalg.solve(matrix, -(influence.potential @ modes))
        sigma = None
    else:
        sigma = np.linalg.solve(influence.normal_derivative(), modes)
        potential = influence.potential @ sigma
    added = -density * (modes * mesh.areas[:, None]).T @ potential
    label = f"{images.label}; {formulation} formulation"
    return RigidBodySolution(potential, sigma, AddedMass(added, names, label, density, refs),
                             formulation)
