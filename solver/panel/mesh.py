"""Panel meshes: flat quadrilateral panels on a body's wetted surface, and how to make them.

The :class:`PanelMesh`
----------------------
An immutable set of panels: shared ``vertices`` (n, 3) and ``faces`` (m, 4) of vertex indices
(a triangle is a quadrilateral with one vertex repeated, e.g. ``(a, b, c, c)``).  Axes are
earth-fixed at rest: ``x`` forward (from the AP for a ship), ``y`` to port, ``z`` up from the
still water level, so the wetted surface of a floating body lies in ``z <= 0``.

Normal convention.  The vertices of a face run counter-clockwise seen from the fluid, so that
the right-hand rule gives the unit normal ``n`` pointing *out of the body, into the fluid*
(the convention of WAMIT's GDF files and of Capytaine).  Yuan, Incecik & Day 2014 (eq 4-7) use
the opposite, inward normal; with ours the body condition keeps its form
``d phi/dn = V . n`` and the hydrodynamic force is ``F = -int p n dS``, so that for a
potential ``phi_j`` of unit velocity in mode ``j`` the added mass is
``A_ij = -rho int phi_j n_i dS`` (Yuan, Incecik & Day 2014 eq 31 with ``n -> -n``).

Panels that are not planar (four vertices off one plane) are replaced, as by Hess & Smith
(1964, section 4), by their projection on the mean plane: the plane through the mean of the
four vertices, normal to the cross product of the diagonals ``(p2 - p0) x (p3 - p1)``.  All
derived quantities (centroid, area, local axes, second moments) belong to the projected,
planar panel.

Hydrostatics of a mesh (divergence theorem)
-------------------------------------------
For a body whose wetted surface is closed by the waterplane ``z = 0`` (or for a closed,
submerged body), with outward normals and planar panels, exactly:

- volume ``V = sum n_x A x_c = sum n_y A y_c = sum n_z A z_c`` (the lid has ``n = (0, 0, 1)``
  and ``z = 0``, so it contributes to none of the three);
- waterplane area ``A_wp = -sum n_z A`` (``oint n dS = 0``);
- centre of buoyancy ``x_B = (1/V) oint (x^2/2) n_x dS`` and alike in ``y``, ``z``
  (integrands quadratic on a panel: integrated exactly by the edge-midpoint rule);
- centre of flotation ``x_F = -(1/A_wp) sum n_z A x_c``.

Hull meshes from sections
-------------------------
:func:`hull_mesh` turns any :class:`solver.hull.SectionHull` into panels below the waterline.
A section table only gives, at each station, the submerged area ``S``, the waterline beam
``B`` and the keel depth ``T``; the section's shape is reconstructed from those three numbers
by a Lewis form (Lewis 1929; e.g. Journee & Adegeest 2003, "Theoretical manual of strip theory
program SEAWAY", section 3.3), the two-parameter conformal map of the unit circle

    ``y(theta) = M [(1 + a1) sin(theta) - a3 sin(3 theta)]``,
    ``z(theta) = -M [(1 - a1) cos(theta) + a3 cos(3 theta)]``,   ``0 <= theta <= pi/2``

from the keel (``theta = 0``) to the waterline, with half-beam-to-draft ratio ``H0 = B/(2T)``
and area coefficient ``sigma = S/(B T)``:

    ``c1 = 3 + 4 sigma/pi + (1 - 4 sigma/pi) ((H0 - 1)/(H0 + 1))^2``,
    ``a3 = (3 - c1 + sqrt(9 - 2 c1)) / c1``,   ``a1 = (1 + a3)(H0 - 1)/(H0 + 1)``,
    ``M = T / (1 - a1 + a3)``.

A Lewis form fails for very fine sections (re-entrant contours) and for very full ones
(loops, or contours bulging below the keel); it is accepted here only when the contour is a
simple curve from keel to waterline -- the half-breadth non-negative and the height
non-decreasing from keel to waterline -- and when it reproduces ``S`` (checked numerically).
Otherwise a fallback form with the same ``B``, ``T`` and ``S`` is used:

- ``"bilge"`` (too full): a rectangle with rounded bilges of radius
  ``r = sqrt((B T - S) / (2 (1 - pi/4)))``, when ``r <= min(B/2, T)``;
- ``"bulb"`` (fuller than the rectangle ``S > B T``, or no waterline beam): a V through the
  waterline beam plus a half ellipse, ``y = (B/2)(1 - zeta) + 2 W sqrt(zeta (1 - zeta))``,
  ``zeta = -z/T``, ``W = 2 (S - B T/2) / (pi T)``;
- ``"power"`` (too fine, or any other case): ``y = (B/2)(1 - zeta^p)`` with
  ``p = sigma / (1 - sigma)``;
- ``"line"``: a station with no area becomes the segment of the centreplane from the keel
  depth to the waterline (a stem or sternpost), or a point.

The contour is cut into ``n_girth`` chords of equal arc length on each side, port and
starboard, and neighbouring stations are joined by quadrilaterals; an end with a section area
(a transom, a blunt bow) is closed by a flat grid of panels in its plane.  The surface is
watertight below ``z = 0``; its only open edges are the waterline.  The discretisation error
of the displacement is O(1/n_length^2 + 1/n_girth^2): chords inscribed in a convex section
cut its area by about ``(h^2/12) int kappa ds`` for chords ``h`` and curvature ``kappa``
(``pi^2/(24 n^2)`` of a half circle), and the ruled surface between stations integrates
``S(x)`` by the trapezoid rule.

STL surfaces
------------
:func:`mesh_from_stl` clips a closed triangulated hull (see :mod:`solver.hull.stl`, ship axes
with ``z`` up from the base line) at a waterline given by a draft and a trim and keeps the
part below: triangles cut by the waterline become quadrilaterals or triangles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from solver.errors import InputError
from solver.validation import face_indices, finite_number, finite_vector, positive, vertex_array

RIGID_BODY_DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")

_DENSE_POINTS = 1025  # points per contour before it is cut into chords of equal length


# ====================================================================== the mesh
@dataclass(frozen=True, eq=False)
class PanelMesh:
    """An immutable mesh of flat panels with outward (into the fluid) normals.

    Parameters
    ----------
    vertices : array_like, shape (n, 3)
        Vertex coordinates, m.
    faces : array_like of int, shape (m, 4)
        Vertex indices of each panel, counter-clockwise seen from the fluid; a triangle
        repeats one vertex.  Every panel needs three distinct corners and a non-zero area.
    name : str
        Label of the mesh (the body's name for a single body).
    body_index : array_like of int, shape (m,), optional
        Body each panel belongs to (0, 1, ...); default all 0.
    body_names : sequence of str, optional
        Name of each body; default ``(name,)``.
    """

    vertices: np.ndarray
    faces: np.ndarray
    name: str = "body"
    body_index: np.ndarray | None = None
    body_names: tuple[str, ...] | None = None

    def __post_init__(self):
        vertices = vertex_array(self.vertices, minimum=3)
        faces = face_indices(self.faces, len(vertices), corners=4)
        distinct = 4 - (faces[:, [0, 1, 2, 3]] == faces[:, [1, 2, 3, 0]]).sum(axis=1)
        few = np.flatnonzero(distinct < 3)
        if few.size:
            raise InputError(f"faces[{few[0]}]", "needs at least three distinct corners")
        if self.body_index is None:
            body = np.zeros(len(faces), dtype=np.int64)
        else:
            body = np.array(self.body_index).reshape(-1)
            if body.size != len(faces) or not np.issubdtype(body.dtype, np.integer) \
                    or (body < 0).any():
                raise InputError("body_index", f"must give a body number >= 0 for each of the "
                                 f"{len(faces)} faces")
            body = body.astype(np.int64)
        n_bodies = int(body.max()) + 1
        names = (self.name,) if self.body_names is None else tuple(str(n) for n in self.body_names)
        if len(names) != n_bodies:
            raise InputError("body_names", f"gives {len(names)} names for {n_bodies} bodies")
        for array in (vertices, faces, body):
            array.setflags(write=False)
        object.__setattr__(self, "vertices", vertices)
        object.__setattr__(self, "faces", faces)
        object.__setattr__(self, "body_index", body)
        object.__setattr__(self, "body_names", names)
        object.__setattr__(self, "name", str(self.name))
        zero = np.flatnonzero(self.areas <= 1e-14 * max(self.extent, 1e-300) ** 2)
        if zero.size:
            raise InputError(f"faces[{zero[0]}]", "has no area (its corners are aligned)")

    # ------------------------------------------------------------------ sizes
    @property
    def n_panels(self) -> int:
        return int(self.faces.shape[0])

    @property
    def n_vertices(self) -> int:
        return int(self.vertices.shape[0])

    @property
    def n_bodies(self) -> int:
        return len(self.body_names)

    @cached_property
    def extent(self) -> float:
        """Largest dimension of the vertices' bounding box, m."""
        return float(np.ptp(self.vertices, axis=0).max())

    # ------------------------------------------------------------------ panel geometry
    @cached_property
    def corners(self) -> np.ndarray:
        """Corner coordinates of each panel as given, shape (m, 4, 3), m."""
        return _read_only(self.vertices[self.faces])

    @cached_property
    def normals(self) -> np.ndarray:
        """Unit normals, out of the body into the fluid, shape (m, 3).

        ``n = (p2 - p0) x (p3 - p1) / |...|`` (the diagonals' cross product, Hess & Smith).
        """
        c = self.corners
        cross = np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])
        return _read_only(cross / np.linalg.norm(cross, axis=1, keepdims=True))

    @cached_property
    def planar_corners(self) -> np.ndarray:
        """Corners projected on each panel's mean plane, shape (m, 4, 3), m."""
        c = self.corners
        mean = c.mean(axis=1, keepdims=True)
        offset = np.einsum("mkj,mj->mk", c - mean, self.normals)
        return _read_only(c - offset[:, :, None] * self.normals[:, None, :])

    @cached_property
    def areas(self) -> np.ndarray:
        """Panel areas, m^2 (of the projected panels: half the diagonals' cross product)."""
        c = self.corners
        return _read_only(0.5 * np.linalg.norm(np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1]),
                                               axis=1))

    @cached_property
    def centroids(self) -> np.ndarray:
        """Area centroids of the projected panels, shape (m, 3), m."""
        p = self.planar_corners
        n = self.normals
        a1 = 0.5 * np.einsum("mj,mj->m", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), n)
        a2 = 0.5 * np.einsum("mj,mj->m", np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]), n)
        c1 = (p[:, 0] + p[:, 1] + p[:, 2]) / 3.0
        c2 = (p[:, 0] + p[:, 2] + p[:, 3]) / 3.0
        return _read_only((a1[:, None] * c1 + a2[:, None] * c2) / (a1 + a2)[:, None])

    @cached_property
    def sizes(self) -> np.ndarray:
        """Panel diameters ``2 max_k |p_k - c|``, m (the scale of the near-field criterion)."""
        distance = np.linalg.norm(self.planar_corners - self.centroids[:, None, :], axis=2)
        return _read_only(2.0 * distance.max(axis=1))

    @cached_property
    def local_axes(self) -> np.ndarray:
        """Local panel axes, shape (m, 3, 3): rows ``e1``, ``e2``, ``n``.

        ``e1`` is the unit vector from the midpoint of edge p3-p0 to that of edge p1-p2
        (roughly along the panel's first edge), ``e2 = n x e1``.
        """
        p = self.planar_corners
        e1 = (p[:, 1] + p[:, 2]) - (p[:, 0] + p[:, 3])
        e1 -= np.einsum("mj,mj->m", e1, self.normals)[:, None] * self.normals
        length = np.linalg.norm(e1, axis=1, keepdims=True)
        fallback = p[:, 2] - p[:, 0]  # a panel whose two edge midpoints coincide
        e1 = np.where(length > 1e-12 * self.sizes[:, None], e1, fallback)
        e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
        e2 = np.cross(self.normals, e1)
        return _read_only(np.stack([e1, e2, self.normals], axis=1))

    @cached_property
    def second_moments(self) -> np.ndarray:
        """Area second moments about the centroid ``int xi xi^T dA``, shape (m, 3, 3), m^4.

        Exact for the planar panel: for each triangle of the fan (p0 p1 p2), (p0 p2 p3) with
        corners ``q_i`` relative to the centroid, ``(A_t / 12) (sum q_i q_i^T + s s^T)``,
        ``s = sum q_i``.
        """
        p = self.planar_corners - self.centroids[:, None, :]
        n = self.normals
        total = np.zeros((self.n_panels, 3, 3))
        for tri in ((0, 1, 2), (0, 2, 3)):
            q = p[:, tri, :]
            area = 0.5 * np.einsum("mj,mj->m", np.cross(q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]), n)
            s = q.sum(axis=1)
            outer = np.einsum("mki,mkj->mij", q, q) + np.einsum("mi,mj->mij", s, s)
            total += (area / 12.0)[:, None, None] * outer
        return _read_only(total)

    def integrate_quadratic(self, function) -> np.ndarray:
        """Integral over each projected panel of a function at most quadratic in position.

        The edge-midpoint rule on the triangles (p0 p1 p2), (p0 p2 p3): exact for
        polynomials of degree <= 2.

        Parameters
        ----------
        function : callable
            ``f(points)`` for points of shape (..., 3), returning shape (...).

        Returns
        -------
        ndarray, shape (m,)
        """
        p = self.planar_corners
        n = self.normals
        total = np.zeros(self.n_panels)
        for a, b, c in ((0, 1, 2), (0, 2, 3)):
            area = 0.5 * np.einsum("mj,mj->m", np.cross(p[:, b] - p[:, a], p[:, c] - p[:, a]), n)
            mids = np.stack([p[:, a] + p[:, b], p[:, b] + p[:, c], p[:, c] + p[:, a]], axis=1) / 2
            total += area * np.asarray(function(mids)).sum(axis=1) / 3.0
        return total

    # ------------------------------------------------------------------ hydrostatics
    @cached_property
    def volume_components(self) -> np.ndarray:
        """The three divergence-theorem volumes ``sum n_k A x_k,c`` (k = x, y, z), m^3.

        Equal for a closed surface, or one closed by the waterplane ``z = 0``; their spread
        measures how far the mesh is from either.
        """
        weighted = self.normals * self.areas[:, None]
        return _read_only(np.einsum("mk,mk->k", weighted, self.centroids))

    @property
    def volume(self) -> float:
        """Enclosed (displaced) volume, m^3: the mean of :attr:`volume_components`.

        Positive for outward normals.
        """
        return float(self.volume_components.mean())

    @cached_property
    def waterplane_area(self) -> float:
        """Area of the opening in ``z = 0``, m^2: ``-sum n_z A`` (zero for a closed body)."""
        return float(-(self.normals[:, 2] * self.areas).sum())

    @cached_property
    def center_of_buoyancy(self) -> np.ndarray:
        """Centroid of the enclosed volume, m: ``x_B = oint (x^2/2) n_x dS / V_x`` etc.

        Each moment is divided by its own volume component ``V_k = oint x_k n_k dS`` (not
        their mean), which makes ``x_B`` follow a translation of the mesh exactly even where
        the discrete components differ slightly.
        """
        moments = [float((self.integrate_quadratic(lambda p, k=k: 0.5 * p[..., k] ** 2)
                          * self.normals[:, k]).sum()) for k in range(3)]
        return np.array(moments) / self.volume_components

    @cached_property
    def center_of_flotation(self) -> np.ndarray:
        """Centroid ``(x_F, y_F)`` of the waterplane opening, m."""
        weights = -self.normals[:, 2] * self.areas
        return (weights @ self.centroids[:, :2]) / weights.sum()

    # ------------------------------------------------------------------ topology
    @cached_property
    def _edges(self) -> tuple[np.ndarray, np.ndarray]:
        """Directed edges of all faces (degenerate ones dropped) and their use counts.

        Returns ``(edges, counts)``: the (k, 2) vertex pairs as the faces run them, and for
        each how many faces run it the *opposite* way.
        """
        f = self.faces
        edges = np.stack([f, np.roll(f, -1, axis=1)], axis=2).reshape(-1, 2)
        edges = edges[edges[:, 0] != edges[:, 1]]
        n = np.int64(self.n_vertices)
        code = edges[:, 0] * n + edges[:, 1]
        reverse = edges[:, 1] * n + edges[:, 0]
        unique, counts = np.unique(code, return_counts=True)
        position = np.searchsorted(unique, reverse)
        position = np.minimum(position, unique.size - 1)
        opposite = np.where(unique[position] == reverse, counts[position], 0)
        return edges, opposite

    @cached_property
    def open_edges(self) -> np.ndarray:
        """Edges that no other face runs the opposite way, shape (k, 2) vertex indices.

        Empty for a closed, consistently oriented surface; for a floating body, the
        waterline.
        """
        edges, opposite = self._edges
        return _read_only(edges[opposite == 0])

    @property
    def is_closed(self) -> bool:
        """True when every edge is matched by a face running it the opposite way."""
        edges, opposite = self._edges
        return bool((opposite == 1).all())

    def is_watertight_below(self, z_m: float = 0.0, tolerance_m: float | None = None) -> bool:
        """True when the mesh is closed except along edges lying in the plane ``z = z_m``.

        Every edge is matched once by an oppositely running edge, except edges with both
        ends within ``tolerance_m`` (default ``1e-9`` of the mesh's extent) of ``z_m``.
        """
        tol = 1e-9 * self.extent if tolerance_m is None else float(tolerance_m)
        edges, opposite = self._edges
        z = self.vertices[edges, 2]
        on_plane = (np.abs(z - z_m) <= tol).all(axis=1)
        return bool(((opposite == 1) | ((opposite == 0) & on_plane)).all())

    # ------------------------------------------------------------------ rigid-body modes
    def rigid_body_modes(self, reference_points=None) -> np.ndarray:
        """Generalised normals of the six rigid-body modes of every body, shape (m, 6 nb).

        For body ``b`` (columns ``6b ... 6b+5``): ``(n, (x - x_ref,b) x n)`` on its own panels,
        zero on the others' -- the right-hand sides ``d phi_j / dn = n_j`` of the radiation
        problems of one body moving with the others fixed (Yuan, Incecik & Day 2014 eq 4-7).

        Parameters
        ----------
        reference_points : array_like, shape (3,) or (nb, 3), optional
            Centre of rotation of each body, m; default the origin.
        """
        refs = _reference_points(reference_points, self.n_bodies)
        arm = self.centroids - refs[self.body_index]
        local = np.concatenate([self.normals, np.cross(arm, self.normals)], axis=1)
        modes = np.zeros((self.n_panels, 6 * self.n_bodies))
        for b in range(self.n_bodies):
            on = self.body_index == b
            modes[on, 6 * b:6 * b + 6] = local[on]
        return modes

    @property
    def dof_names(self) -> tuple[str, ...]:
        """Labels of the rigid-body modes: ``"dof"`` for one body, ``"body__dof"`` for several."""
        if self.n_bodies == 1:
            return RIGID_BODY_DOFS
        return tuple(f"{body}__{dof}" for body in self.body_names for dof in RIGID_BODY_DOFS)

    # ------------------------------------------------------------------ transformations
    def translated(self, offset_m, name: str | None = None) -> PanelMesh:
        """The mesh moved by ``offset_m`` (3 numbers, m)."""
        offset = _vector3(offset_m, "offset_m")
        return PanelMesh(self.vertices + offset, self.faces, name or self.name,
                         self.body_index, self.body_names)

    def mirrored(self, plane: str = "xz", name: str | None = None) -> PanelMesh:
        """The mirror image in a coordinate plane (``"xz"``: y -> -y, ``"yz"``, ``"xy"``).

        The faces are reversed so that the normals stay outward.
        """
        axis = {"yz": 0, "xz": 1, "xy": 2}.get(plane)
        if axis is None:
            raise InputError("plane", f"must be 'xz', 'yz' or 'xy' (got {plane!r})")
        vertices = self.vertices.copy()
        vertices[:, axis] *= -1.0
        return PanelMesh(vertices + 0.0, self.faces[:, ::-1], name or self.name,
                         self.body_index, self.body_names)

    def merged(self, other: PanelMesh, name: str | None = None) -> PanelMesh:
        """Two meshes as one, the bodies of ``other`` numbered after this one's.

        Vertices are not shared between the two: each body keeps its own surface.
        """
        if not isinstance(other, PanelMesh):
            raise InputError("other", "must be a PanelMesh")
        names = self.body_names + other.body_names
        if len(set(names)) != len(names):
            raise InputError("other", f"body names must differ to label the results "
                             f"(got {list(names)})")
        return PanelMesh(np.concatenate([self.vertices, other.vertices]),
                         np.concatenate([self.faces, other.faces + self.n_vertices]),
                         name or f"{self.name}+{other.name}",
                         np.concatenate([self.body_index, other.body_index + self.n_bodies]),
                         names)

    def with_name(self, name: str) -> PanelMesh:
        """The same mesh under another name (a single body's name follows it)."""
        names = (name,) if self.n_bodies == 1 else self.body_names
        return PanelMesh(self.vertices, self.faces, name, self.body_index, names)

    def flipped(self) -> PanelMesh:
        """The same panels with their normals reversed."""
        return PanelMesh(self.vertices, self.faces[:, ::-1], self.name, self.body_index,
                         self.body_names)

    def body(self, index: int) -> PanelMesh:
        """The panels of one body as a mesh of its own."""
        if not 0 <= int(index) < self.n_bodies:
            raise InputError("index", f"must lie in 0..{self.n_bodies - 1} (got {index})")
        keep = self.body_index == int(index)
        return PanelMesh.from_panels(self.corners[keep], name=self.body_names[int(index)])

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_panels(cls, corners, name: str = "body", tolerance_m: float = 0.0) -> PanelMesh:
        """Mesh from panel corner coordinates, merging coincident vertices.

        Parameters
        ----------
        corners : array_like, shape (m, 4, 3)
            Corners of each panel, m, counter-clockwise seen from the fluid.
        tolerance_m : float
            Vertices closer than this (rounded to a grid of this spacing) are merged; 0 merges
            only exactly equal ones.
        """
        try:
            points = np.array(corners, dtype=float)
        except (TypeError, ValueError) as exc:
            raise InputError("corners", "must be an (m, 4, 3) array of numbers") from exc
        if points.ndim != 3 or points.shape[1:] != (4, 3) or points.shape[0] == 0:
            raise InputError("corners", f"must have shape (m, 4, 3) (got {points.shape})")
        vertices, faces = _merge_vertices(points.reshape(-1, 3), float(tolerance_m))
        faces = faces.reshape(-1, 4)
        return cls(vertices, faces, name)

    def without_degenerate_panels(self) -> PanelMesh:
        """The mesh with panels of fewer than three distinct corners or no area removed."""
        return _clean(self.vertices, self.faces, self.name, self.body_index, self.body_names)


def _read_only(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


def _vector3(value, name: str) -> np.ndarray:
    return finite_vector(value, name, size=3)


def _reference_points(points, n_bodies: int) -> np.ndarray:
    if points is None:
        return np.zeros((n_bodies, 3))
    try:
        refs = np.array(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError("reference_points", "must be numbers") from exc
    if refs.shape == (3,):
        refs = np.tile(refs, (n_bodies, 1))
    if refs.shape != (n_bodies, 3) or not np.isfinite(refs).all():
        raise InputError("reference_points", f"must be 3 finite numbers or one row of 3 per "
                         f"body ({n_bodies})")
    return refs


def _merge_vertices(points: np.ndarray, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """Unique vertices and the index of each point among them (``-0.0`` counts as ``0.0``)."""
    keys = points + 0.0
    if tolerance > 0.0:
        keys = np.round(keys / tolerance) * tolerance + 0.0
    unique, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    return points[first] + 0.0, inverse.reshape(-1)


def _clean(vertices, faces, name, body_index=None, body_names=None) -> PanelMesh:
    """A PanelMesh from faces some of which may be degenerate (dropped)."""
    faces = np.asarray(faces, dtype=np.int64)
    corners = np.asarray(vertices, dtype=float)[faces]
    cross = np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    extent = float(np.ptp(np.asarray(vertices), axis=0).max())
    distinct = 4 - (faces[:, [0, 1, 2, 3]] == faces[:, [1, 2, 3, 0]]).sum(axis=1)
    keep = (distinct >= 3) & (area > 1e-12 * extent * extent)
    body = None if body_index is None else np.asarray(body_index)[keep]
    used, remap = np.unique(faces[keep], return_inverse=True)
    return PanelMesh(np.asarray(vertices)[used], remap.reshape(-1, 4), name, body, body_names)


# ====================================================================== hull sections
@dataclass(frozen=True)
class SectionContours:
    """Reconstructed port half-sections at a set of stations.

    Attributes
    ----------
    x_m : ndarray, shape (k,)
        Stations, m from the AP.
    y_m, z_m : ndarray, shape (k, n + 1)
        Points of each contour from the keel (index 0, ``y = 0``) to the waterline (index n,
        ``z = 0``), m; equally spaced in arc length.
    forms : tuple of str
        Form used at each station: ``"lewis"``, ``"bilge"``, ``"bulb"``, ``"power"`` or
        ``"line"``.
    """

    x_m: np.ndarray
    y_m: np.ndarray
    z_m: np.ndarray
    forms: tuple[str, ...]


def section_contours(hull, x_m, n_girth: int) -> SectionContours:
    """Port half-section contours of a section hull, each matching ``B``, ``T`` and ``S``.

    See the module notes for the Lewis form and its fallbacks.

    Parameters
    ----------
    hull : solver.hull.SectionHull
    x_m : array_like, shape (k,)
        Stations, m from the AP.
    n_girth : int
        Chords on each contour (>= 1).

    Returns
    -------
    SectionContours
    """
    x = np.asarray(x_m, dtype=float).reshape(-1)
    n = _whole(n_girth, "n_girth", 1)
    area = hull.area_at(x)
    beam = hull.beam_at(x)
    depth = hull.keel_depth_at(x)
    scale = max(float(hull.area_m2.max()), 1e-300)
    has_area = area > 1e-9 * scale
    # A keel depth too small for the section (or missing) would need S > B T of a box:
    # deepen the section to make S = B T at most where there is a beam, or to 2 S / B ...
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = np.where(has_area & (depth <= 0.0),
                         np.where(beam > 0.0, area / np.maximum(beam, 1e-300),
                                  math.sqrt(scale)), depth)
    t = np.linspace(0.0, 1.0, _DENSE_POINTS)
    half = 0.5 * beam
    with np.errstate(divide="ignore", invalid="ignore"):
        sigma = np.where(has_area & (beam > 0), area / (beam * depth), np.inf)
    dense_y = np.zeros((x.size, t.size))
    dense_z = np.zeros((x.size, t.size))
    form = np.full(x.size, "line", dtype=object)
    todo = has_area.copy()

    ly, lz, lewis_ok = _lewis_contours(beam, depth, area, t, todo & (beam > 0))
    _assign(dense_y, dense_z, form, lewis_ok, ly, lz, "lewis")
    todo &= ~lewis_ok

    bulb = todo & ((beam <= 1e-9 * depth) | (sigma > 1.0))
    if bulb.any():
        zeta = 1.0 - t  # keel (zeta = 1) to waterline (zeta = 0)
        w = 2.0 * (area - 0.5 * beam * depth) / (math.pi * depth)
        y = half[:, None] * (1.0 - zeta) + 2.0 * w[:, None] * np.sqrt(zeta * (1.0 - zeta))
        _assign(dense_y, dense_z, form, bulb, y, -depth[:, None] * zeta, "bulb")
        todo &= ~bulb

    with np.errstate(invalid="ignore"):
        radius = np.sqrt(np.maximum(beam * depth - area, 0.0) / (2.0 * (1.0 - math.pi / 4.0)))
    bilge = todo & (sigma > 0.5) & (radius <= np.minimum(half, depth) * (1 - 1e-12))
    if bilge.any():
        by, bz = _bilge_contours(half, depth, radius, t)
        _assign(dense_y, dense_z, form, bilge, by, bz, "bilge")
        todo &= ~bilge

    if todo.any():
        p = np.where(todo, sigma / np.maximum(1.0 - sigma, 1e-12), 1.0)
        zeta = 1.0 - t ** 1.5  # a little denser towards the keel, where y turns fastest
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            y = half[:, None] * (1.0 - zeta[None, :] ** p[:, None])
        _assign(dense_y, dense_z, form, todo, y, -depth[:, None] * zeta[None, :], "power")

    line = form == "line"
    dense_y[line] = 0.0
    dense_z[line] = -depth[line, None] * (1.0 - t[None, :])
    y, z = _equal_arcs(dense_y, dense_z, n)
    y[:, 0] = 0.0
    z[:, -1] = 0.0
    y[line] = 0.0
    return SectionContours(x, y + 0.0, z + 0.0, tuple(str(f) for f in form))


def _assign(dense_y, dense_z, form, mask, y, z, name):
    if mask.any():
        y = np.broadcast_to(y, dense_y.shape)
        z = np.broadcast_to(z, dense_z.shape)
        dense_y[mask] = y[mask]
        dense_z[mask] = z[mask]
        form[mask] = name


def _lewis_contours(beam, depth, area, t, candidates):
    """Lewis contours (module notes) and where they are acceptable."""
    shape = (beam.size, t.size)
    ok = candidates.copy()
    if not ok.any():
        return np.zeros(shape), np.zeros(shape), ok
    with np.errstate(divide="ignore", invalid="ignore"):
        h0 = beam / (2.0 * depth)
        sigma = area / (beam * depth)
        ratio = (h0 - 1.0) / (h0 + 1.0)
        c1 = 3.0 + 4.0 * sigma / math.pi + (1.0 - 4.0 * sigma / math.pi) * ratio ** 2
        discriminant = 9.0 - 2.0 * c1
        a3 = (3.0 - c1 + np.sqrt(np.maximum(discriminant, 0.0))) / c1
        a1 = (1.0 + a3) * ratio
        m = depth / (1.0 - a1 + a3)
    ok &= np.isfinite(a3) & np.isfinite(m) & (discriminant >= 0.0) & (m > 0.0)
    a1, a3, m = (np.where(ok, v, 0.0) for v in (a1, a3, m))
    theta = 0.5 * math.pi * t[None, :]
    y = m[:, None] * ((1.0 + a1[:, None]) * np.sin(theta) - a3[:, None] * np.sin(3 * theta))
    z = -m[:, None] * ((1.0 - a1[:, None]) * np.cos(theta) + a3[:, None] * np.cos(3 * theta))
    scale = np.maximum(depth, 0.5 * beam)[:, None]
    simple = (y[:, 1:] >= -1e-12 * scale).all(axis=1) & \
             (np.diff(z, axis=1) >= -1e-12 * scale).all(axis=1) & \
             (y[:, 1:-1] > 0.0).all(axis=1)
    # The contour's own area (2 int y dz, trapezoid on the dense points) must be S.
    contour_area = 2.0 * (0.5 * (y[:, 1:] + y[:, :-1]) * np.diff(z, axis=1)).sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        matches = np.abs(contour_area / area - 1.0) < 1e-3
    ok &= simple & matches
    return y, z, ok


def _bilge_contours(half, depth, radius, t):
    """Rectangle with rounded bilges: keel -> flat bottom -> arc -> vertical side."""
    flat = np.maximum(half - radius, 0.0)
    arc = 0.5 * math.pi * radius
    side = np.maximum(depth - radius, 0.0)
    total = flat + arc + side
    s = t[None, :] * total[:, None]
    f, a = flat[:, None], arc[:, None]
    r = np.maximum(radius, 1e-300)[:, None]
    angle = np.clip((s - f) / r, 0.0, 0.5 * math.pi)  # from straight down to horizontal
    y = np.where(s <= f, s, np.where(s <= f + a, f + r * np.sin(angle), half[:, None]))
    z_arc = -depth[:, None] + r * (1.0 - np.cos(angle))
    z = np.where(s <= f, -depth[:, None],
                 np.where(s <= f + a, z_arc, -depth[:, None] + radius[:, None] + (s - f - a)))
    return y, np.minimum(z, 0.0)


def _equal_arcs(y, z, n):
    """Resample each dense polyline (rows) at ``n + 1`` points equally spaced in arc length."""
    step = np.hypot(np.diff(y, axis=1), np.diff(z, axis=1))
    s = np.concatenate([np.zeros((y.shape[0], 1)), np.cumsum(step, axis=1)], axis=1)
    total = s[:, -1:]
    u = np.linspace(0.0, 1.0, n + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(total > 0.0, s / total, np.linspace(0.0, 1.0, y.shape[1])[None, :])
    index = (s[:, :, None] <= u[None, None, :]).sum(axis=1) - 1
    index = np.clip(index, 0, y.shape[1] - 2)
    rows = np.arange(y.shape[0])[:, None]
    s0, s1 = s[rows, index], s[rows, index + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(s1 > s0, (u[None, :] - s0) / (s1 - s0), 0.0)
    w = np.clip(w, 0.0, 1.0)
    return (y[rows, index] * (1 - w) + y[rows, index + 1] * w,
            z[rows, index] * (1 - w) + z[rows, index + 1] * w)


def _whole(value, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise InputError(name, f"must be a whole number >= {minimum} (got {value!r})")
    return int(value)


# ====================================================================== hull meshes
def station_fractions(n_length: int, spacing: str = "uniform") -> np.ndarray:
    """Stations of a hull mesh as fractions of its length, from aft (0) to forward (1).

    ``"uniform"``: equal; ``"cosine"``: ``(1 - cos(pi i / n)) / 2``, closer towards both ends.
    """
    nx = _whole(n_length, "n_length", 2)
    if spacing not in ("uniform", "cosine"):
        raise InputError("spacing", f"must be 'uniform' or 'cosine' (got {spacing!r})")
    u = np.linspace(0.0, 1.0, nx + 1)
    if spacing == "cosine":
        u = 0.5 * (1.0 - np.cos(math.pi * u))
    return u


def hull_mesh(hull, n_length: int = 40, n_girth: int = 10, *, spacing: str = "uniform",
              name: str | None = None) -> PanelMesh:
    """Panels on the wetted surface of a section hull, below the waterline ``z = 0``.

    Stations from the aft to the forward submerged extremity; at each, the section
    reconstructed from ``S``, ``B`` and the keel depth (:func:`section_contours`), cut into
    ``n_girth`` chords from keel to waterline on each side; quadrilaterals between stations,
    and flat closing panels at an end with a section area (transom).  ``x`` is measured from
    the AP, ``y`` to port, ``z`` up from the waterline.

    Parameters
    ----------
    hull : solver.hull.SectionHull
    n_length : int
        Panels along the length (>= 2).
    n_girth : int
        Panels around each half girth, keel to waterline (>= 1).
    spacing : {"uniform", "cosine"}
        Station spacing: equal, or closer towards both ends (``x = x_a + (L/2)(1 - cos u)``).
    name : str, optional
        Default: the hull's name.

    Returns
    -------
    PanelMesh
        About ``2 n_length n_girth`` panels (more with a transom), watertight except at the
        waterline.
    """
    from solver.hull.sections import SectionHull

    if not isinstance(hull, SectionHull):
        raise InputError("hull", "must be a SectionHull")
    ng = _whole(n_girth, "n_girth", 1)
    u = station_fractions(n_length, spacing)
    nx = u.size - 1
    x = hull.x_aft_m + (hull.x_fwd_m - hull.x_aft_m) * u
    x[0], x[-1] = hull.x_aft_m, hull.x_fwd_m
    contours = section_contours(hull, x, ng)
    y, z = contours.y_m, contours.z_m
    xs = np.broadcast_to(x[:, None], y.shape)
    port = np.stack([xs, y, z], axis=-1)                      # (nx+1, ng+1, 3)
    starboard = port * np.array([1.0, -1.0, 1.0]) + 0.0
    i, k = np.meshgrid(np.arange(nx), np.arange(ng), indexing="ij")
    corner_ik = [(i, k), (i, k + 1), (i + 1, k + 1), (i + 1, k)]  # outward on the port side
    panels = [np.stack([port[a, b] for a, b in corner_ik], axis=-2).reshape(-1, 4, 3),
              np.stack([starboard[a, b] for a, b in corner_ik[::-1]], axis=-2).reshape(-1, 4, 3)]
    areas = hull.area_at(x[[0, -1]])
    scale = float(hull.area_m2.max())
    for end, outward in ((0, -1.0), (nx, 1.0)):
        if areas[0 if end == 0 else 1] > 1e-9 * scale:
            panels.append(_end_closure(port[end], ng, outward))
    return _clean_panels(np.concatenate(panels), name or hull.name)


def _end_closure(contour: np.ndarray, n_girth: int, outward: float) -> np.ndarray:
    """Flat grid closing an end section (port contour rows k = 0..n), normal along ``outward x``."""
    y = contour[:, 1]
    girth = np.hypot(np.diff(contour[:, 1]), np.diff(contour[:, 2])).sum()
    columns = 2 * max(1, int(math.ceil(0.5 * y.max() / max(girth / n_girth, 1e-300))))
    factor = 1.0 - 2.0 * np.arange(columns + 1) / columns  # port (1) to starboard (-1)
    grid = np.empty((columns + 1, contour.shape[0], 3))
    grid[..., 0] = contour[0, 0]
    grid[..., 1] = factor[:, None] * y[None, :] + 0.0
    grid[..., 2] = contour[None, :, 2]
    j, k = np.meshgrid(np.arange(columns), np.arange(n_girth), indexing="ij")
    order = [(j, k), (j + 1, k), (j + 1, k + 1), (j, k + 1)]  # port -> starboard, then up
    if outward > 0:
        order = order[::-1]
    return np.stack([grid[a, b] for a, b in order], axis=-2).reshape(-1, 4, 3)


def _clean_panels(corners: np.ndarray, name: str) -> PanelMesh:
    vertices, index = _merge_vertices(corners.reshape(-1, 3), 0.0)
    return _clean(vertices, index.reshape(-1, 4), name)


# ====================================================================== STL surfaces
def mesh_from_stl(source, draft_m: float, *, trim_rad: float = 0.0, lpp_m: float | None = None,
                  x_ap_m: float = 0.0, name: str = "stl hull") -> PanelMesh:
    """The part of a closed triangulated hull below a waterline, as panels.

    The mesh is in ship axes (``x`` forward, ``y`` to port, ``z`` up from the base line; see
    :meth:`solver.hull.TriangleMesh.in_ship_axes`), floating at draft ``T`` amidships
    ``x_mid = x_ap + lpp/2`` with trim ``theta`` (positive bow-down): the waterplane is
    ``z = T + (x - x_mid) tan(theta)``.  The result is in earth axes at rest: the hull turned
    by ``theta`` about the transverse axis through ``(x_mid, 0, T)`` so that the waterplane is
    ``z = 0``, with ``x`` from the AP (``x_ship - x_ap`` at zero trim).  Triangles cut by the
    waterplane are clipped (leaving a quadrilateral or a triangle); the crossing point of an
    edge is computed once for both triangles sharing it, so the result stays watertight.

    Parameters
    ----------
    source : TriangleMesh, path or bytes
        The hull surface, or an STL file (:func:`solver.hull.read_stl`).
    draft_m : float
        Draft amidships, m above the base line.
    trim_rad : float
        Trim, rad, positive bow-down.
    lpp_m : float, optional
        Length between perpendiculars, m (places amidships; needed with a trim).  Default:
        from the AP to the forward end of the mesh.
    x_ap_m : float
        Mesh ``x`` of the aft perpendicular, m.
    name : str

    Returns
    -------
    PanelMesh
        Outward normals (a mesh with inward ones is turned round).

    Raises
    ------
    InputError
        ``draft_m`` when the waterline misses the hull, ``mesh`` when the part below it is
        not closed.
    """
    from solver.hull.stl import TriangleMesh, read_stl

    mesh = source if isinstance(source, TriangleMesh) else read_stl(source)
    draft = positive(draft_m, "draft_m")
    trim = finite_number(trim_rad, "trim_rad")
    if abs(trim) >= 0.5 * math.pi:
        raise InputError("trim_rad", f"must lie between -pi/2 and pi/2 (got {trim})")
    x_ap = finite_number(x_ap_m, "x_ap_m")
    if lpp_m is None and trim != 0.0:
        raise InputError("lpp_m", "is needed with a trim: it places amidships")
    lpp = (float(mesh.vertices[:, 0].max()) - x_ap) if lpp_m is None else positive(lpp_m,
                                                                                 "lpp_m")
    x_mid = x_ap + 0.5 * lpp
    forward = np.array([math.cos(trim), 0.0, math.sin(trim)])
    up = np.array([-math.sin(trim), 0.0, math.cos(trim)])
    relative = mesh.vertices - np.array([x_mid, 0.0, draft])
    earth = np.stack([relative @ forward + 0.5 * lpp, relative[:, 1], relative @ up], axis=1)
    height = earth[:, 2]
    if height.min() >= 0.0:
        raise InputError("draft_m", f"the waterline (draft {draft:g} m) lies at or below the "
                         "lowest point of the mesh: nothing is submerged")
    if height.max() <= 0.0:
        raise InputError("draft_m", f"the waterline (draft {draft:g} m) lies at or above the "
                         "highest point of the mesh: the waterline must cut the hull")
    corners = _clip_below(earth, mesh.faces)
    if corners.shape[0] == 0:
        raise InputError("draft_m", "no triangle lies below the waterline")
    result = _clean_panels(corners, name)
    if result.volume < 0.0:
        result = result.flipped()
    if not result.is_watertight_below(0.0):
        n_open = int((result._edges[1] != 1).sum())
        raise InputError("mesh", f"the surface below the waterline is not closed: {n_open} "
                         "edges are open or shared by more than two faces away from z = 0")
    return result


def _clip_below(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Panels (k, 4, 3) of the triangles' parts with ``z <= 0``."""
    h = vertices[:, 2]
    above = h[faces] > 0.0
    n_above = above.sum(axis=1)
    in_plane = (h[faces] == 0.0).all(axis=1)  # a deck lying on the waterplane is not wetted
    keep_all = faces[(n_above == 0) & ~in_plane]
    out = [np.concatenate([vertices[keep_all], vertices[keep_all[:, 2:3]]], axis=1)]

    def crossing(a, b):
        lo, hi = np.minimum(a, b), np.maximum(a, b)  # one computation per shared edge
        t = h[lo] / (h[lo] - h[hi])
        p = vertices[lo] + t[:, None] * (vertices[hi] - vertices[lo])
        p[:, 2] = 0.0
        return p

    for count in (1, 2):
        tri = faces[n_above == count]
        if tri.size == 0:
            continue
        flag = above[n_above == count]
        # Rotate each triangle so that the lone vertex (above for 1, below for 2) comes first.
        lone = np.argmax(flag if count == 1 else ~flag, axis=1)
        rows = np.arange(tri.shape[0])[:, None]
        tri = tri[rows, (lone[:, None] + np.arange(3)[None, :]) % 3]
        a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
        if count == 1:   # a above: keep the quadrilateral P_ab, b, c, P_ca
            quad = np.stack([crossing(a, b), vertices[b], vertices[c], crossing(c, a)], axis=1)
        else:            # b and c above: keep the triangle a, P_ab, P_ca
            quad = np.stack([vertices[a], crossing(a, b), crossing(c, a), crossing(c, a)],
                            axis=1)
        out.append(quad)
    return np.concatenate(out)
