"""Rigid-body motions of one or more floating bodies in regular waves
(Yuan, Incecik & Day 2014 eq 35-36, 42).

Mass properties (:class:`RigidBody`)
------------------------------------
A body of mass ``m`` with its centre of gravity ``G`` and its inertia tensor about ``G``,

    ``I_G = [[m r44^2, -I_xy, -I_xz], [-I_xy, m r55^2, -I_yz], [-I_xz, -I_yz, m r66^2]]``

(radii of gyration ``r44, r55, r66`` about axes through ``G`` parallel to ``x, y, z``; products
of inertia ``I_xy = int (x - x_G)(y - y_G) dm`` etc.), moving in the six rigid-body modes about
its reference point ``c`` (:data:`solver.panel.mesh.RIGID_BODY_DOFS`: translations of ``c``
and small rotations about axes through ``c``).  With ``r = G - c`` and ``[r]x`` the matrix of
``r x .``, the generalised mass matrix is (the rigid-body mass matrix of e.g. Fossen 2011,
"Handbook of marine craft hydrodynamics and motion control", ch. 3; Capytaine's
``compute_rigid_body_inertia`` has the same layout)

    ``M = [[m 1, -m [r]x], [m [r]x, I_G + m (|r|^2 1 - r r^T)]]``.

Hydrostatic restoring (:func:`hydrostatic_stiffness`)
-----------------------------------------------------
The linear restoring of a freely floating body about ``c`` (the hydrostatic coefficients
``C(i,j)`` of the WAMIT User Manual, written to its ``.hst`` file; Capytaine 3.0
``FloatingBody.each_hydrostatic_stiffness``, which it matches to round-off on the same mesh),
with ``V``, ``B`` the displaced volume and its centroid,
``A_wp`` the waterplane and coordinates relative to ``c``:

    ``C33 = rho g A_wp``
    ``C34 = C43 = rho g int (y - y_c) dA``,   ``C35 = C53 = -rho g int (x - x_c) dA``
    ``C44 = rho g [int (y - y_c)^2 dA + V (z_B - z_c)] - m g (z_G - z_c)``
    ``C55 = rho g [int (x - x_c)^2 dA + V (z_B - z_c)] - m g (z_G - z_c)``
    ``C45 = C54 = -rho g int (x - x_c)(y - y_c) dA``
    ``C46 = -rho g V (x_B - x_c) + m g (x_G - x_c)``,  ``C56 = -rho g V (y_B - y_c) + m g
    (y_G - y_c)``

and all others zero.  ``C46`` and ``C56`` (the roll and pitch moments of the weight and the
buoyancy turned by a yaw) have no transposed partners: the matrix is not symmetric unless
``G`` and ``B`` lie on one vertical (equilibrium).  The waterplane integrals come exactly from
the wetted surface (closed by the waterplane) by the divergence theorem: for ``f(x, y)``,
``oint f n_z dS = 0`` over the closed surface, so ``int_wp f dA = -sum_panels int f n_z dS``,
integrated on each flat panel by the edge-midpoint rule (exact for quadratics,
:meth:`solver.panel.mesh.PanelMesh.integrate_quadratic`); ``V`` and ``B`` come from
:attr:`~solver.panel.mesh.PanelMesh.volume` and
:attr:`~solver.panel.mesh.PanelMesh.center_of_buoyancy` (also exact).

Motions (:func:`solve_motions`)
-------------------------------
With the time dependence ``exp(-i omega t)`` of :mod:`solver.panel.coefficients`, the coupled
equations of all bodies (Yuan, Incecik & Day 2014 eq 35-36; the paper's ``+ i omega B`` belongs to
``exp(+i omega t)``) are, for ``n = 6 nb`` modes,

    ``[-omega^2 (M + M_add + A(omega)) - i omega (B(omega) + B_add + B_v(omega)) + C + C_add]
    eta = F_exc(omega, beta)``

with ``M`` and ``C`` block-diagonal (one 6 x 6 block per body), ``A`` and ``B`` the full
``n x n`` hydrodynamic matrices with the interaction blocks ``A^ab``, ``B^ab`` (eq 29-32),
``M_add``, ``B_add``, ``C_add`` additional inertia, damping and restoring (Yuan, Incecik & Day 2014
Table 3: model set-up corrections; moorings, springs; given dimensional), and ``B_v`` an equivalent
linear viscous roll damping set from a fraction ``kappa`` of the critical roll damping
(Yuan, Incecik & Day 2014 eq 42):

    ``kappa = (B44 + B44v) / (2 sqrt((I44 + A44) C44))``   ->
    ``B44v(omega) = 2 kappa sqrt((I44 + A44(omega)) C44) - B44(omega)``

per body and frequency, where ``I44``, ``C44`` include the additional inertia and restoring,
and ``B44`` the radiation damping plus the additional damping; ``B44v`` is never negative
(where the radiation damping alone exceeds the requested fraction, ``B44v = 0`` and a warning
is given).  Restrained modes (a model held in surge, sway and yaw) are removed from the system
and their motions are zero.  The system is solved for all frequencies and headings at once
(batched ``numpy.linalg.solve``).  RAOs are per unit wave amplitude: m/m for translations,
rad/m for rotations; the phase is that of the motion relative to the incident wave elevation
at the origin of the earth axes (the motion lags the crest there by ``arg(eta)``).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from solver.constants import GRAVITY_M_S2, MAX_LENGTH_M, SEAWATER_DENSITY_KG_M3
from solver.errors import InputError, PhysicsError
from solver.panel.coefficients import WaveCoefficients
from solver.panel.mesh import RIGID_BODY_DOFS, PanelMesh
from solver.validation import finite_vector, non_negative, positive, vector_in_range

_ROLL = RIGID_BODY_DOFS.index("roll")
_SINGULAR = 1e-12  # smallest singular value / largest of the equilibrated impedance


def _three(value, name: str) -> np.ndarray:
    vector = finite_vector(value, name)
    if vector.shape != (3,):
        raise InputError(name, f"must be three numbers (got {vector.size})")
    return vector


def _cross_matrix(r: np.ndarray) -> np.ndarray:
    """``[r]x`` such that ``[r]x v = r x v``."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


# ====================================================================== mass properties
@dataclass(frozen=True, eq=False)
class RigidBody:
    """Mass properties of a rigid body and the reference point of its modes.

    Parameters
    ----------
    mass_kg : float
        Mass ``m``, kg (> 0).  :meth:`from_displacement` and :meth:`floating` default it to
        ``rho V``.
    center_of_gravity_m : sequence of 3 floats
        ``G = (x_G, y_G, z_G)`` in earth axes at rest, m.
    radii_of_gyration_m : sequence of 3 floats
        ``(r44, r55, r66)`` about axes through ``G`` parallel to ``x``, ``y``, ``z``, m (>= 0).
    reference_point_m : sequence of 3 floats
        Centre ``c`` of the rotational modes (must be the one the wave coefficients were
        computed about), m; default the origin.
    products_of_inertia_kg_m2 : sequence of 3 floats
        ``(I_xy, I_xz, I_yz) = int ((x - x_G)(y - y_G), (x - x_G)(z - z_G), (y - y_G)(z - z_G))
        dm``, kg m^2; default zero (a body symmetric about its centre plane, with principal
        axes along ``x``, ``y``, ``z``).
    name : str
    """

    mass_kg: float
    center_of_gravity_m: np.ndarray
    radii_of_gyration_m: np.ndarray
    reference_point_m: np.ndarray = (0.0, 0.0, 0.0)
    products_of_inertia_kg_m2: np.ndarray = (0.0, 0.0, 0.0)
    name: str = "body"

    def __post_init__(self):
        object.__setattr__(self, "mass_kg", positive(self.mass_kg, "mass_kg"))
        for field in ("center_of_gravity_m", "radii_of_gyration_m", "reference_point_m",
                      "products_of_inertia_kg_m2"):
            object.__setattr__(self, field, _three(getattr(self, field), field))
        negative = np.flatnonzero(self.radii_of_gyration_m < 0.0)
        if negative.size:
            raise InputError(f"radii_of_gyration_m[{negative[0]}]", "must not be negative")
        for field in ("center_of_gravity_m", "radii_of_gyration_m", "reference_point_m"):
            vector_in_range(getattr(self, field), field, -MAX_LENGTH_M, MAX_LENGTH_M,
                            unit=" m")
        object.__setattr__(self, "name", str(self.name))
        tensor = self.inertia_tensor_kg_m2
        lowest = float(np.linalg.eigvalsh(tensor).min())
        if lowest < -1e-9 * max(float(np.abs(tensor).max()), 1e-300):
            raise PhysicsError("products_of_inertia_kg_m2",
                               "give an inertia tensor that is not positive semi-definite "
                               f"(lowest principal moment {lowest:.4g} kg m^2)")

    @classmethod
    def from_displacement(cls, volume_m3: float, center_of_gravity_m, radii_of_gyration_m, *,
                          rho_kg_m3: float = SEAWATER_DENSITY_KG_M3, mass_kg: float | None = None,
                          reference_point_m=(0.0, 0.0, 0.0),
                          products_of_inertia_kg_m2=(0.0, 0.0, 0.0),
                          name: str = "body") -> RigidBody:
        """A body of displaced volume ``V``: mass ``rho V`` unless ``mass_kg`` is given.

        Parameters
        ----------
        volume_m3 : float
            Displaced volume ``V``, m^3.
        rho_kg_m3 : float
            Water density, kg/m^3.
        mass_kg : float, optional
            Mass, kg, when it differs from the displacement (a model on springs, a restrained
            body).
        center_of_gravity_m, radii_of_gyration_m, reference_point_m,
        products_of_inertia_kg_m2, name
            As for the class.
        """
        volume = positive(volume_m3, "volume_m3")
        rho = positive(rho_kg_m3, "rho_kg_m3")
        mass = rho * volume if mass_kg is None else mass_kg
        return cls(mass, center_of_gravity_m, radii_of_gyration_m, reference_point_m,
                   products_of_inertia_kg_m2, name)

    @classmethod
    def floating(cls, mesh: PanelMesh, center_of_gravity_m, radii_of_gyration_m, *,
                 rho_kg_m3: float = SEAWATER_DENSITY_KG_M3, mass_kg: float | None = None,
                 reference_point_m=(0.0, 0.0, 0.0), products_of_inertia_kg_m2=(0.0, 0.0, 0.0),
                 name: str | None = None) -> RigidBody:
        """A body whose displacement is the volume enclosed by its wetted mesh (one body)."""
        if not isinstance(mesh, PanelMesh):
            raise InputError("mesh", "must be a PanelMesh")
        if mesh.n_bodies != 1:
            raise InputError("mesh", f"must hold one body (got {mesh.n_bodies}); use "
                             "mesh.body(i)")
        return cls.from_displacement(mesh.volume, center_of_gravity_m, radii_of_gyration_m,
                                     rho_kg_m3=rho_kg_m3, mass_kg=mass_kg,
                                     reference_point_m=reference_point_m,
                                     products_of_inertia_kg_m2=products_of_inertia_kg_m2,
                                     name=mesh.name if name is None else name)

    @property
    def inertia_tensor_kg_m2(self) -> np.ndarray:
        """Inertia tensor ``I_G`` about the centre of gravity (module notes), kg m^2."""
        m = self.mass_kg
        r44, r55, r66 = self.radii_of_gyration_m
        ixy, ixz, iyz = self.products_of_inertia_kg_m2
        return np.array([[m * r44 ** 2, -ixy, -ixz],
                         [-ixy, m * r55 ** 2, -iyz],
                         [-ixz, -iyz, m * r66 ** 2]])

    def mass_matrix(self) -> np.ndarray:
        """Generalised 6 x 6 mass matrix about the reference point (module notes).

        Returns
        -------
        ndarray, shape (6, 6)
            kg, kg m, kg m^2 (rows: modes ``i``; columns: accelerations of modes ``j``).
        """
        m = self.mass_kg
        r = self.center_of_gravity_m - self.reference_point_m
        cross = _cross_matrix(r)
        out = np.zeros((6, 6))
        out[:3, :3] = m * np.eye(3)
        out[:3, 3:] = -m * cross
        out[3:, :3] = m * cross
        out[3:, 3:] = self.inertia_tensor_kg_m2 + m * (r @ r * np.eye(3) - np.outer(r, r))
        return out


# ====================================================================== hydrostatics
def waterplane_moments(mesh: PanelMesh, reference_point_m=(0.0, 0.0, 0.0)) -> dict:
    """Area moments of the waterplane enclosed by a wetted mesh, exactly (module notes).

    Parameters
    ----------
    mesh : PanelMesh
        Wetted surface of one body, closed by the waterplane ``z = 0`` (panels lying in
        ``z = 0``, such as an interior lid, are left out).
    reference_point_m : sequence of 3 floats
        ``c``; moments are about its vertical.

    Returns
    -------
    dict
        ``area_m2``: ``A_wp``; ``x_m3``, ``y_m3``: ``int (x - x_c) dA``, ``int (y - y_c) dA``;
        ``xx_m4``, ``yy_m4``, ``xy_m4``: ``int (x - x_c)^2 dA``, ``int (y - y_c)^2 dA``,
        ``int (x - x_c)(y - y_c) dA``.
    """
    c = _three(reference_point_m, "reference_point_m")
    wet = _wetted(mesh)
    nz = wet.normals[:, 2]

    def integral(function):
        return float(-(wet.integrate_quadratic(function) * nz).sum())

    return {
        "area_m2": float(-(nz * wet.areas).sum()),
        "x_m3": float(-(nz * wet.areas * (wet.centroids[:, 0] - c[0])).sum()),
        "y_m3": float(-(nz * wet.areas * (wet.centroids[:, 1] - c[1])).sum()),
        "xx_m4": integral(lambda p: (p[..., 0] - c[0]) ** 2),
        "yy_m4": integral(lambda p: (p[..., 1] - c[1]) ** 2),
        "xy_m4": integral(lambda p: (p[..., 0] - c[0]) * (p[..., 1] - c[1])),
    }


def _wetted(mesh: PanelMesh) -> PanelMesh:
    """The mesh without panels lying in ``z = 0``, checked to enclose a volume."""
    if not isinstance(mesh, PanelMesh):
        raise InputError("mesh", "must be a PanelMesh")
    if mesh.n_bodies != 1:
        raise InputError("mesh", f"must hold one body (got {mesh.n_bodies}); use mesh.body(i)")
    tol = 1e-9 * mesh.extent
    in_plane = (np.abs(mesh.corners[:, :, 2]) <= tol).all(axis=1)
    if in_plane.all():
        raise InputError("mesh", "has no panels below the waterplane z = 0")
    if (mesh.vertices[:, 2] > tol).any():
        raise InputError("mesh", "must be the wetted surface, below the waterplane z = 0 "
                         f"(a vertex lies at z = {float(mesh.vertices[:, 2].max()):.4g} m)")
    wet = mesh if not in_plane.any() else PanelMesh.from_panels(mesh.corners[~in_plane],
                                                                name=mesh.name)
    volumes = wet.volume_components
    # an open mesh or inward normals spread the three volumes by O(1); flat projections of
    # warped panels (Hess & Smith) leave small gaps: 1.5e-3 on a 72-panel Wigley hull
    if wet.volume <= 0.0 or np.ptp(volumes) > VOLUME_SPREAD * abs(wet.volume):
        raise InputError("mesh", "must be closed by the waterplane z = 0 with outward normals "
                         f"(its divergence-theorem volumes are {np.round(volumes, 6).tolist()} "
                         "m^3)")
    return wet


VOLUME_SPREAD = 1e-2
"""Largest relative spread of a wetted mesh's three divergence-theorem volumes accepted."""


def hydrostatic_stiffness(mesh: PanelMesh, body: RigidBody, *,
                          rho_kg_m3: float = SEAWATER_DENSITY_KG_M3,
                          gravity_m_s2: float = GRAVITY_M_S2) -> np.ndarray:
    """Linear hydrostatic and gravitational restoring matrix of a floating body (module notes).

    Parameters
    ----------
    mesh : PanelMesh
        Wetted surface of the body at rest, closed by the waterplane ``z = 0``, outward
        normals (one body).
    body : RigidBody
        Mass, centre of gravity and reference point ``c``.
    rho_kg_m3 : float
        Water density, kg/m^3.
    gravity_m_s2 : float
        m/s^2.

    Returns
    -------
    ndarray, shape (6, 6)
        ``C_ij``, the force (moment) in mode ``i`` per unit displacement (rotation) in mode
        ``j`` with the sign of a restoring stiffness: N/m, N/rad, N m/m, N m/rad.
    """
    if not isinstance(body, RigidBody):
        raise InputError("body", "must be a RigidBody")
    rho = positive(rho_kg_m3, "rho_kg_m3")
    g = positive(gravity_m_s2, "gravity_m_s2")
    wet = _wetted(mesh)
    c = body.reference_point_m
    wp = waterplane_moments(wet, c)
    volume = wet.volume
    b = wet.center_of_buoyancy - c
    gc = body.center_of_gravity_m - c
    m = body.mass_kg
    out = np.zeros((6, 6))
    out[2, 2] = rho * g * wp["area_m2"]
    out[2, 3] = out[3, 2] = rho * g * wp["y_m3"]
    out[2, 4] = out[4, 2] = -rho * g * wp["x_m3"]
    out[3, 3] = rho * g * (wp["yy_m4"] + volume * b[2]) - m * g * gc[2]
    out[4, 4] = rho * g * (wp["xx_m4"] + volume * b[2]) - m * g * gc[2]
    out[3, 4] = out[4, 3] = -rho * g * wp["xy_m4"]
    out[3, 5] = -rho * g * volume * b[0] + m * g * gc[0]
    out[4, 5] = -rho * g * volume * b[1] + m * g * gc[1]
    return out


# ====================================================================== motions
@dataclass(frozen=True, eq=False)
class MotionResponse:
    """Response amplitude operators of a set of bodies and the matrices that produced them.

    Attributes
    ----------
    omega : ndarray, shape (nw,)
        (Encounter) frequencies, rad/s.
    headings : ndarray, shape (nh,)
        Wave directions ``beta``, rad.
    dofs : tuple of str
        Mode labels (as the wave coefficients'), length ``n``.
    body_names : tuple of str
    rao : ndarray of complex, shape (nw, nh, n)
        Motion per unit wave amplitude: m/m, rad/m; zero in restrained modes.
    free : ndarray of bool, shape (n,)
        Modes left free.
    mass_matrix : ndarray, shape (n, n)
        Block-diagonal rigid-body mass ``M``, kg, kg m, kg m^2.
    hydrostatic_stiffness : ndarray, shape (n, n)
        Block-diagonal restoring ``C``.
    additional_mass, additional_damping : ndarray, shape (nw, n, n)
        ``M_add``, ``B_add`` (``B_add`` without the viscous roll damping).
    additional_stiffness : ndarray, shape (nw, n, n)
        ``C_add``.
    roll_viscous_damping : ndarray, shape (nw, nb)
        ``B44v`` of each body from its roll damping fraction (0 without), kg m^2/s.
    roll_damping_fraction : ndarray, shape (nb,)
        Requested ``kappa`` (NaN where none).
    bodies : tuple of RigidBody
    """

    omega: np.ndarray
    headings: np.ndarray
    dofs: tuple[str, ...]
    body_names: tuple[str, ...]
    rao: np.ndarray
    free: np.ndarray
    mass_matrix: np.ndarray
    hydrostatic_stiffness: np.ndarray
    additional_mass: np.ndarray
    additional_damping: np.ndarray
    additional_stiffness: np.ndarray
    roll_viscous_damping: np.ndarray
    roll_damping_fraction: np.ndarray
    bodies: tuple[RigidBody, ...]

    @property
    def restrained(self) -> tuple[str, ...]:
        """Labels of the restrained modes."""
        return tuple(d for d, f in zip(self.dofs, self.free, strict=True) if not f)

    @property
    def amplitude(self) -> np.ndarray:
        """``|RAO|``, shape (nw, nh, n): m/m, rad/m."""
        return np.abs(self.rao)

    @property
    def phase_deg(self) -> np.ndarray:
        """``arg(RAO)`` in degrees, shape (nw, nh, n): the lag of the motion behind the
        incident wave crest at the origin (``exp(-i omega t)``)."""
        return np.degrees(np.angle(self.rao))

    def index(self, dof: str) -> int:
        """Position of a mode label in :attr:`dofs`."""
        try:
            return self.dofs.index(dof)
        except ValueError:
            raise InputError("dof", f"must be one of {list(self.dofs)} (got {dof!r})") from None


def solve_motions(coefficients: WaveCoefficients, bodies, *, mesh: PanelMesh | None = None,
                  hydrostatic_stiffness_matrix=None, restrained: Sequence[str] = (),
                  additional_mass=None, additional_damping=None, additional_stiffness=None,
                  roll_damping_fraction=None) -> MotionResponse:
    """Coupled rigid-body motions in regular waves
    (Yuan, Incecik & Day 2014 eq 35-36; module notes).

    ``[-omega^2 (M + M_add + A) - i omega (B + B_add + B_v) + C + C_add] eta = F_exc``, solved
    for every frequency and heading at once, restrained modes removed.

    Parameters
    ----------
    coefficients : WaveCoefficients
        Added mass, damping and excitation of the ``nb`` bodies.
    bodies : RigidBody or sequence of RigidBody
        Mass properties of each body, in the order of ``coefficients.body_names``; each
        body's reference point must be the one of the coefficients.
    mesh : PanelMesh, optional
        Wetted surface of all bodies (bodies in the same order), for the hydrostatic
        restoring (:func:`hydrostatic_stiffness`, with the coefficients' ``rho`` and ``g``).
    hydrostatic_stiffness_matrix : array_like, shape (n, n), optional
        The restoring ``C`` itself, instead of ``mesh`` (e.g. of a submerged or moored body).
        One of ``mesh`` and this is required.
    restrained : sequence of str
        Labels (of ``coefficients.dofs``) of the modes held fixed.
    additional_mass, additional_damping, additional_stiffness : optional
        ``M_add`` (kg, kg m, kg m^2), ``B_add`` (kg/s, ...), ``C_add`` (N/m, ...): an array
        of shape (n, n) or (nw, n, n), or a mapping ``{body name: (6, 6) or (nw, 6, 6)}`` of
        each body's own block.
    roll_damping_fraction : float, sequence or mapping, optional
        ``kappa`` of Yuan, Incecik & Day 2014 eq 42 (>= 0): one number for every body, one per body
        (None for none), or ``{body name: kappa}``.

    Returns
    -------
    MotionResponse

    Raises
    ------
    InputError
        Inconsistent shapes, labels or reference points.
    PhysicsError
        A free mode with neither inertia, damping nor restoring (the equations are singular
        at some frequency); a roll damping fraction on a body without positive roll inertia
        and restoring.
    """
    if not isinstance(coefficients, WaveCoefficients):
        raise InputError("coefficients", "must be a WaveCoefficients")
    co = coefficients
    nw, nh, n, nb = co.omega.size, co.headings.size, len(co.dofs), len(co.body_names)
    body_list = _bodies(bodies, co)
    mass = _block_diagonal([b.mass_matrix() for b in body_list])
    stiffness = _stiffness(co, body_list, mesh, hydrostatic_stiffness_matrix)
    m_add = _additional(additional_mass, "additional_mass", co)
    b_add = _additional(additional_damping, "additional_damping", co)
    c_add = _additional(additional_stiffness, "additional_stiffness", co)
    free = _free(restrained, co)

    omega = co.omega[:, None, None]
    inertia = mass[None] + m_add + co.added_mass
    damping = co.damping + b_add
    kappa, viscous = _roll_damping(roll_damping_fraction, co, free, inertia, damping,
                                   stiffness[None] + c_add)
    rolls = 6 * np.arange(nb) + _ROLL
    damping = damping.copy()
    damping[:, rolls, rolls] += viscous
    impedance = -omega ** 2 * inertia - 1j * omega * damping + stiffness[None] + c_add

    keep = np.flatnonzero(free)
    rao = np.zeros((nw, nh, n), dtype=complex)
    if keep.size:
        z = impedance[:, keep[:, None], keep[None, :]]
        _check_regular(z, co, keep)
        force = co.excitation[:, :, keep]
        rao[:, :, keep] = np.linalg.solve(z[:, None], force[..., None])[..., 0]
    if not np.isfinite(rao).all():
        raise PhysicsError("motions", "the motion equations gave non-finite motions")
    return MotionResponse(
        omega=co.omega, headings=co.headings, dofs=co.dofs, body_names=co.body_names, rao=rao,
        free=free, mass_matrix=mass, hydrostatic_stiffness=stiffness,
        additional_mass=np.broadcast_to(m_add, (nw, n, n)).copy(),
        additional_damping=np.broadcast_to(b_add, (nw, n, n)).copy(),
        additional_stiffness=np.broadcast_to(c_add, (nw, n, n)).copy(),
        roll_viscous_damping=viscous, roll_damping_fraction=kappa, bodies=tuple(body_list))


def _bodies(bodies, co: WaveCoefficients) -> list[RigidBody]:
    body_list = [bodies] if isinstance(bodies, RigidBody) else list(bodies)
    if len(body_list) != len(co.body_names) or \
            not all(isinstance(b, RigidBody) for b in body_list):
        raise InputError("bodies", f"must give one RigidBody per body "
                         f"({len(co.body_names)}: {list(co.body_names)})")
    scale = max(1.0, float(np.abs(co.reference_points).max()))
    for i, (body, ref) in enumerate(zip(body_list, co.reference_points, strict=True)):
        if np.abs(body.reference_point_m - ref).max() > 1e-9 * scale:
            raise InputError(f"bodies[{i}].reference_point_m",
                             f"must be the reference point of the wave coefficients "
                             f"{np.asarray(ref).tolist()} m (got "
                             f"{body.reference_point_m.tolist()})")
    return body_list


def _block_diagonal(blocks: list[np.ndarray]) -> np.ndarray:
    n = 6 * len(blocks)
    out = np.zeros((n, n))
    for b, block in enumerate(blocks):
        out[6 * b:6 * b + 6, 6 * b:6 * b + 6] = block
    return out


def _stiffness(co: WaveCoefficients, bodies: list[RigidBody], mesh, matrix) -> np.ndarray:
    n = len(co.dofs)
    if matrix is not None:
        if mesh is not None:
            raise InputError("hydrostatic_stiffness_matrix", "give it or mesh, not both")
        out = _matrix(matrix, "hydrostatic_stiffness_matrix", (n, n))
        return out
    if mesh is None:
        raise InputError("mesh", "is needed for the hydrostatic restoring (or give "
                         "hydrostatic_stiffness_matrix)")
    if not isinstance(mesh, PanelMesh) or mesh.n_bodies != len(bodies):
        raise InputError("mesh", f"must be a PanelMesh of the {len(bodies)} bodies")
    blocks = []
    for b, body in enumerate(bodies):
        single = mesh if mesh.n_bodies == 1 else mesh.body(b)
        try:
            blocks.append(hydrostatic_stiffness(single, body, rho_kg_m3=co.rho,
                                                gravity_m_s2=co.gravity))
        except (InputError, PhysicsError) as exc:
            raise exc.prefixed(f"mesh.body({b})") from None
    return _block_diagonal(blocks)


def _matrix(value, name: str, shape: tuple[int, ...]) -> np.ndarray:
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(name, "must be an array of numbers") from exc
    if array.shape != shape:
        raise InputError(name, f"must have shape {shape} (got {array.shape})")
    if not np.isfinite(array).all():
        raise InputError(name, "must be finite")
    return array


def _additional(value, name: str, co: WaveCoefficients) -> np.ndarray:
    """An additional matrix as shape (1, n, n) or (nw, n, n)."""
    nw, n = co.omega.size, len(co.dofs)
    if value is None:
        return np.zeros((1, n, n))
    if isinstance(value, Mapping):
        out = np.zeros((nw, n, n))
        for key, block in value.items():
            if key not in co.body_names:
                raise InputError(name, f"names a body that does not exist: {key!r} (bodies: "
                                 f"{list(co.body_names)})")
            b = co.body_names.index(key)
            array = np.asarray(block, dtype=float)
            shape = (6, 6) if array.ndim == 2 else (nw, 6, 6)
            out[:, 6 * b:6 * b + 6, 6 * b:6 * b + 6] = _matrix(array, f"{name}[{key!r}]", shape)
        return out
    array = np.asarray(value, dtype=float)
    if array.ndim == 2:
        return _matrix(array, name, (n, n))[None]
    return _matrix(array, name, (nw, n, n))


def _free(restrained, co: WaveCoefficients) -> np.ndarray:
    if isinstance(restrained, str):
        restrained = (restrained,)
    free = np.ones(len(co.dofs), dtype=bool)
    for label in restrained:
        if label not in co.dofs:
            raise InputError("restrained", f"names a mode that does not exist: {label!r} "
                             f"(modes: {list(co.dofs)})")
        free[co.dofs.index(label)] = False
    return free


def _roll_damping(fraction, co: WaveCoefficients, free, inertia, damping, stiffness):
    """Requested fractions (nb,) and the viscous roll damping ``B44v`` (nw, nb), eq 42."""
    nw, nb = co.omega.size, len(co.body_names)
    kappa = np.full(nb, np.nan)
    if fraction is None:
        return kappa, np.zeros((nw, nb))
    if isinstance(fraction, Mapping):
        for key, value in fraction.items():
            if key not in co.body_names:
                raise InputError("roll_damping_fraction", f"names a body that does not exist: "
                                 f"{key!r} (bodies: {list(co.body_names)})")
            if value is not None:
                kappa[co.body_names.index(key)] = non_negative(
                    value, f"roll_damping_fraction[{key!r}]")
    elif isinstance(fraction, Sequence | np.ndarray) and not isinstance(fraction, str):
        values = list(fraction)
        if len(values) != nb:
            raise InputError("roll_damping_fraction", f"must give one value per body ({nb})")
        for b, value in enumerate(values):
            if value is not None:
                kappa[b] = non_negative(value, f"roll_damping_fraction[{b}]")
    else:
        kappa[:] = non_negative(fraction, "roll_damping_fraction")
    viscous = np.zeros((nw, nb))
    for b in np.flatnonzero(np.isfinite(kappa)):
        i = 6 * b + _ROLL
        name = co.body_names[b]
        if not free[i]:
            raise InputError("roll_damping_fraction", f"is given for body {name!r} whose roll "
                             "is restrained")
        i44 = inertia[:, i, i]
        c44 = np.broadcast_to(stiffness[:, i, i], (nw,))
        if (i44 <= 0.0).any() or (c44 <= 0.0).any():
            raise PhysicsError("roll_damping_fraction",
                               f"needs a positive roll inertia and restoring of body {name!r} "
                               f"(I44 + A44 >= {float(i44.min()):.4g} kg m^2, C44 = "
                               f"{float(c44.min()):.4g} N m/rad): no critical damping")
        needed = 2.0 * kappa[b] * np.sqrt(i44 * c44) - damping[:, i, i]
        if (needed < 0.0).any():
            worst = int(np.argmin(needed))
            warnings.warn(
                f"roll_damping_fraction: the roll damping of body {name!r} already exceeds "
                f"{kappa[b]:g} of critical at {int((needed < 0.0).sum())} frequencies "
                f"(e.g. omega = {co.omega[worst]:.4g} rad/s); no viscous damping added there",
                RuntimeWarning, stacklevel=3)
        viscous[:, b] = np.maximum(needed, 0.0)
    return kappa, viscous


def _check_regular(z: np.ndarray, co: WaveCoefficients, keep: np.ndarray) -> None:
    """Refuse frequencies where the (reduced) impedance is singular, naming the modes."""
    scaled = np.abs(z)
    rows = scaled.max(axis=2)
    with np.errstate(divide="ignore", invalid="ignore"):
        eq = z / np.where(rows > 0.0, rows, 1.0)[:, :, None]
        cols = np.abs(eq).max(axis=1)
        eq = eq / np.where(cols > 0.0, cols, 1.0)[:, None, :]
    _, s, vh = np.linalg.svd(eq)
    ratio = s[:, -1] / np.maximum(s[:, 0], 1e-300)
    bad = (ratio < _SINGULAR) | (rows == 0.0).any(axis=1) | ~np.isfinite(ratio)
    if not bad.any():
        return
    w = int(np.flatnonzero(bad)[0])
    null = np.abs(vh[w, -1])
    modes = [co.dofs[keep[k]] for k in np.flatnonzero(null > 0.3 * null.max())]
    raise PhysicsError("motions", f"the motion equations are singular at omega = "
                       f"{co.omega[w]:.6g} rad/s ({int(bad.sum())} of {co.omega.size} "
                       f"frequencies): free mode(s) {modes} have no inertia, damping or "
                       "restoring to balance the wave force; restrain them or add mass, "
                       "damping or stiffness")


__all__ = ["MotionResponse", "RigidBody", "hydrostatic_stiffness", "solve_motions",
           "waterplane_moments"]

