"""Forward speed in the Rankine panel method of Yuan, Incecik & Day 2014: the pieces that change
with ``u0``.

Two ships advance with the common speed ``u0`` in +x through regular waves; the problems are
posed in axes moving with them, where the undisturbed flow is the uniform stream ``-u0 e_x``
(the steady disturbance ``phi_s`` is neglected, Yuan, Incecik & Day 2014 eq 1).  With time factor
``exp(-i omega t)`` (``omega`` the encounter frequency ``omega_e``):

- encounter frequency ``omega_e = omega_0 - k u0 cos(beta)`` (:func:`encounter_frequency`,
  :func:`wave_frequency` for the inverse);
- body condition eq 4-7, ``d phi_j / dn = -i omega_e n_j + u0 m_j``, with the m-terms of the
  uniform stream, eq 8, ``(m_1 .. m_6) = (0, 0, 0, 0, n_3, -n_2)`` (:func:`m_terms`; ``n`` out
  of the body, any centre of rotation);
- free-surface condition eq 9, ``g phi_z - omega^2 phi + 2 i omega u0 phi_x + u0^2 phi_xx =
  0``, with the x-derivatives taken by upwind differences (:func:`upwind_operators`, eq 40);
- pressure eq 28, ``p = rho (i omega phi + u0 phi_x)``, which needs ``phi_x`` on the hull
  (:func:`surface_gradient_x`);
- radiation condition eq 25-26 on the control surface with the ring wave's local wavenumber
  ``k_s`` and rotation ``theta`` (:func:`doppler_condition`, from
  :func:`solver.panel.radiation.ring_wave`);
- wave elevation (eq 37), ``zeta = (i omega phi + u0 phi_x) / g`` -- the dynamic free-surface
  condition belonging to eq 9 and eq 28 (eq 37 as printed carries ``-u0 phi_x``: with ``exp(-i
  omega t)`` and the stream ``-u0 e_x``, ``g zeta = -(d/dt - u0 d/dx) phi``, which is the sign
  eq 28 has and the one that reproduces eq 9 with the kinematic condition).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq
from scipy.sparse import csr_matrix
from scipy.spatial import cKDTree

from solver.constants import GRAVITY_M_S2
from solver.errors import InputError
from solver.panel.mesh import PanelMesh
from solver.panel.radiation import finite_depth_wavenumber, ring_wave

FOLLOWING_SEAS_COSINE = 1e-9
"""With forward speed, headings with ``cos(beta)`` above this (following and quartering seas)
are refused: one encounter frequency belongs to up to three wave frequencies there."""
UPWIND_RADIUS = 2.5
"""Radius of the free-surface difference stencils, in local spacings (:func:`upwind_operators`)."""
UPWIND_CANDIDATES = 64
"""Nearest points examined for each stencil."""
CENTRAL_BALANCE = 0.5
"""``D_x`` is the central fit where the stencil has points on both sides along x -- the
smaller side at least this fraction of the larger -- and the one-sided fit elsewhere
(:func:`upwind_operators`)."""
FIT_CONDITION = 1e5
"""Largest condition number of a stencil's least-squares normal matrix (in local spacings):
beyond it the points do not span the quadratic (e.g. only two grid columns upstream, one of
them a hair ahead), and the stencil is widened."""


# ====================================================================== frequencies
def encounter_frequency(omega, wavenumber, speed_m_s: float, heading) -> np.ndarray:
    """Encounter frequency ``omega_e = omega_0 - k u0 cos(beta)``, rad/s.

    Parameters
    ----------
    omega : array_like
        Wave frequency ``omega_0`` (earth-fixed), rad/s.
    wavenumber : array_like
        Its wavenumber ``k``, rad/m.
    speed_m_s : float
        ``u0`` (ship moving +x), m/s.
    heading : array_like
        Wave direction ``beta``, rad (``pi`` head seas).

    Returns
    -------
    ndarray
        rad/s (broadcast of the inputs).
    """
    return np.asarray(omega, float) - np.asarray(wavenumber, float) * speed_m_s * np.cos(
        np.asarray(heading, float))


def wave_frequency(omega_e: float, speed_m_s: float, heading: float, depth_m: float | None,
                   gravity: float = GRAVITY_M_S2) -> float:
    """The wave frequency ``omega_0`` that a ship at ``u0`` meets at ``omega_e``, rad/s.

    Inverse of :func:`encounter_frequency` with ``k = k(omega_0)`` (finite-depth dispersion).
    For ``cos(beta) <= 0`` (head to beam seas) ``omega_e(omega_0)`` increases monotonically from
    0, so the inverse is unique and lies in ``(0, omega_e]``.

    Raises
    ------
    InputError
        ``headings`` for following or quartering seas with forward speed.
    """
    c = math.cos(heading)
    if speed_m_s == 0.0 or abs(c) <= FOLLOWING_SEAS_COSINE:
        return float(omega_e)
    if c > 0.0:
        raise InputError("headings", f"following and quartering seas (heading {heading:g} rad, "
                         "cos > 0) are not solved with forward speed: one encounter frequency "
                         "belongs to several wave frequencies there")

    def residual(w0):
        return w0 - finite_depth_wavenumber(w0, depth_m, gravity) * speed_m_s * c - omega_e
    return float(brentq(residual, 1e-12 * omega_e, omega_e, xtol=1e-14 * omega_e,
                        rtol=1e-14))


# ====================================================================== body
def m_terms(mesh: PanelMesh) -> np.ndarray:
    """The m-terms of the uniform stream, Yuan, Incecik & Day 2014 eq 8, per unit speed, shape
    (m, 6 nb).

    ``(m_1, m_2, m_3) = 0``, ``(m_4, m_5, m_6) = (0, n_3, -n_2)`` on each body's own panels
    (columns as :meth:`PanelMesh.rigid_body_modes`): ``-(n . grad)(x x W)`` for ``W = -e_x``,
    the same about any centre of rotation.  The body condition of mode ``j`` per unit velocity
    amplitude (``-i omega eta_j``) is then ``d psi_j/dn = n_j + (i u0 / omega) m_j``.

    Returns
    -------
    ndarray, shape (n_panels, 6 n_bodies)
        1/1 (per m/s of ``u0``).
    """
    out = np.zeros((mesh.n_panels, 6 * mesh.n_bodies))
    n = mesh.normals
    for b in range(mesh.n_bodies):
        on = mesh.body_index == b
        out[on, 6 * b + 4] = n[on, 2]
        out[on, 6 * b + 5] = -n[on, 1]
    return out


def surface_gradient_x(mesh: PanelMesh) -> csr_matrix:
    """Sparse operator ``T`` giving ``d phi/dx = T phi + n_x d phi/dn`` at the hull's centroids.

    The tangential gradient at each panel is that of a least-squares quadratic in the panel's
    tangent-plane coordinates through the centroid values of the panel and of the panels
    sharing a vertex with it (a 3 x 3 block on a structured hull mesh, whatever the panels'
    aspect ratio) on the same body whose normals lie within 60 degrees of its own (so that a
    keel, stem or chine does not mix faces); where those cannot carry a quadratic (the
    waterline row, a pole), a linear fit.  The normal part is the body condition.

    Parameters
    ----------
    mesh : PanelMesh
        The bodies' wetted surfaces.

    Returns
    -------
    scipy.sparse.csr_matrix, shape (n, n)
        1/m.
    """
    c, n = mesh.centroids, mesh.normals
    count = mesh.n_panels
    idx, ok = _vertex_neighbours(mesh)
    ok &= (mesh.body_index[idx] == mesh.body_index[:, None]) & (
        np.einsum("pkj,pj->pk", n[idx], n) > 0.5)
    # tangent basis: t1 along the projection of e_x (or e_y where the normal is along x)
    ex = np.where((np.abs(n[:, 0]) < 0.9)[:, None], [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = ex - np.einsum("pj,pj->p", ex, n)[:, None] * n
    t1 /= np.linalg.norm(t1, axis=1)[:, None]
    t2 = np.cross(n, t1)
    rel = c[idx] - c[:, None, :]
    size = np.sqrt(mesh.areas)[:, None]
    u = np.einsum("pkj,pj->pk", rel, t1) / size
    v = np.einsum("pkj,pj->pk", rel, t2) / size
    basis = np.stack([np.ones_like(u), u, v, u * u, u * v, v * v], axis=-1)
    weight = np.where(ok, 1.0 / (1.0 + u * u + v * v), 0.0)
    weight[:, 0] = 10.0                                   # through the panel's own value
    coef = np.zeros(basis.shape[:1] + (6,) + basis.shape[1:2])
    done = np.zeros(count, dtype=bool)
    for used in (6, 3):                                   # quadratic, else linear
        todo = np.flatnonzero(~done)
        b = basis[todo][..., :used]
        wb = b * weight[todo][..., None]
        normal = np.einsum("pki,pkj->pij", wb, b)
        fine = np.linalg.cond(normal) < 1e6
        if used == 3 and not fine.all():
            raise InputError("mesh", "a hull panel has too few neighbours on its own face "
                             "for the surface gradient")
        coef[todo[fine], :used] = np.linalg.solve(normal[fine], wb[fine].transpose(0, 2, 1))
        done[todo[fine]] = True
        if done.all():
            break
    d1, d2 = coef[:, 1, :] / size, coef[:, 2, :] / size      # d/ds1, d/ds2 weights
    values = d1 * t1[:, 0:1] + d2 * t2[:, 0:1]
    rows = np.repeat(np.arange(count), idx.shape[1])
    out = csr_matrix((values.ravel(), (rows, idx.ravel())), shape=(count, count))
    out.eliminate_zeros()
    return out


def _vertex_neighbours(mesh: PanelMesh) -> tuple[np.ndarray, np.ndarray]:
    """Each panel and the panels sharing a vertex with it: indices (n, k) with the panel
    itself first, padded (by itself) to the largest count, and which entries are real."""
    count = mesh.n_panels
    incidence = csr_matrix((np.ones(mesh.faces.size), (np.repeat(np.arange(count), 4),
                                                       mesh.faces.ravel())),
                           shape=(count, mesh.n_vertices))
    adjacency = (incidence @ incidence.T).tocsr()
    adjacency.setdiag(0)
    adjacency.eliminate_zeros()
    lengths = np.diff(adjacency.indptr)
    width = int(lengths.max(initial=0)) + 1
    idx = np.repeat(np.arange(count)[:, None], width, axis=1)
    rows = np.repeat(np.arange(count), lengths)
    position = np.arange(adjacency.indices.size) - adjacency.indptr[rows] + 1
    idx[rows, position] = adjacency.indices
    ok = np.zeros((count, width), dtype=bool)
    ok[:, 0] = True
    ok[rows, position] = True
    return idx, ok


# ====================================================================== free surface
def upwind_operators(free_surface: PanelMesh, speed_m_s: float,
                     radius: float = UPWIND_RADIUS) -> tuple[csr_matrix, csr_matrix]:
    """Upwind difference operators ``D_x``, ``D_xx`` on the free-surface collocation points.

    Yuan, Incecik & Day 2014 eq 40 takes ``phi_xx`` by the first-order upwind difference
    ``(phi_{j+2} - 2 phi_{j+1} + phi_j) / dx^2`` along a grid line, from the point and the next two
    upstream (the stream ``-u0 e_x`` brings the information from ``+x``).  The free surface here is
    an unstructured ring grid, so the same stencil is built by least squares: at each collocation
    point a quadratic in ``(x, y)`` is fitted to the values at the point (weighted strongly)
    and at the points on its upstream side (``(x_j - x_i) u0 >= 0``) within ``radius`` times
    the local spacing (the eighth-nearest point's distance over ``sqrt 2``: ``h`` on a square
    grid), and ``D_xx`` is its second x-derivative there: on a square grid its weights summed
    over each grid column are eq 40's ``(1, -2, 1) / dx^2`` (the fit averages eq 40 over the
    neighbouring lines), first order as eq 40 is.  ``D_x`` is the x-derivative of the same fit
    over the points on both sides, central and second order: Yuan, Incecik & Day (2014) take
    ``phi_x`` analytically (in their source formulation), without numerical damping; the direct
    formulation has only the potential, and a central difference is its closest
    counterpart.  (A one-sided ``D_x`` as well damps the waves more: the heave damping of the
    Wigley III hull at Fn 0.3, ``omega_e sqrt(L/g) = 3.34``, came out a tenth lower, further
    from Journée's measurement.)  Where the points within the radius lie mostly on one side
    along x -- ahead of a bow, behind a stern, along the domain's upstream and downstream
    edges: fewer than :data:`CENTRAL_BALANCE` times as many beyond ``x_i +- h/4`` on one side
    as on the other -- the "central" fit is an extrapolation, and ``D_x`` is the one-sided fit
    there too.  With the central fit everywhere a hemisphere heaving at ``tau = 0.6`` (``ka =
    1``) had surge damping 1786, -912 and 1256 kg/s with 8 x 32, 10 x 40 and 12 x 48 hull
    panels (heave 1292, 1037, 1232 kg/s); with the rule 1570, 1269, 1204 (1261, 1167, 1244),
    while the Wigley III results do not move (Journée's Fn 0.3 forced heave: A33 and B33 within
    0.5 % of what they were; a balance of 0.3 left the hemisphere's -914).  (One-sided next to
    every waterline instead also steadied the hemisphere but took the Wigley's heave damping at
    Fn 0.3 from 7-16 % to 15-40 % below the measurement.)  The one-sided stencil adds the
    numerical damping that keeps the scheme stable (Yuan, Incecik & Day 2014 s. 4).  The stencil is
    chosen by distance, so it is as symmetric as the grid.  Where the upstream side cannot carry the
    fit (the upstream edge of the free surface, the waterline just ahead of a stern, the thin
    outermost ring), the points on both sides within ``radius`` are used.

    Parameters
    ----------
    free_surface : PanelMesh
        Panels in ``z = 0`` (collocation at the centroids).
    speed_m_s : float
        ``u0``; only its sign matters (the upstream side), not 0.
    radius : float
        Stencil radius in local spacings, >= 1.5.

    Returns
    -------
    (scipy.sparse.csr_matrix, scipy.sparse.csr_matrix)
        ``D_x`` (1/m) and ``D_xx`` (1/m^2), each (n, n).
    """
    if speed_m_s == 0.0:
        raise InputError("speed_m_s", "upwind operators need a non-zero speed")
    xy = free_surface.centroids[:, :2]
    count = xy.shape[0]
    k = min(UPWIND_CANDIDATES, count)
    distance, idx = cKDTree(xy).query(xy, k=k)
    idx = idx.reshape(count, k)
    # the local spacing: on a square grid of spacing h the eighth-nearest point is sqrt(2) h
    # away (a sliver's sqrt(area) would be far smaller than its neighbours' distance)
    size = distance.reshape(count, k)[:, min(8, k - 1)] / math.sqrt(2.0)
    rel = (xy[idx] - xy[:, None, :]) / size[:, None, None]
    r = np.hypot(rel[..., 0], rel[..., 1])
    upstream_side = rel[..., 0] * math.copysign(1.0, speed_m_s) >= -1e-6
    upwind = _stencil_fits(rel, r, radius, upstream_side, one_sided=True)
    central = _stencil_fits(rel, r, radius, np.ones_like(upstream_side), one_sided=False)
    inside = r <= radius * (1.0 + 1e-9)
    ahead = (inside & (rel[..., 0] > 0.25)).sum(axis=1)
    behind = (inside & (rel[..., 0] < -0.25)).sum(axis=1)
    lopsided = np.minimum(ahead, behind) < CENTRAL_BALANCE * np.maximum(ahead, behind)
    slope = np.where(lopsided[:, None], upwind[:, 1, :], central[:, 1, :])
    h = size[:, None]
    rows = np.repeat(np.arange(count), k)
    d_x = csr_matrix(((slope / h).ravel(), (rows, idx.ravel())),
                     shape=(count, count))
    d_xx = csr_matrix(((2.0 * upwind[:, 3, :] / (h * h)).ravel(), (rows, idx.ravel())),
                      shape=(count, count))
    d_x.eliminate_zeros()
    d_xx.eliminate_zeros()
    return d_x, d_xx


def upstream_edge(free_surface: PanelMesh, outer_m: np.ndarray, speed_m_s: float,
                  width: float = 1.5) -> np.ndarray:
    """Free-surface panels along the upstream edge of the domain, for Nakos's condition eq 43.

    Yuan, Incecik & Day 2014 eq 43 (after Nakos 1990): no scattered wave travels ahead of the
    ships, ``(i omega - u0 d/dx) phi = (i omega - u0 d/dx)^2 phi = 0`` at the upstream boundary.
    The panels it applies to are those within ``width`` panel sizes of the outer boundary where
    the boundary faces upstream (its outward normal within 70 degrees of ``sign(u0) e_x``).

    Returns
    -------
    ndarray of int
        Indices of the free-surface panels.
    """
    xy = free_surface.centroids[:, :2]
    a = np.asarray(outer_m, dtype=float)
    b = np.roll(a, -1, axis=0)
    edge = b - a
    length2 = np.maximum(np.einsum("kj,kj->k", edge, edge), 1e-300)
    t = np.clip(np.einsum("pkj,kj->pk", xy[:, None, :] - a[None], edge) / length2, 0.0, 1.0)
    nearest = a[None] + t[..., None] * edge[None]
    distance = np.hypot(*(xy[:, None, :] - nearest).transpose(2, 0, 1))
    closest = np.argmin(distance, axis=1)
    outward = np.stack([edge[:, 1], -edge[:, 0]], axis=1) / np.sqrt(length2)[:, None]
    facing = outward[closest, 0] * math.copysign(1.0, speed_m_s) > math.cos(math.radians(70))
    near = distance[np.arange(xy.shape[0]), closest] <= width * np.sqrt(free_surface.areas)
    return np.flatnonzero(near & facing)


def _stencil_fits(rel: np.ndarray, r: np.ndarray, radius: float, side: np.ndarray,
                  one_sided: bool) -> np.ndarray:
    """Quadratic-fit weights (n, 6, k) over the points on ``side`` within the radius, widened
    where they do not span the quadratic; one-sided stencils that still fail fall back to both
    sides."""
    count, k = r.shape
    coef = np.zeros((count, 6, k))
    good = np.zeros(count, dtype=bool)
    if one_sided:
        for widen in (1.0, 1.4, 1.8):
            todo = np.flatnonzero(~good)
            if todo.size == 0:
                break
            use = side[todo] & (r[todo] <= widen * float(radius) * (1.0 + 1e-9))
            fit, fine = _quadratic_fit(rel[todo], use, reduce=False)
            fine &= use.sum(axis=1) >= 8
            coef[todo[fine]] = fit[fine]
            good[todo[fine]] = True
    for widen in (1.0, 1.6, 2.5):
        if good.all():
            break
        todo = np.flatnonzero(~good)
        use = r[todo] <= widen * float(radius) * (1.0 + 1e-9)
        fit, fine = _quadratic_fit(rel[todo], use, reduce=widen == 2.5)
        coef[todo[fine]] = fit[fine]
        good[todo[fine]] = True
    return coef


def _quadratic_fit(rel: np.ndarray, use: np.ndarray, reduce: bool):
    """Weights of a weighted least-squares quadratic's coefficients, (n, 6, k).

    ``rel`` (n, k, 2): the stencil points relative to the point (the first: the point itself),
    in panel sizes; ``use`` (n, k): which points enter.  Returns the weights and which fits were
    well conditioned.  Where the points cannot carry the full quadratic (points on few lines,
    as along the outermost ring of the free surface), with ``reduce`` the ``y^2`` and then the
    ``x y`` terms are dropped (the points then lie nearly on lines, along which ``y^2`` hardly
    varies); a fit that stays ill-conditioned raises.
    """
    u, v = rel[..., 0], rel[..., 1]
    basis = np.stack([np.ones_like(u), u, v, u * u, u * v, v * v], axis=-1)
    weight = np.where(use, 1.0 / (1.0 + u * u + v * v), 0.0)
    weight[:, 0] = 10.0
    coef = np.zeros(basis.shape[:1] + (6,) + basis.shape[1:2])
    good = np.zeros(basis.shape[0], dtype=bool)
    for used in (6, 5, 4) if reduce else (6,):
        todo = np.flatnonzero(~good)
        b = basis[todo][..., :used]
        wb = b * weight[todo][..., None]
        normal = np.einsum("pki,pkj->pij", wb, b)
        fine = np.linalg.cond(normal) < FIT_CONDITION
        normal[~fine] += np.eye(used)
        coef[todo[fine], :used] = np.linalg.solve(normal[fine], wb[fine].transpose(0, 2, 1))
        good[todo[fine]] = True
        if good.all():
            break
    if reduce and not good.all():
        raise InputError("free_surface", "the free-surface grid is too irregular for the "
                         "difference operators")
    return coef, good


# ====================================================================== radiation condition
def doppler_condition(control_surface: PanelMesh, omega_e: float, speed_m_s: float,
                      depth_m: float | None, source_xy, gravity: float = GRAVITY_M_S2,
                      quiescent: str = "rest") -> np.ndarray:
    """Yuan, Incecik & Day 2014 eq 25-26 as ``d phi/dn = C phi`` on the control surface
    (``n`` into the fluid).

    At each control panel the ring wave of a source at ``source_xy`` advancing at ``u0``
    (:func:`~solver.panel.radiation.ring_wave`, eq 10-13) arrives with the wavenumber ``k_s``
    along the direction ``e_p`` at polar angle ``alpha - theta`` from +x (eq 12).  Where it
    arrives (``S_c1``), eq 25 lets it out: ``d phi/dp = i k_s phi``, i.e. ``d phi/dn_out = i
    k_s (e_p . n_out) phi``, which on a circle centred at the source is eq 25 itself (``e_p .
    n_out = cos theta``) and at ``u0 = 0`` the Sommerfeld condition eq 27; ``C = i k_s (e_p .
    n)``.  Where it does not (``S_c2``, ahead of the critical point for ``tau > 1/4``), eq 26
    says the fluid is at rest: ``quiescent="rest"`` imposes ``d phi/dn = 0`` there (``C =
    0``), a wall; ``"absorbing"`` the radial Sommerfeld condition of the encounter frequency's
    still-water wavenumber ``k_0`` instead, ``C = i k_0 (e_R . n)``, which is just as quiet
    where nothing arrives but reflects nothing either.  The wall can resonate with the
    truncated domain: on a Wigley hull at Fn 0.2, lambda/L = 1.5 (``tau = 0.58``), a control
    circle half a wavelength out gave a heave damping 30 % below what the absorbing form, a
    larger domain, finer panels or eq 27 gave (194 against 270-283 kg/s).

    Parameters
    ----------
    control_surface : PanelMesh
    omega_e : float
        Encounter frequency, rad/s.
    speed_m_s : float
        ``u0`` >= 0, m/s.
    depth_m : float or None
        Depth of the dispersion relation, m.
    source_xy : sequence of 2 floats
        Horizontal position of the ring wave's source (the bodies' centre), m.
    quiescent : {"rest", "absorbing"}
        The condition on ``S_c2`` (above).

    Returns
    -------
    ndarray of complex, shape (n_control,)
        The diagonal of ``C``, 1/m.
    """
    rel = control_surface.centroids[:, :2] - np.asarray(source_xy, dtype=float)[None, :]
    alpha = np.abs(np.arctan2(rel[:, 1], rel[:, 0]))
    ring = ring_wave(alpha, float(speed_m_s), float(omega_e), depth_m, gravity)
    side = np.where(rel[:, 1] >= 0.0, 1.0, -1.0)
    direction = alpha - ring.rotation
    e_p = np.stack([np.cos(direction), side * np.sin(direction)], axis=1)
    cosine = np.einsum("kj,kj->k", e_p, control_surface.normals[:, :2])
    if quiescent not in ("rest", "absorbing"):
        raise InputError("quiescent", f"must be 'rest' or 'absorbing' (got {quiescent!r})")
    if quiescent == "rest":
        return np.where(ring.reached, 1j * ring.wavenumber * cosine, 0.0)
    k0 = finite_depth_wavenumber(omega_e, depth_m, gravity)
    radial = np.stack([np.cos(alpha), side * np.sin(alpha)], axis=1)
    absorbing = 1j * k0 * np.einsum("kj,kj->k", radial, control_surface.normals[:, :2])
    return np.where(ring.reached, 1j * ring.wavenumber * cosine, absorbing)


def ring_wavelengths(omega_e: float, speed_m_s: float, depth_m: float | None,
                     gravity: float = GRAVITY_M_S2, n_angles: int = 181) -> tuple[float, float]:
    """Ring-wave lengths to mesh for, m: the shortest that carries energy, and the longest.

    Eq 10-13 at the polar angles ``alpha`` around a source.  For ``tau < 1/4`` the ring waves
    reach every point, shortest straight ahead (up to four times the zero-speed wavenumber as
    ``tau -> 1/4``; eq 18): the free surface is meshed for that.  For ``tau > 1/4`` they are
    shortest at the edge of the quiescent sector, where the ring-wave root meets the shorter
    branch (a caustic carrying little energy): the free surface is meshed for the shorter of
    the waves abeam (where they reach it) and astern.  The control surface is placed by the
    longest.  (Meshing the ``tau < 1/4`` case only for the waves abeam left the upstream waves
    with a handful of panels each, and the upwind scheme unstable: a heaving hemisphere at
    ``tau = 0.2`` gave a negative heave damping.)
    """
    if speed_m_s == 0.0:
        lam = 2.0 * math.pi / finite_depth_wavenumber(omega_e, depth_m, gravity)
        return lam, lam
    alpha = np.linspace(0.0, math.pi, 2 * (int(n_angles) // 2) + 1)
    ring = ring_wave(alpha, speed_m_s, omega_e, depth_m, gravity)
    if ring.reached.all():
        k_mesh = float(ring.wavenumber.max())
    else:
        side = np.array([alpha.size // 2, alpha.size - 1])
        k_mesh = float(ring.wavenumber[side][ring.reached[side]].max())
    return (2.0 * math.pi / k_mesh,
            2.0 * math.pi / float(ring.wavenumber[ring.reached].min()))
