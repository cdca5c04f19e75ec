"""Meshes of the free surface and of the control surface around one or two floating bodies.

The fluid domain of the Rankine source method (Yuan, Incecik & Day 2014 s. 4, Fig 8 and 11) is
bounded by the bodies' wetted surfaces, the free surface ``z = 0`` outside their waterlines,
truncated at a closed curve, the control surface -- vertical panels from that curve down to the
seabed ``z = -h`` -- and the seabed itself (represented by the image of Yuan, Incecik & Day 2014
eq 39, so not panelled).

Normal convention
-----------------
Every panel of every boundary of the fluid domain has its normal pointing *into the fluid*:
the :class:`~solver.panel.mesh.PanelMesh` convention of the bodies ("out of the body, into the
fluid") extended to the whole boundary.  On the free surface ``n = (0, 0, -1)`` (the fluid is
below); on the control surface ``n`` is horizontal and points inwards, towards the bodies.
With it, Green's identity reads the same on every boundary (:mod:`solver.panel.problems`) and
the solid angles of all the panels seen from any collocation point add up to ``2 pi``.

The free surface
----------------
Quadrilateral panels (some triangles) that tile the plane ``z = 0`` exactly between the
waterlines and the outer boundary: no gaps, no overlaps, no panel inside a waterplane.  Panel
edges need not match across the panels' sides (a constant-strength method does not need a
conforming mesh), which lets the mesh coarsen outwards by splitting rays.

- One body: a ring grid (O-grid) mapped from the waterline polygon outwards.  Rays leave the
  waterline's vertices along the polygon's outward vertex normals (fans of rays at corners
  turning by more than ``max_turn_deg``, so that a ship's bow or a box's corners are rounded
  off); rings lie at distances growing geometrically from the waterline panel size by
  ``growth`` per ring up to the largest panel size ``h = lambda_min / panels_per_wavelength``,
  and narrowing again, by the same ratio, to ``0.1 h`` at the outer boundary
  (:data:`OUTER_RING`), on which the last ring lies (a circle by default, or a rectangle, Yuan,
  Incecik & Day 2014 Fig 8/11).  Each ray keeps the same ring distances near the body; beyond half
  the shortest exit distance its distances are stretched to end on the boundary.  Where the chord
  between two rays exceeds ``1.5`` times the widest ring spacing so far a ray is inserted
  between them (starting from the chord's midpoint), so that the panels stay near square.
- Two bodies: the waterlines are joined by two "bridges", from the edges of the convex hull of
  both that go from one body to the other; where such an edge is tangent to a rounded
  waterline, its ends are moved into the gap until it leaves the hulls at 30 degrees or more
  (:data:`BRIDGE_ANGLE_DEG`), so that no cusp-shaped slivers remain between bridge and hull.
  The region enclosed between the bodies and the bridges (the gap) is a structured grid
  between the two facing sides of the waterlines, graded towards both hulls; the ring grid then
  starts from the outer loop (outer side of one waterline, bridge, outer side of the other,
  bridge), whose mild concavities at the bridges' ends the rays' smoothing absorbs.

The loop's edges are first cut so that none exceeds the largest panel size; every waterline
vertex is a vertex of the free-surface mesh, so that the free surface meets the hull along
its waterline edges exactly.

Mirror symmetry
---------------
Where the bodies and the domain are mirror images of themselves in a plane ``y = y_m``
(one body symmetric about its centreplane; two bodies side by side, each the mirror image of
the other, or one behind the other, each symmetric; a circle centred on the plane or a
rectangle whose sides stand equally far to either side of it: the mirror images of the
waterline vertices are waterline vertices within :data:`MIRROR_TOLERANCE`), the free
surface and the control surface are made mirror-symmetric too: the mirror image of every
panel is a panel of the mesh, with the same normal, to round-off (to the input's own asymmetry,
at most :data:`MIRROR_TOLERANCE`).  The grid is built as for any other bodies, but with every
discrete choice taken symmetrically -- the cuts of mirror-image waterline edges, the fans at
mirror-image corners, the bridges' ends, and the rays inserted between mirror-image pairs of
rays (where either of a pair needs a ray, both get one) -- and with the rays' angles, after the
smoothing of concave stretches (which works along the loop in one direction), replaced by the
mean of them and their mirror images; the gap's rows between two mirror-image bodies are
graded symmetrically.  A least-squares difference stencil chosen by distance
(:func:`solver.panel.forward.upwind_operators`) then sees the same neighbours, mirrored, on
either side, and with forward speed the coefficients of mirror-image bodies come out equal
(the sway, roll and yaw ones with the mirror's signs) to round-off, where a grid built one way
round the loop -- smoothed rays leaning one way at the concave ends of the bridges or of a
hull's waterline -- made them differ (two hemispheres side by side: heave added masses 9e-4
apart; a Series 60 hull: couplings of the modes even and odd in ``y`` up to 1.8e-3 of its largest
coefficient).  Fore and aft symmetry is not sought.  Should the symmetric construction fail
its final check, the mesh is built as for unsymmetric bodies
(:attr:`FreeSurfaceMesh.mirror_y_m` is then None); the meshes of unsymmetric configurations
are those built without the symmetry.

The control surface
-------------------
One column of vertical panels under each edge of the free surface's outer boundary, from
``z = 0`` to the seabed ``z = -h`` (with the seabed image, Yuan, Incecik & Day 2014 eq 39) -- for
deep water the solver uses a seabed deep enough not to matter (:mod:`solver.panel.problems`).  The
rows start at ``0.1 h`` (:data:`CONTROL_FIRST_ROW`, at most the outer edges' length) and grow by
``depth_growth`` downwards, where the waves decay.

Why small panels along the edge where the free surface meets the control surface: constant
panels make a local error of first order in the panel size next to a right-angled edge of the
boundary, and there it reflects the outgoing waves.  Measured on a hemisphere (``ka = 2``,
exact radiation condition, 15 panels per wavelength) the reflection made the surge added mass
swing by +-5 % as the control surface was moved by a quarter wavelength with panels of ``h``
along the edge, by about +-2 % with ``0.1 h``.

Where the outer boundary lies
-----------------------------
The circle is centred on the waterlines' bounding box (or ``center_m``) with radius ``r +
max(margin_wavelengths lambda_max, margin_lengths L)``, ``r`` the farthest waterline point from
the centre and ``L`` the waterlines' largest dimension; the rectangle's sides stand the same
margin (or ``rectangle_m``) off the waterlines' bounding box.  With the exact (eigenfunction)
radiation condition of :mod:`solver.panel.problems` the margin need not grow with the
wavelength (``margin_wavelengths = 0``: a circle of radius ``2a`` around a hemisphere of radius
``a``); the local Sommerfeld conditions need about a wavelength.

Raised sources
--------------
For the source formulation (Yuan, Incecik & Day 2014 s. 4) each free-surface source panel is raised
above its collocation point (the panel centroid on ``z = 0``) by ``dz = sqrt(area)``
(:meth:`FreeSurfaceMesh.raised_panels`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from matplotlib.path import Path
from scipy.spatial import ConvexHull, cKDTree

from solver.errors import InputError
from solver.panel.mesh import PanelMesh
from solver.validation import finite_number, finite_vector, positive

SPLIT_RATIO = 1.5
"""A ray is inserted where the chord between two rays exceeds this times the ring spacing."""
BRIDGE_ANGLE_DEG = 30.0
"""Smallest angle between a bridge joining two waterlines and the hulls it leaves, degrees."""
OUTER_RING = 0.1
"""Width of the last ring of free-surface panels, in largest free-surface panel sizes."""
CONTROL_FIRST_ROW = 0.1
"""Height of the control surface's top row of panels, in largest free-surface panel sizes."""
MIRROR_TOLERANCE = 1e-9
"""Bodies and domain count as mirror-symmetric about a plane ``y = const`` when the mirror
images of the waterline vertices match vertices (and the domain its mirror image) within this
times the waterlines' largest dimension."""
MIRROR_CHECK = 1e-6
"""A symmetric free surface is accepted when the mirror image of every panel centroid lies
within this times the largest panel size of a centroid (a grid of which some discrete choice
went differently on the two sides misses by a fraction of a panel)."""


class _NotSymmetric(Exception):
    """The symmetric construction could not keep the grid symmetric (internal)."""


# ====================================================================== options
@dataclass(frozen=True)
class FreeSurfaceOptions:
    """How to mesh the free surface and the control surface.

    Parameters
    ----------
    shape : {"circle", "rectangle"}
        Outer boundary of the free surface (the top of the control surface).
    panels_per_wavelength : float
        Panels per shortest wavelength to resolve (>= 4; 15 or more for accuracy): the largest
        free-surface panel is ``lambda_min / panels_per_wavelength``.
    growth : float
        Ratio of the sizes of neighbouring rings of panels (1 < growth <= 2).
    margin_wavelengths : float, optional
        Distance from the bodies to the control surface in longest wavelengths.  Default: 0
        here; the wave solver uses 1 with a local radiation condition (Sommerfeld), 0 with the
        exact eigenfunction condition, which lets the control surface stand close to the bodies.
    margin_lengths : float
        ... and at least this many times the bodies' largest waterline dimension.
    radius_m : float, optional
        Radius of the circle, m (overrides the margins).
    center_m : sequence of 2 floats, optional
        Centre of the circle, m; default the centre of the bodies' waterline bounding box.
    rectangle_m : sequence of 4 floats, optional
        Distances of the rectangle's sides from the waterlines' bounding box, m:
        ``(aft, forward, starboard, port)``, i.e. downstream (``-x``), upstream (``+x``),
        ``-y`` and ``+y`` (Yuan, Incecik & Day 2014 Fig 8 and 11); default all the margin.
    max_turn_deg : float
        Largest angle between neighbouring rays at a corner of the waterline, degrees.
    depth_growth : float
        Growth ratio of the control surface's rows downwards.
    band_ratio : float
        Longest to shortest wavelength of the frequencies solved on one mesh (> 1); the
        solver meshes one band of frequencies at a time.
    kelvin_panels : float
        With forward speed ``u0`` and ``tau > 1/4``: panels per transverse Kelvin wavelength
        ``2 pi u0^2 / g`` at least, but panels at most three times finer than the ring waves
        need (0: mesh for the ring and incident waves only, as Yuan, Incecik & Day's (2014) grids
        do).  With fewer than about 4 the upwind scheme treats the unresolved short waves
        differently on every grid: a heaving hemisphere at ``tau = 0.6`` changed its heave
        damping by 11 % when the control surface moved from one to two wavelengths out; with
        4 or 6 per Kelvin wavelength by 0.2 %.
    """

    shape: str = "circle"
    panels_per_wavelength: float = 15.0
    growth: float = 1.2
    margin_wavelengths: float | None = None
    margin_lengths: float = 0.5
    radius_m: float | None = None
    center_m: tuple | None = None
    rectangle_m: tuple | None = None
    max_turn_deg: float = 30.0
    depth_growth: float = 1.2
    band_ratio: float = 1.6
    kelvin_panels: float = 4.0

    def __post_init__(self):
        if self.shape not in ("circle", "rectangle"):
            raise InputError("free_surface.shape",
                             f"must be 'circle' or 'rectangle' (got {self.shape!r})")
        ppw = positive(self.panels_per_wavelength, "free_surface.panels_per_wavelength")
        if ppw < 4.0:
            raise InputError("free_surface.panels_per_wavelength",
                             f"must be at least 4 (got {ppw:g})")
        g = finite_number(self.growth, "free_surface.growth")
        if not 1.0 < g <= 2.0:
            raise InputError("free_surface.growth", f"must lie in (1, 2] (got {g:g})")
        gz = finite_number(self.depth_growth, "free_surface.depth_growth")
        if not 1.0 < gz <= 3.0:
            raise InputError("free_surface.depth_growth", f"must lie in (1, 3] (got {gz:g})")
        if self.margin_wavelengths is not None and \
                finite_number(self.margin_wavelengths, "free_surface.margin_wavelengths") < 0.0:
            raise InputError("free_surface.margin_wavelengths", "must not be negative")
        if finite_number(self.margin_lengths, "free_surface.margin_lengths") < 0.0:
            raise InputError("free_surface.margin_lengths", "must not be negative")
        if self.margin_lengths == 0.0 and not self.margin_wavelengths:
            raise InputError("free_surface.margin_lengths", "and margin_wavelengths cannot both "
                             "be zero: the control surface would touch the bodies")
        positive(self.radius_m, "free_surface.radius_m", optional=True)
        turn = positive(self.max_turn_deg, "free_surface.max_turn_deg")
        if turn > 90.0:
            raise InputError("free_surface.max_turn_deg", f"must be at most 90 (got {turn:g})")
        if finite_number(self.kelvin_panels, "free_surface.kelvin_panels") < 0.0:
            raise InputError("free_surface.kelvin_panels", "must not be negative")
        ratio = finite_number(self.band_ratio, "free_surface.band_ratio")
        if ratio <= 1.0:
            raise InputError("free_surface.band_ratio", f"must exceed 1 (got {ratio:g})")
        if self.center_m is not None:
            _xy(self.center_m, "free_surface.center_m")
        if self.rectangle_m is not None:
            try:
                sides = np.array(self.rectangle_m, dtype=float).reshape(4)
            except (TypeError, ValueError) as exc:
                raise InputError("free_surface.rectangle_m", "must be four distances, m") \
                    from exc
            if not np.isfinite(sides).all() or (sides <= 0.0).any():
                raise InputError("free_surface.rectangle_m", "must be four positive distances")


# ====================================================================== the mesh
@dataclass(frozen=True, eq=False)
class FreeSurfaceMesh:
    """The free surface and control surface of a truncated fluid domain.

    Attributes
    ----------
    free_surface : PanelMesh
        Panels in ``z = 0``, normals ``(0, 0, -1)`` (into the fluid); collocation points at
        their centroids.
    control_surface : PanelMesh
        Vertical panels from ``z = 0`` to ``z = bottom_m``, normals horizontal, into the fluid.
    center_m : ndarray, shape (2,)
        Centre of the domain (of the circle; of the rectangle), m.
    shape : str
        ``"circle"`` or ``"rectangle"``.
    extent_m : tuple of float
        ``(radius,)`` of the circle or ``(x_min, x_max, y_min, y_max)`` of the rectangle, m.
    panel_size_m : float
        Largest free-surface panel size, m.
    bottom_m : float
        ``z`` of the control surface's lower edge (``-h``), m.
    waterlines : tuple of ndarray
        Each body's waterline polygon, (n, 2), counter-clockwise seen from above, m.
    outer_m : ndarray, shape (nc, 2)
        The free surface's outer boundary (the top of the control surface), counter-clockwise.
    levels_m : ndarray, shape (nr + 1,)
        ``z`` of the control surface's rows' edges, from 0 down to ``bottom_m``.  Control panel
        ``p`` lies under the outer edge ``p // nr`` (from ``outer_m[p // nr]`` to the next
        point) in row ``p % nr``.
    mirror_y_m : float or None
        ``y`` of the plane about which the free surface and the control surface are
        mirror-symmetric (module notes), m; None where the bodies or the domain are not.
    """

    free_surface: PanelMesh
    control_surface: PanelMesh
    center_m: np.ndarray
    shape: str
    extent_m: tuple
    panel_size_m: float
    bottom_m: float
    waterlines: tuple
    outer_m: np.ndarray
    levels_m: np.ndarray
    mirror_y_m: float | None = None

    @property
    def n_panels(self) -> int:
        return self.free_surface.n_panels + self.control_surface.n_panels

    def raised_panels(self) -> PanelMesh:
        """Free-surface source panels raised by ``sqrt(area)`` above ``z = 0``
        (Yuan, Incecik & Day 2014 s. 4)."""
        corners = np.array(self.free_surface.corners)
        corners[..., 2] += np.sqrt(self.free_surface.areas)[:, None]
        faces = np.arange(corners.shape[0] * 4).reshape(-1, 4)
        # keep a triangle's repeated corner repeated
        repeat = self.free_surface.faces[:, 3] == self.free_surface.faces[:, 2]
        faces[repeat, 3] = faces[repeat, 2]
        return PanelMesh(corners.reshape(-1, 3), faces, "raised free surface")

    def control_radius(self) -> np.ndarray:
        """Horizontal distance of each control-surface centroid from :attr:`center_m`, m."""
        return np.hypot(*(self.control_surface.centroids[:, :2] - self.center_m).T)

    def contains(self, points) -> np.ndarray:
        """Which points (k, 2 or 3) lie on the free surface of this domain (bool, (k,))."""
        xy = np.asarray(points, dtype=float)[:, :2]
        return free_surface_panel_of(self.free_surface, xy) >= 0


def free_surface_panel_of(free_surface: PanelMesh, xy: np.ndarray) -> np.ndarray:
    """Index of the free-surface panel containing each point ``(x, y)`` (``-1``: none).

    A point on an edge shared by two panels goes to one of them.
    """
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    out = np.full(xy.shape[0], -1, dtype=np.int64)
    if xy.shape[0] == 0:
        return out
    corners = free_surface.planar_corners[..., :2]
    lo = corners.min(axis=1)
    hi = corners.max(axis=1)
    scale = 1e-9 * max(free_surface.extent, 1e-300)
    # candidate panels by bounding boxes, in blocks of points to bound the memory
    block = max(1, (1 << 22) // max(free_surface.n_panels, 1))
    for start in range(0, xy.shape[0], block):
        p = xy[start:start + block]
        inside_box = ((p[:, None, :] >= lo[None] - scale) & (p[:, None, :] <= hi[None] + scale)
                      ).all(axis=2)
        ii, jj = np.nonzero(inside_box)
        if ii.size == 0:
            continue
        c = corners[jj]                                   # (q, 4, 2)
        edge = np.roll(c, -1, axis=1) - c
        rel = p[ii][:, None, :] - c
        # panels run clockwise seen from above (normal -z): inside = right of every edge
        cross = edge[..., 0] * rel[..., 1] - edge[..., 1] * rel[..., 0]
        length = np.hypot(edge[..., 0], edge[..., 1])
        inside = ((cross <= scale * np.maximum(length, 1e-300)) | (length == 0.0)).all(axis=1)
        hit_i, hit_j = ii[inside], jj[inside]
        out_block = out[start:start + block]
        out_block[hit_i[::-1]] = hit_j[::-1]  # first hit wins
    return out


# ====================================================================== entry point
def free_surface_mesh(bodies: PanelMesh, wavelength_min_m: float, wavelength_max_m: float,
                      depth_m: float, options: FreeSurfaceOptions | None = None
                      ) -> FreeSurfaceMesh:
    """Mesh the free surface and the control surface around one or two floating bodies.

    Parameters
    ----------
    bodies : PanelMesh
        The wetted surfaces, one or two bodies (:meth:`PanelMesh.merged`), each open along a
        single waterline loop in ``z = 0``.
    wavelength_min_m, wavelength_max_m : float
        Shortest wavelength to resolve (sets the largest panel) and longest one (sets the
        distance to the control surface), m.
    depth_m : float
        Depth of the control surface's lower edge (the seabed), m.
    options : FreeSurfaceOptions, optional

    Returns
    -------
    FreeSurfaceMesh
        Mirror-symmetric about a plane ``y = y_m`` (:attr:`FreeSurfaceMesh.mirror_y_m`) where
        the waterlines and the domain are (module notes).

    Raises
    ------
    InputError
        ``bodies`` without a single closed waterline per body, overlapping bodies, or more
        than two; ``free_surface.*`` for a domain that does not contain the bodies.
    """
    opts = FreeSurfaceOptions() if options is None else options
    if not isinstance(opts, FreeSurfaceOptions):
        raise InputError("free_surface", "must be a FreeSurfaceOptions")
    if not isinstance(bodies, PanelMesh):
        raise InputError("bodies", "must be a PanelMesh")
    lam_min = positive(wavelength_min_m, "wavelength_min_m")
    lam_max = positive(wavelength_max_m, "wavelength_max_m")
    if lam_max < lam_min:
        raise InputError("wavelength_max_m", "must not be shorter than wavelength_min_m")
    depth = positive(depth_m, "depth_m")
    if bodies.n_bodies > 2:
        raise InputError("bodies", f"one or two bodies can be meshed (got {bodies.n_bodies})")
    loops = tuple(waterline(bodies, b, seabed_m=-depth) for b in range(bodies.n_bodies))
    h_max = lam_min / opts.panels_per_wavelength

    everything = np.concatenate(loops)
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    size = float(np.max(hi - lo))
    margin = max((opts.margin_wavelengths or 0.0) * lam_max, opts.margin_lengths * size)
    if opts.shape == "circle":
        center = 0.5 * (lo + hi) if opts.center_m is None else _xy(opts.center_m,
                                                                   "free_surface.center_m")
        reach = float(np.hypot(*(everything - center).T).max())
        radius = reach + margin if opts.radius_m is None else float(opts.radius_m)
        if radius <= reach * (1.0 + 1e-9):
            raise InputError("free_surface.radius_m", f"the circle (radius {radius:g} m) must "
                             f"contain the waterlines (reaching {reach:g} m from its centre)")
        exit_distance = _circle_exit(center, radius)
        extent = (radius,)
    else:
        sides = np.full(4, margin) if opts.rectangle_m is None else \
            np.array(opts.rectangle_m, dtype=float).reshape(4)
        box = (lo[0] - sides[0], hi[0] + sides[1], lo[1] - sides[2], hi[1] + sides[3])
        center = np.array([0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3])])
        exit_distance = _rectangle_exit(box)
        extent = box

    for b, loop in enumerate(loops):
        for c, other in enumerate(loops):
            if c != b and Path(other).contains_points(loop[:1])[0]:
                raise InputError("bodies", f"the waterlines of bodies {c} and {b} overlap")
    tol = MIRROR_TOLERANCE * size
    y_m = _mirror_plane(loops, tol)
    if y_m is not None and abs(float(center[1]) - y_m) > tol:   # the circle's or the box's
        y_m = None
    built = None
    if y_m is not None:
        try:
            built = _free_surface_grid(loops, h_max, opts, exit_distance, (y_m, tol))
        except (_NotSymmetric, InputError):
            built = None                # built as for unsymmetric bodies below
    if built is None:
        y_m = None
        built = _free_surface_grid(loops, h_max, opts, exit_distance, None)
    free, outer = built
    first_row = min(CONTROL_FIRST_ROW * h_max, float(np.median(np.hypot(
        *np.diff(np.concatenate([outer, outer[:1]]), axis=0).T))))
    control, levels = _control_surface(outer, depth, first_row, opts.depth_growth)
    return FreeSurfaceMesh(free, control, np.asarray(center, dtype=float), opts.shape,
                           tuple(float(v) for v in extent), float(h_max), -depth, loops,
                           outer, levels, None if y_m is None else float(y_m))


def _free_surface_grid(loops, h_max: float, opts: FreeSurfaceOptions, exit_distance, mirror
                       ) -> tuple[PanelMesh, np.ndarray]:
    """The free-surface panels around the waterlines and the outer boundary (CCW).

    With ``mirror = (y_m, tol)`` every discrete choice of the grid is taken symmetrically about
    the plane ``y = y_m`` (module notes); raises :class:`_NotSymmetric` where the result is not
    mirror-symmetric after all.
    """
    if mirror is None:
        loops_cut = [_subdivide(loop, h_max) for loop in loops]
    else:
        y_m, tol = mirror
        loops_cut = _subdivide_mirrored(loops, h_max, _mirror_maps(loops, y_m, tol))
    if len(loops) == 1:
        outer_loop, patches = loops_cut[0], []
    else:
        pairing = None
        if mirror is not None:
            maps = _mirror_maps(loops_cut, y_m, tol)
            if maps is None:
                raise _NotSymmetric
            pairing = ("swap", maps[0][1]) if maps[0][0] == 1 else \
                ("self", maps[0][1], maps[1][1])
        outer_loop, gap = _join_two(loops_cut[0], loops_cut[1], h_max, opts.growth, pairing)
        patches = [gap]
    reflection = None
    if mirror is not None:
        reflection = _reflection(_mirror_map(outer_loop, outer_loop, y_m, tol))
        if reflection is None:
            raise _NotSymmetric
    rings, outer = _ring_grid(outer_loop, h_max, opts.growth, math.radians(opts.max_turn_deg),
                              exit_distance, reflection)
    quads = np.concatenate(patches + [rings]) if patches else rings
    free = _planar_mesh(quads, "free surface")
    _check_tiling(free, outer, loops)
    if mirror is not None:
        check = MIRROR_CHECK * h_max
        index = _mirror_map(free.centroids[:, :2], free.centroids[:, :2], y_m, check)
        if index is None or _mirror_map(outer, outer, y_m, check) is None or \
                np.abs(free.areas[index] - free.areas).max() > check * h_max:
            raise _NotSymmetric
    return free, outer


def waterline(bodies: PanelMesh, index: int = 0, seabed_m: float | None = None) -> np.ndarray:
    """The waterline polygon of one body: its open edges in ``z = 0`` joined into one loop.

    Parameters
    ----------
    bodies : PanelMesh
    index : int
        The body.
    seabed_m : float, optional
        ``z`` of the seabed, where a body standing on it may be open too (closed by the
        seabed's image).

    Returns
    -------
    ndarray, shape (n, 2)
        Vertices ``(x, y)``, m, counter-clockwise seen from above (the body inside).

    Raises
    ------
    InputError
        ``bodies`` when the body is not open along exactly one loop lying in ``z = 0``.
    """
    body = bodies.body(index) if bodies.n_bodies > 1 else bodies
    name = bodies.body_names[index]
    edges = body.open_edges
    z = body.vertices[edges, 2]
    tol = 1e-6 * body.extent
    on_surface = (np.abs(z) <= tol).all(axis=1)
    on_seabed = np.zeros_like(on_surface) if seabed_m is None else \
        (np.abs(z - seabed_m) <= tol).all(axis=1)
    stray = np.flatnonzero(~on_surface & ~on_seabed)
    if stray.size:
        raise InputError("bodies", f"body {name!r} is open away from z = 0 (an open edge at "
                         f"z = {z[stray[0]].min():g} m)")
    edges = edges[on_surface]
    if edges.shape[0] < 3:
        raise InputError("bodies", f"body {name!r} has no waterline (no open edges in z = 0): "
                         "the free-surface problems need surface-piercing bodies")
    successor = np.full(body.n_vertices, -1, dtype=np.int64)
    if np.unique(edges[:, 0]).size != edges.shape[0]:
        raise InputError("bodies", f"the waterline of body {name!r} is not a simple loop")
    successor[edges[:, 0]] = edges[:, 1]
    order = [int(edges[0, 0])]
    for _ in range(edges.shape[0]):
        nxt = int(successor[order[-1]])
        if nxt < 0:
            raise InputError("bodies", f"the waterline of body {name!r} is not closed")
        if nxt == order[0]:
            break
        order.append(nxt)
    if len(order) != edges.shape[0]:
        raise InputError("bodies", f"body {name!r} has {edges.shape[0]} waterline edges in "
                         "more than one loop: one waterline per body is needed")
    loop = body.vertices[order, :2].astype(float)
    if _signed_area(loop) < 0.0:
        loop = loop[::-1]
    return np.ascontiguousarray(loop)


# ====================================================================== geometry helpers
def _xy(value, name):
    return finite_vector(value, name, size=2)


def _signed_area(loop: np.ndarray) -> float:
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _subdivide(loop: np.ndarray, h_max: float, parts: np.ndarray | None = None) -> np.ndarray:
    """Cut the closed polygon's edges into equal parts no longer than ``h_max``.

    ``parts`` (n,), optional: the number of parts of each edge (default the fewest).
    """
    edge = np.roll(loop, -1, axis=0) - loop
    if parts is None:
        parts = _edge_parts(loop, h_max)
    start = np.repeat(np.arange(loop.shape[0]), parts)
    offset = np.arange(parts.sum()) - np.repeat(np.cumsum(parts) - parts, parts)
    f = (offset / np.repeat(parts, parts))[:, None]
    return loop[start] + f * edge[start]


def _edge_parts(loop: np.ndarray, h_max: float) -> np.ndarray:
    """Fewest equal parts of each edge of the closed polygon no longer than ``h_max`` (n,)."""
    edge = np.roll(loop, -1, axis=0) - loop
    return np.maximum(1, np.ceil(np.hypot(*edge.T) / h_max - 1e-9).astype(int))


# ====================================================================== mirror symmetry
def _mirror_map(points: np.ndarray, targets: np.ndarray, y_m: float, tol: float
                ) -> np.ndarray | None:
    """Index among ``targets`` (k, 2) of the mirror image in ``y = y_m`` of each point (n, 2).

    None unless every image lies within ``tol`` of a target and no two images share one
    (with as many targets as points: a one-to-one map).
    """
    if points.shape[0] != targets.shape[0]:
        return None
    image = np.array(points, dtype=float)
    image[:, 1] = 2.0 * y_m - image[:, 1]
    distance, index = cKDTree(targets).query(image)
    if (distance > tol).any() or np.unique(index).size != index.size:
        return None
    return index


def _reflection(index: np.ndarray | None) -> int | None:
    """``c`` where ``index[i] = (c - i) mod n`` (a mirror map of a closed loop: the mirror
    reverses the loop's direction), else None."""
    if index is None:
        return None
    n = index.size
    c = int(index[0])
    return c if np.array_equal(index, (c - np.arange(n)) % n) else None


def _mirror_maps(loops, y_m: float, tol: float) -> list | None:
    """How the mirror in ``y = y_m`` maps the waterline loops onto each other.

    Returns, for each loop, ``(partner, index)``: the loop its mirror image is (itself, or the
    other of two) and the partner's vertex at the image of each of its vertices, with
    ``index[i] = (c - i) mod n``; None when the loops are not mirror images.
    """
    maps = []
    for loop in loops:
        for partner, other in enumerate(loops):
            index = _mirror_map(loop, other, y_m, tol)
            if _reflection(index) is not None:
                maps.append((partner, index))
                break
        else:
            return None
    if any(maps[p][0] != b for b, (p, _) in enumerate(maps)):
        return None
    return maps


def _mirror_plane(loops, tol: float) -> float | None:
    """``y_m`` of the plane ``y = y_m`` in which the waterlines are their own mirror image
    (each loop, or the two swapped) within ``tol``, m; None if there is none.

    The plane halves the waterlines' extent in ``y``, the only plane that can map them onto
    themselves.
    """
    everything = np.concatenate(loops)
    y_m = 0.5 * (float(everything[:, 1].min()) + float(everything[:, 1].max()))
    return y_m if _mirror_maps(loops, y_m, tol) is not None else None


def _subdivide_mirrored(loops, h_max: float, maps) -> list[np.ndarray]:
    """The loops' edges cut as :func:`_subdivide` does, mirror-image edges into as many parts
    (the larger of the two counts)."""
    if maps is None:
        raise _NotSymmetric
    parts = [_edge_parts(loop, h_max) for loop in loops]
    out = []
    for b, loop in enumerate(loops):
        partner, index = maps[b]
        # the edge from vertex e to e + 1 is the image of the partner's edge from index[e + 1]
        # to index[e] = index[e + 1] + 1
        image = parts[partner][index[(np.arange(loop.shape[0]) + 1) % loop.shape[0]]]
        out.append(_subdivide(loop, h_max, np.maximum(parts[b], image)))
    return out


def _mirrored_mean_angles(alpha: np.ndarray, mirror: np.ndarray) -> np.ndarray:
    """Ray angles (m,) averaged with the images of their mirror rays ``mirror`` (m,).

    The mirror in a plane ``y = const`` turns the direction at angle ``a`` into the one at
    ``-a``; ``2 pi`` multiples keep each angle on its own branch.  The mean of two
    non-decreasing sequences of angles (the image of one is one) is non-decreasing.
    """
    image = -alpha[mirror]
    image += 2.0 * math.pi * np.round((alpha - image) / (2.0 * math.pi))
    return 0.5 * (alpha + image)


def _mirror_intervals(u: np.ndarray, c: float, m: int) -> np.ndarray:
    """For each interval between neighbouring rays (a, a + 1) of the ring grid, the interval
    that is its mirror image (rays ``u`` (k,) ascending in [0, m), the mirror ``u -> c - u``).

    The ray parameters are integers and midpoints of neighbours (binary fractions), so that
    their images are found exactly.
    """
    target = np.mod(c - u, m)
    index = np.searchsorted(u, target)
    if (index >= u.size).any() or not np.array_equal(u[index], target):
        raise _NotSymmetric
    return np.roll(index, -1)


def _circle_exit(center, radius):
    def exit_distance(start, direction):
        rel = start - center
        b = np.einsum("kj,kj->k", rel, direction)
        c = np.einsum("kj,kj->k", rel, rel) - radius * radius
        return -b + np.sqrt(np.maximum(b * b - c, 0.0))
    return exit_distance


def _rectangle_exit(box):
    x0, x1, y0, y1 = box

    def exit_distance(start, direction):
        t = np.full(start.shape[0], np.inf)
        for axis, (lo, hi) in enumerate(((x0, x1), (y0, y1))):
            d = direction[:, axis]
            with np.errstate(divide="ignore", invalid="ignore"):
                far = np.where(d > 0.0, (hi - start[:, axis]) / d,
                               np.where(d < 0.0, (lo - start[:, axis]) / d, np.inf))
            t = np.minimum(t, far)
        return t
    return exit_distance


def _graded(length: float, h_start: float, h_end: float, growth: float, h_max: float
            ) -> np.ndarray:
    """Fractions ``0 = s_0 < ... < s_n = 1`` of a segment, graded from both ends.

    Steps start at ``h_start`` (at 0) and ``h_end`` (at 1), grow by ``growth`` towards the
    middle, and never exceed ``h_max``.
    """
    if length <= 0.0:
        return np.array([0.0, 1.0])
    h_start, h_end = min(h_start, h_max, length), min(h_end, h_max, length)
    s = np.linspace(0.0, 1.0, 4001) * length
    size = np.minimum.reduce([h_start + (growth - 1.0) * s, h_end + (growth - 1.0) * (length - s),
                              np.full_like(s, h_max)])
    # number of cells = int ds / size, cut at equal increments of that integral
    density = 1.0 / size
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1])
                                                  * np.diff(s))])
    n = max(1, int(round(cumulative[-1])))
    return np.interp(np.linspace(0.0, cumulative[-1], n + 1), cumulative, s) / length


# ====================================================================== ring grid
def _ring_grid(loop: np.ndarray, h_max: float, growth: float, max_turn: float, exit_distance,
               reflection: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """O-grid from the closed CCW polygon ``loop`` out to the boundary given by ``exit_distance``.

    With ``reflection = c`` the loop and the boundary are mirror-symmetric in a plane ``y =
    const``, vertex ``i`` the image of vertex ``(c - i) mod n``: the fans at mirror-image
    corners get as many rays, the rays' angles are averaged with their images' and a ray is
    inserted between two rays wherever one is inserted between their images, so that the grid
    is mirror-symmetric (raises :class:`_NotSymmetric` where that cannot be kept).

    Returns the panels (k, 4, 2), corners clockwise seen from above (normal ``-z``), and the
    outer boundary polygon (m, 2), counter-clockwise.
    """
    n = loop.shape[0]
    edge = np.roll(loop, -1, axis=0) - loop
    length = np.hypot(*edge.T)
    theta = np.unwrap(np.arctan2(-edge[:, 0], edge[:, 1]))  # outward normal of edge j
    before = np.concatenate([[theta[-1] - 2.0 * math.pi], theta[:-1]])  # edge j-1
    turn = theta - before
    turn = (turn + math.pi) % (2.0 * math.pi) - math.pi
    fans = np.where(turn > 0.0, np.maximum(1, np.ceil(turn / max_turn - 1e-9)), 1).astype(int)
    if reflection is not None:
        image_vertex = (reflection - np.arange(n)) % n
        fans = np.maximum(fans, fans[image_vertex])
    vertex = np.repeat(np.arange(n), fans)
    within = np.arange(fans.sum()) - np.repeat(np.cumsum(fans) - fans, fans)
    alpha = before[vertex] + turn[vertex] * (within + 0.5) / fans[vertex]
    start = loop[vertex]
    alpha = _monotone_angles(alpha)
    m = alpha.size
    if reflection is not None:
        # the image of ray `within` of vertex i is ray `fans - 1 - within` of its image vertex
        # (the mirror reverses the loop): ray r's image is ray (c_ray - r) mod m
        image_ray = (np.cumsum(fans) - fans)[image_vertex[vertex]] + fans[vertex] - 1 - within
        c_ray = int(image_ray[0])
        if not np.array_equal(image_ray, (c_ray - np.arange(m)) % m):
            raise _NotSymmetric
        # the smoothing of concave stretches works round the loop in one direction
        alpha = _mirrored_mean_angles(alpha, image_ray)
    # rays as functions of a continuous index u in [0, m): start and angle interpolated
    alpha_closed = np.concatenate([alpha, [alpha[0] + 2.0 * math.pi]])
    start_closed = np.concatenate([start, start[:1]])

    def ray(u):
        u = np.asarray(u, dtype=float)
        i = np.floor(u).astype(int) % m
        f = (u - np.floor(u))[:, None]
        s = (1.0 - f) * start_closed[i] + f * start_closed[i + 1]
        a = (1.0 - f[:, 0]) * alpha_closed[i] + f[:, 0] * alpha_closed[i + 1]
        return s, np.stack([np.cos(a), np.sin(a)], axis=1)

    s0, e0 = ray(np.arange(m, dtype=float))
    t0 = exit_distance(s0, e0)
    if not np.isfinite(t0).all() or (t0 <= 0.0).any():
        raise InputError("free_surface", "the outer boundary must enclose the waterlines")
    t_min, t_max = float(t0.min()), float(t0.max())
    r0 = float(min(np.median(length), h_max))
    d = t_max * _graded(t_max, r0, OUTER_RING * h_max, growth, h_max)
    d0 = 0.5 * t_min

    def distances(t, k):
        """Distance of ring k along rays whose exit distance is t (t_max - d0 >= t_max / 2)."""
        if d[k] <= d0:
            return np.full_like(t, d[k])
        return d0 + (d[k] - d0) * (t - d0) / (t_max - d0)

    u = np.arange(m, dtype=float)
    su, eu, tu = s0, e0, t0
    inner = su.copy()
    widest = None
    panels = []
    for k in range(d.size - 1):
        outer = su + distances(tu, k + 1)[:, None] * eu
        step = distances(tu, k + 1) - distances(tu, k)
        chord = np.hypot(*(np.roll(outer, -1, axis=0) - outer).T)
        mean_step = 0.5 * (step + np.roll(step, -1))
        # compare with the largest ring spacing so far: rings that narrow again towards the
        # outer boundary do not split rays
        widest = mean_step if widest is None else np.maximum(widest, mean_step)
        split = chord > SPLIT_RATIO * widest
        if reflection is not None:
            split |= split[_mirror_intervals(u, c_ray, m)]
        split = np.flatnonzero(split)
        if split.size:
            u_next = np.roll(u, -1)
            u_next[-1] += m
            u_new = 0.5 * (u[split] + u_next[split])
            s_new, e_new = ray(u_new)
            t_new = exit_distance(s_new, e_new)
            inner_new = 0.5 * (inner[split] + np.roll(inner, -1, axis=0)[split])
            outer_new = s_new + distances(t_new, k + 1)[:, None] * e_new
            order = np.insert(np.arange(u.size), split + 1, -1 - np.arange(split.size))

            def merged(old, new, order=order):
                out = np.empty((order.size,) + old.shape[1:])
                out[order >= 0] = old
                out[order < 0] = new
                return out
            widest = merged(widest, widest[split])
            u = merged(u, u_new % m)
            su, eu, tu = merged(su, s_new), merged(eu, e_new), merged(tu, t_new)
            inner, outer = merged(inner, inner_new), merged(outer, outer_new)
        # cells (inner_a, inner_b, outer_b, outer_a): clockwise seen from above
        panels.append(np.stack([inner, np.roll(inner, -1, axis=0), np.roll(outer, -1, axis=0),
                                outer], axis=1))
        inner = outer
    return np.concatenate(panels), inner


def _monotone_angles(alpha: np.ndarray) -> np.ndarray:
    """Ray angles made non-decreasing around the loop (concave stretches of a waterline).

    Smooths the angles (with their mean trend removed) near any ray that turns back against
    its predecessor until none does, so that rays never cross; parallel rays (a straight side)
    are kept.
    """
    m = alpha.size
    trend = 2.0 * math.pi * np.arange(m) / m
    beta = alpha - trend
    tol = 1e-9
    for _ in range(5000):
        angles = beta + trend
        steps = np.diff(np.concatenate([angles, [angles[0] + 2.0 * math.pi]]))
        if steps.min() >= -tol:
            return np.maximum.accumulate(angles)
        bad = steps < -tol
        near = bad.copy()
        for shift in (1, 2, 3):
            near |= np.roll(bad, shift) | np.roll(bad, -shift)
        smooth = 0.25 * (np.roll(beta, 1) + 2.0 * beta + np.roll(beta, -1))  # beta is periodic
        beta = np.where(near, smooth, beta)
    raise InputError("bodies", "a waterline is too concave to be meshed by a ring grid")


# ====================================================================== two bodies
def _join_two(loop_a: np.ndarray, loop_b: np.ndarray, h_max: float, growth: float,
              mirror: tuple | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Outer loop around two waterlines joined by two bridges, and the gap grid between them.

    The bridges are the two edges of the convex hull of both waterlines that join them (moved
    inwards along any waterline edge lying on the hull edge).  Returns the outer loop (CCW)
    and the gap's panels (k, 4, 2), normal ``-z``.

    ``mirror``, for waterlines mirror-symmetric in a plane ``y = const``: ``("swap", index)``
    where loop B is loop A's image (``index``: B's vertex at the image of each of A's), or
    ``("self", index_a, index_b)`` where each loop is its own; the bridges' ends are then
    taken as images of each other (a bridge between mirror-image bodies is its own image, one
    between self-symmetric bodies the other's), and the gap's rows between mirror-image
    bodies are graded symmetrically.
    """
    points = np.concatenate([loop_a, loop_b])
    label = np.repeat([0, 1], [loop_a.shape[0], loop_b.shape[0]])
    index = np.concatenate([np.arange(loop_a.shape[0]), np.arange(loop_b.shape[0])])
    hull = ConvexHull(points).vertices  # counter-clockwise
    lab = label[hull]
    change = np.flatnonzero(lab != np.roll(lab, -1))
    if change.size != 2:
        raise InputError("bodies", "the two waterlines must lie side by side (each on one "
                         "side of the other): their convex hull alternates between them "
                         f"{change.size} times")
    bridges = []
    for c in change:
        p, q = hull[c], hull[(c + 1) % hull.size]
        bridges.append([(label[p], index[p]), (label[q], index[q])])
    # bridge 1 goes from body s to body t, bridge 2 back; put body A (label 0) first
    if bridges[0][0][0] != 0:
        bridges = bridges[::-1]
    (_, ax), (_, by) = bridges[0]
    (_, bz), (_, aw) = bridges[1]
    na, nb = loop_a.shape[0], loop_b.shape[0]
    # slide the bridge ends inwards along waterline edges collinear with the bridge
    ax, by = _slide(loop_a, ax, +1, loop_b, by, -1)
    bz, aw = _slide(loop_b, bz, +1, loop_a, aw, -1)
    # a bridge tangent to rounded waterlines leaves cusps between it and the hulls: move its
    # ends into the gap until the hulls leave it at a proper angle
    ax, by, aw, bz = _open_corners(loop_a, ax, aw, loop_b, by, bz)
    if mirror is not None and mirror[0] == "swap":
        by, bz = int(mirror[1][ax]), int(mirror[1][aw])
    elif mirror is not None:
        aw, bz = int(mirror[1][ax]), int(mirror[2][by])
    inner_a = loop_a[_cyclic(ax, aw, na)]          # A counter-clockwise from ax to aw
    inner_b = loop_b[_cyclic(bz, by, nb)][::-1]    # B clockwise from by to bz
    outer_a = loop_a[_cyclic(aw, ax, na)]
    outer_b = loop_b[_cyclic(by, bz, nb)]
    edge_a = np.hypot(*np.diff(inner_a, axis=0).T)
    edge_b = np.hypot(*np.diff(inner_b, axis=0).T)
    if inner_a.shape[0] < 2 or inner_b.shape[0] < 2:
        raise InputError("bodies", "the two waterlines must face each other along a side")
    # rows across the gap: graded from both hulls, the same fractions in every column
    columns_bottom, columns_top = _pair_columns(inner_a, inner_b)
    width = float(np.hypot(*(columns_top - columns_bottom).T).max())
    h_a, h_b = float(np.median(edge_a)), float(np.median(edge_b))
    v = _graded(width, h_a, h_b, growth, h_max)
    if mirror is not None and mirror[0] == "swap":   # row v is the image of row 1 - v
        v = 0.5 * (v + 1.0 - v[::-1])
    cells = []
    for r in range(v.size - 1):
        lo = (1.0 - v[r]) * columns_bottom + v[r] * columns_top
        hi = (1.0 - v[r + 1]) * columns_bottom + v[r + 1] * columns_top
        cells.append(np.stack([lo[:-1], lo[1:], hi[1:], hi[:-1]], axis=1))
    gap = np.concatenate(cells)
    area = _quad_signed_areas(gap)
    if (area > 0).sum() > (area < 0).sum():
        gap = gap[:, ::-1]
    bridge_1 = (1.0 - v[1:-1, None]) * loop_a[ax] + v[1:-1, None] * loop_b[by]
    bridge_2 = (1.0 - v[1:-1, None]) * loop_a[aw] + v[1:-1, None] * loop_b[bz]
    outer = np.concatenate([outer_a, bridge_1, outer_b, bridge_2[::-1]])
    return outer, gap


def _cyclic(i: int, j: int, n: int) -> np.ndarray:
    """Indices i, i+1, ..., j (mod n), inclusive."""
    return (i + np.arange((j - i) % n + 1)) % n


def _slide(loop_p, p, step_p, loop_q, q, step_q):
    """Move the ends of the bridge p -> q along waterline edges that lie on it."""
    for _ in range(loop_p.shape[0] + loop_q.shape[0]):
        moved = False
        line = loop_q[q] - loop_p[p]
        length = np.hypot(*line)
        for which in (0, 1):
            loop, i, step = (loop_p, p, step_p) if which == 0 else (loop_q, q, step_q)
            j = (i + step) % loop.shape[0]
            rel = loop[j] - loop_p[p]
            off = abs(line[0] * rel[1] - line[1] * rel[0]) / max(length, 1e-300)
            along = (line @ rel) / max(length * length, 1e-300)
            if off <= 1e-9 * length and 0.0 < along < 1.0:
                if which == 0:
                    p = j
                else:
                    q = j
                moved = True
        if not moved:
            break
    return p, q


def _open_corners(loop_a, ax, aw, loop_b, by, bz):
    """Bridge ends moved along the facing sides until each bridge meets them at >= min_angle.

    A's facing side runs counter-clockwise from ``ax`` to ``aw``, B's from ``bz`` to ``by``.
    """
    na, nb = loop_a.shape[0], loop_b.shape[0]
    min_angle = math.radians(BRIDGE_ANGLE_DEG)

    def angle(loop, i, step, other):
        u = other - loop[i]
        v = loop[(i + step) % loop.shape[0]] - loop[i]
        cosine = (u @ v) / max(np.hypot(*u) * np.hypot(*v), 1e-300)
        return math.acos(max(-1.0, min(1.0, cosine)))

    for _ in range(na + nb):
        # test the four ends on the same state and move them together (a symmetric pair of
        # bodies keeps a symmetric mesh)
        room_a, room_b = (aw - ax) % na > 2, (by - bz) % nb > 2
        move = (room_a and angle(loop_a, ax, +1, loop_b[by]) < min_angle,
                room_b and angle(loop_b, by, -1, loop_a[ax]) < min_angle,
                room_a and angle(loop_a, aw, -1, loop_b[bz]) < min_angle,
                room_b and angle(loop_b, bz, +1, loop_a[aw]) < min_angle)
        if not any(move):
            break
        ax, by = (ax + move[0]) % na, (by - move[1]) % nb
        aw, bz = (aw - move[2]) % na, (bz + move[3]) % nb
    return ax, by, aw, bz


def _pair_columns(bottom: np.ndarray, top: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Columns joining two polylines: every vertex of each, paired by normalised arc length.

    A vertex of one line is paired with the point at the same fraction of the other's length,
    or with a vertex of the other lying close to that fraction (no slivers).
    """
    def fractions(line):
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
        return s / s[-1]

    fb, ft = fractions(bottom), fractions(top)
    spacing = min(np.diff(fb).min(), np.diff(ft).min())
    tol = 0.3 * spacing
    pairs = []
    used_top = np.zeros(ft.size, dtype=bool)
    for i, f in enumerate(fb):
        near = np.flatnonzero(np.abs(ft - f) < tol)
        near = near[~used_top[near]]
        if near.size:
            k = near[np.argmin(np.abs(ft[near] - f))]
            used_top[k] = True
            pairs.append((0.5 * (f + ft[k]), ("vertex", i), ("vertex", k)))
        else:
            pairs.append((f, ("vertex", i), ("at", f)))
    for k in np.flatnonzero(~used_top):
        pairs.append((ft[k], ("at", ft[k]), ("vertex", int(k))))
    pairs.sort(key=lambda item: item[0])

    def point(line, frac, spec):
        kind, value = spec
        if kind == "vertex":
            return line[value]
        return np.array([np.interp(value, frac, line[:, 0]), np.interp(value, frac, line[:, 1])])

    b = np.array([point(bottom, fb, p[1]) for p in pairs])
    t = np.array([point(top, ft, p[2]) for p in pairs])
    return b, t


# ====================================================================== assembly and checks
def _quad_signed_areas(quads: np.ndarray) -> np.ndarray:
    """Signed areas (k,) of planar quadrilaterals (k, 4, 2): positive counter-clockwise."""
    d1 = quads[:, 2] - quads[:, 0]
    d2 = quads[:, 3] - quads[:, 1]
    return 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])


def _planar_mesh(quads: np.ndarray, name: str) -> PanelMesh:
    """A PanelMesh of quads (k, 4, 2) lying in ``z = 0``; coincident corners become triangles."""
    area = _quad_signed_areas(quads)
    scale = max(float(np.ptp(quads.reshape(-1, 2), axis=0).max()), 1e-300)
    if (area > 1e-12 * scale * scale).any():
        raise InputError("free_surface", "the free-surface grid folds over itself (a panel "
                         "turned inside out): the waterline may be too concave, or the "
                         "bodies too close to the outer boundary")
    keep = area < -1e-10 * scale * scale
    quads = quads[keep]
    corners = np.concatenate([quads, np.zeros(quads.shape[:2] + (1,))], axis=2)
    # a quad with two coincident corners is a triangle (a b c c)
    same = np.all(np.abs(np.roll(corners, -1, axis=1) - corners) <= 1e-12 * scale, axis=2)
    rows = np.flatnonzero(same.any(axis=1))
    for r in rows:  # few: the first ring of a fan
        distinct = corners[r][~same[r]]
        corners[r] = np.concatenate([distinct, distinct[-1:].repeat(4 - distinct.shape[0], 0)])
    mesh = PanelMesh.from_panels(corners, name=name, tolerance_m=1e-9 * scale)
    return mesh


def _check_tiling(free: PanelMesh, outer: np.ndarray, loops) -> None:
    """The panels must tile the outer polygon minus the waterplanes, with no panel inside one."""
    expected = _signed_area(outer) - sum(_signed_area(loop) for loop in loops)
    total = float(free.areas.sum())
    if abs(total - expected) > 1e-7 * expected:
        raise InputError("free_surface", f"the free-surface panels cover {total:.6g} m^2 "
                         f"instead of {expected:.6g} m^2 (the grid overlaps itself)")
    centroids = free.centroids[:, :2]
    for loop in loops:
        if Path(loop).contains_points(centroids).any():
            raise InputError("free_surface", "a free-surface panel lies inside a waterplane")


def _control_surface(outer: np.ndarray, depth: float, first: float, growth: float
                     ) -> tuple[PanelMesh, np.ndarray]:
    """Vertical panels under the outer polygon's edges, from z = 0 to z = -depth, normals in.

    Rows ``first``, ``first * growth``, ... high, the last ones scaled to end on the seabed.
    """
    steps = []
    total = 0.0
    while total < depth * (1.0 - 1e-9):
        step = first * growth ** len(steps)
        steps.append(step)
        total += step
    z = -np.concatenate([[0.0], np.cumsum(steps)])
    if z.size > 2 and -z[-1] - depth > 0.5 * steps[-1]:
        z = z[:-1]
    z *= depth / -z[-1]
    z[0], z[-1] = 0.0, -depth
    a = outer
    b = np.roll(outer, -1, axis=0)
    top, bottom = z[:-1], z[1:]
    na, nz = a.shape[0], top.size

    def corner(p, zz):
        return np.concatenate([np.broadcast_to(p[:, None, :], (na, nz, 2)),
                               np.broadcast_to(zz[None, :, None], (na, nz, 1))], axis=2)
    # (a, top), (b, top), (b, bottom), (a, bottom): normal to the left of a -> b (inwards)
    corners = np.stack([corner(a, top), corner(b, top), corner(b, bottom), corner(a, bottom)],
                       axis=2).reshape(-1, 4, 3)
    scale = max(float(np.ptp(outer, axis=0).max()), depth)
    mesh = PanelMesh.from_panels(corners, name="control surface", tolerance_m=1e-9 * scale)
    return mesh, z
