"""3-D squat of one ship, and of two ships passing, by the Rankine source panel method.

The same question as :func:`solver.passing.encounter` (Gourlay 2009), answered with the 3-D
potential flow around both hulls instead of slender-body theory, so that close passing,
separations below a ship length and a short ship beside a long one can be computed and
compared with the slender-body answer.

The flow at one relative position
---------------------------------
Quasi-steady, as Gourlay 2009 section 3 justifies: at each relative position of the two hulls
the potential ``phi`` of the flow they make, moving through still water of depth ``h`` with
their velocities ``U_k`` (along ``x``), satisfies

- on each wetted hull ``S_k``: ``d phi / dn = U_k . n`` (Yuan, Incecik & Day 2014 eq 4-7 with the
  hull in steady translation instead of oscillation; ``n`` out of the hull);
- on the seabed ``z = -h``: ``d phi / dz = 0``; on the free surface ``z = 0``: the rigid lid
  ``d phi / dz = 0`` (the double body, the limit ``Fh -> 0`` of the free-surface condition),
  both by images (:mod:`solver.panel.layer`, the Green function exact at any distance).

``phi = sum_j S_ij sigma_j`` from source panels on both hulls (Yuan, Incecik & Day 2014 eq 38-41).
By linearity ``phi = phi^(1) + phi^(2)``, each the flow of one ship moving with the other at
rest beside it, so each ship's speed can carry its own shallow-water factor (below).

Pressure, force, sinkage
------------------------
The unsteady Bernoulli equation in the earth frame, ``p = -rho (d phi/dt + |grad phi|^2 / 2)``,
at a panel fixed on hull ``k`` (moving with ``U_k``):

    ``d phi / dt|_earth = D phi_i / Dt - U_k . grad phi``,

with ``D phi_i / Dt`` the rate of change of the potential at the panel as the relative
position changes, by second-order finite differences along the encounter (zero for a ship
alone).  For a ship alone this is the steady ``p = rho (U phi_x - |grad phi|^2 / 2)``.  The
velocity on the hull is the source sheet's on the fluid side (principal value plus
``-2 pi sigma n``).  Then ``Z = -sum p n_z A`` (up) and the bow-down moment about the LCF
``M = sum [(x - x_F) n_z - z n_x] p A`` in the ship's own axes, and the hydrostatic balance of
Gourlay 2009 eq 8-9 (:mod:`solver.squat.balance`): ``s_LCF = -Z / (rho g A_wp)``,
``theta = M / (rho g I_LCF)``, the waterplane of the section hull.

The shallow-water speed effect
------------------------------
The rigid lid has no free surface, so by itself it misses the growth of squat with the depth
Froude number that slender-body theory has (Tuck 1966: ``1 / sqrt(1 - Fh^2)``).  Far from the
hull, in shallow water, the linearised flow with a free surface satisfies
``(1 - Fh^2) phi_xx + phi_yy = 0`` (depth-averaged): the Prandtl-Glauert equation of subsonic
gas dynamics with ``Fh`` for the Mach number.  With ``eta = beta y``, ``beta = sqrt(1 -
Fh^2)``, it becomes Laplace's equation, and the slender ship's boundary condition gives (Tuck
1966) ``phi(x, y) = phi_0(x, beta y) / beta``: the rigid-lid (``Fh = 0``) field with its
amplitude raised by ``1 / beta`` and its lateral distances shortened by ``beta``.  Both are
applied here, to each ship's own part of the flow ``phi^(k)`` (the disturbance travels with
the ship that makes it; a moored ship makes none):

- amplitude: ``phi = phi^(1) / beta_1 + phi^(2) / beta_2`` before the pressure is formed
  (on the ship's own hull, ``y ~ 0``, this alone gives Tuck's sinkage for a slender ship);
- lateral distance: ship ``k``'s problem is solved with the other ship ``beta_k`` times the
  separation away (the far field is what couples the ships; the hulls keep their own 3-D
  shapes); makers with the same ``beta`` share the geometry.  The compressed separation is
  kept clear of contact (warned).

This keeps the 3-D near field of the double body and the shallow-water growth; it is a
low-``Fh`` approximation, less certain above ``Fh ~ 0.7`` (warned); the free-surface
elevation itself (the waves) is not modelled.  A linearised free surface in the ships' common
frame (Yuan, Incecik & Day 2014 eq 9 at ``omega = 0``) is not offered yet.

Against slender-body theory (measured, tests)
---------------------------------------------
A Wigley hull (L/B = 10) in h/T = 1.5: sinkage within 1.5 % of Tuck's; in deeper water the
3-D flow under the keel departs (+20 % at h/T = 3) and for full hulls the squeeze under the
keel adds sinkage as the gap narrows (Series 60 Cb 0.80: +1.5 % at h/T = 1.5, +6.5 % at 1.2).
Two Wigley hulls head-on a ship length apart: the histories within 2 % of Gourlay's (2009); 0.3 L
apart, +21 % (the near field).  Overtaking at U and U/2, the faster ship's excursion is 32 %
above Gourlay's (2009): its linear superposition leaves out the quadratic Bernoulli term (with the
cross term of the two flows) and each hull's flow around the other; without both
(``quadratic=False, mutual=False``) the two agree within 5 %.

Speed
-----
Each hull's own block of the system (its panels on its panels) does not change along the
encounter: it is built and factorised once (LU).  At each position only the two cross blocks
are built (mostly the logarithm of the far-field Green function) and the coupled system is
solved by block Gauss-Seidel iteration on the factorised blocks (a dense solve of the whole
system if that iteration does not converge), so a position costs two cross blocks and a few
triangular solves instead of a full factorisation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from solver.errors import InputError, PhysicsError
from solver.panel.layer import layer_influence
from solver.panel.mesh import PanelMesh, hull_mesh
from solver.passing.encounter import (
    KINDS,
    EncounterResult,
    EncounterShip,
    check_encounter_inputs,
    position_grid,
    ship_history,
    theory_warnings,
)
from solver.squat.balance import sinkage_from_force, trim_from_moment
from solver.squat.steady import SquatResult, check_ship_in_water, squat_result
from solver.squat.water import OpenWater, Water

DEFAULT_LENGTH_PANELS = 40
DEFAULT_GIRTH_PANELS = 8
DEFAULT_POSITIONS = 121
POSITION_EXTENT = 10.0
"""Positions out to this many ship lengths (or beta times the separation) each way: the
interaction there is below about 0.5 % of its peak (it decays like ``1 / x_cc^2``)."""
MAX_DEPTH_FROUDE = 0.9
"""Above this the Prandtl-Glauert factor (and the subcritical theory) does not hold."""
WARN_DEPTH_FROUDE = 0.7
GAUSS_SEIDEL_TOLERANCE = 1e-10
GAUSS_SEIDEL_ITERATIONS = 60
FREE_SURFACE_MODEL = ("rigid lid (double body) between the free surface and the seabed; "
                      "the shallow-water speed effect by the Prandtl-Glauert rule on each "
                      "ship's own flow: amplitude 1/sqrt(1 - Fh^2), separation times "
                      "sqrt(1 - Fh^2)")


MAX_PANELS_PER_HULL = 6000
"""Each hull's own block keeps about ``6 m^2`` doubles (potential, three velocities, the
system and its LU): 1.7 GB at this limit, two hulls 3.5 GB."""


@dataclass(frozen=True)
class MeshDensity:
    """Panels along the length and around each half girth of every hull."""

    n_length: int = DEFAULT_LENGTH_PANELS
    n_girth: int = DEFAULT_GIRTH_PANELS
    spacing: str = "cosine"

    @property
    def panels(self) -> int:
        """Panels of a hull without a transom (a transom adds its closing grid)."""
        return 2 * int(self.n_length) * int(self.n_girth)

    def check(self, field: str = "mesh") -> None:
        """Refuse a density beyond :data:`MAX_PANELS_PER_HULL`, with the memory it needs."""
        if self.panels > MAX_PANELS_PER_HULL:
            gigabytes = 6 * 8 * self.panels ** 2 / 1e9
            raise InputError(field, f"{self.panels} panels per hull (2 x {self.n_length} x "
                             f"{self.n_girth}) is more than this service holds: at most "
                             f"{MAX_PANELS_PER_HULL} per hull ({gigabytes:.1f} GB of matrices "
                             "per hull asked)")


@dataclass(frozen=True, eq=False)
class _Hull:
    """A meshed hull in its own axes, with its factorised self-influence block."""

    hull: object
    mesh: PanelMesh
    potential: np.ndarray          # (m, m) S
    velocity: np.ndarray           # (3, m, m) principal value
    system: np.ndarray             # (m, m) normal derivative with the jump (fluid side)
    lu: tuple                      # its LU factorisation

    @classmethod
    def build(cls, hull, density: MeshDensity, depth: float) -> _Hull:
        mesh = hull_mesh(hull, density.n_length, density.n_girth, spacing=density.spacing)
        influence = layer_influence(mesh, depth)
        system = influence.normal_derivative(side=1)
        lu = scipy.linalg.lu_factor(system, check_finite=False)
        return cls(hull, mesh, influence.potential, influence.velocity, system, lu)

    def placed(self, x_midships: float, y: float, heading: float) -> PanelMesh:
        """The mesh in earth axes: midships at ``x_midships``, centreline at ``y``, heading
        ``+1`` (along +x) or ``-1`` (along -x)."""
        v = np.array(self.mesh.vertices)
        mid = self.hull.submerged_midships_m
        v = np.column_stack([x_midships + heading * (v[:, 0] - mid), y + heading * v[:, 1],
                             v[:, 2]])
        return PanelMesh(v, self.mesh.faces, self.mesh.name)

    def surface_velocity(self, sigma: np.ndarray, heading: float = 1.0) -> np.ndarray:
        """Own-block velocity on the fluid side, (3, m, r) for densities (m, r), in earth axes
        for a hull heading ``+1`` (along +x, its own axes) or ``-1`` (turned about z)."""
        v = np.einsum("kij,jr->kir", self.velocity, sigma)
        v -= 2.0 * math.pi * self.mesh.normals.T[:, :, None] * sigma[None, :, :]
        v[:2] *= heading
        return v


def _prandtl_glauert(water: Water, speed: float) -> float:
    """``1 / beta = 1 / sqrt(1 - Fh^2)``."""
    froude = water.depth_froude(speed)
    return 1.0 / math.sqrt(1.0 - froude * froude)


def _check_panel_water(water: Water, speeds, labels) -> list[str]:
    if not isinstance(water.channel, OpenWater):
        raise InputError("water.channel", "panel runs are for open water of finite depth; use "
                         "the slender-body model for canals and dredged channels")
    warnings = []
    for speed, label in zip(speeds, labels, strict=True):
        froude = water.depth_froude(speed)
        if froude >= MAX_DEPTH_FROUDE:
            field = "ship.speed_kn" if label == "ship" else f"{label}.speed_kn"
            raise PhysicsError(field, f"depth Froude number {froude:.3f} is not below "
                               f"{MAX_DEPTH_FROUDE}: the rigid-lid panel model with its "
                               "Prandtl-Glauert factor holds only well below the critical "
                               "speed (transcritical and supercritical flow need the free "
                               "surface itself)")
        if froude > WARN_DEPTH_FROUDE:
            warnings.append(f"{label}: depth Froude number {froude:.3f} is above "
                            f"{WARN_DEPTH_FROUDE}: the Prandtl-Glauert factor of the "
                            "rigid-lid model is less certain this close to the critical speed")
    return warnings


def _pressure_force(hull: _Hull, pressure: np.ndarray, water: Water):
    """Vertical force (up, N) and bow-down moment about the LCF (N m) in the hull's axes."""
    mesh = hull.mesh
    c, n, area = mesh.centroids, mesh.normals, mesh.areas
    lcf = hull.hull.hydrostatics.lcf_m
    force = -(pressure * (n[:, 2] * area)).sum(axis=-1)
    lever = ((c[:, 0] - lcf) * n[:, 2] - c[:, 2] * n[:, 0]) * area
    moment = (pressure * lever).sum(axis=-1)
    return force, moment


def _balance(hull: _Hull, force, moment, water: Water):
    hs = hull.hull.hydrostatics
    rho, g = water.density_kg_m3, water.gravity_m_s2
    return (sinkage_from_force(force, rho, g, hs.waterplane_area_m2),
            trim_from_moment(moment, rho, g, hs.waterplane_inertia_lcf_m4))


def _steady(hull: _Hull, speed: float, water: Water, warnings,
            quadratic: bool = True) -> SquatResult:
    """Steady squat of one meshed hull alone (module notes), as a :class:`SquatResult`."""
    n = hull.mesh.normals
    sigma = scipy.linalg.lu_solve(hull.lu, speed * n[:, :1], check_finite=False)
    scale = _prandtl_glauert(water, speed) if speed > 0.0 else 0.0
    v = hull.surface_velocity(sigma)[:, :, 0] * scale
    pressure = water.density_kg_m3 * (speed * v[0]
                                      - 0.5 * quadratic * np.einsum("kj,kj->j", v, v))
    force, moment = _pressure_force(hull, pressure, water)
    sink, trim = _balance(hull, force, moment, water)
    froude = water.depth_froude(speed)
    return squat_result(hull.hull, water, speed, froude, "subcritical", float(sink), float(trim),
                     float(force), float(moment), hull.hull.hydrostatics.lcf_m,
                     tuple(warnings))


def panel_squat(hull, speed_m_s: float, water: Water, *,
                density: MeshDensity | None = None) -> SquatResult:
    """Steady sinkage and trim of one ship by the 3-D panel method (module notes).

    Parameters
    ----------
    hull : solver.hull.SectionHull
    speed_m_s : float
        Speed through the water, m/s.
    water : Water
        Open water of finite depth.
    density : MeshDensity, optional

    Returns
    -------
    SquatResult
        With ``regime = "subcritical"``; the warnings name the free-surface model.
    """
    speed = float(speed_m_s)
    if not math.isfinite(speed) or speed < 0.0:
        raise InputError("ship.speed_kn", f"must be a finite, non-negative speed (got {speed})")
    check_ship_in_water(hull, water)
    warnings = _check_panel_water(water, [speed], ["ship"])
    density = density or MeshDensity()
    density.check("mesh")
    built = _Hull.build(hull, density, water.depth_m)
    return _steady(built, speed, water, warnings + [f"panel method: {FREE_SURFACE_MODEL}"])


@dataclass(frozen=True)
class PanelEncounterResult:
    """A 3-D encounter: the slender-body result shape plus what the panel run used."""

    result: EncounterResult
    panels: tuple[int, int]
    positions: int
    free_surface: str
    gauss_seidel_iterations: tuple[int, ...]


def _solve_coupled(a: _Hull, b: _Hull, n_ab, n_ba, rhs_a, rhs_b):
    """Block Gauss-Seidel on the factorised own blocks; a dense solve if it stalls."""
    sa = scipy.linalg.lu_solve(a.lu, rhs_a, check_finite=False)
    sb = scipy.linalg.lu_solve(b.lu, rhs_b - n_ba @ sa, check_finite=False)
    scale = max(np.abs(sa).max(), np.abs(sb).max(), 1e-300)
    for iteration in range(1, GAUSS_SEIDEL_ITERATIONS + 1):
        sa_new = scipy.linalg.lu_solve(a.lu, rhs_a - n_ab @ sb, check_finite=False)
        sb_new = scipy.linalg.lu_solve(b.lu, rhs_b - n_ba @ sa_new, check_finite=False)
        change = max(np.abs(sa_new - sa).max(), np.abs(sb_new - sb).max())
        sa, sb = sa_new, sb_new
        if change <= GAUSS_SEIDEL_TOLERANCE * scale:
            return sa, sb, iteration
    full = np.block([[a.system, n_ab], [n_ba, b.system]])
    x = np.linalg.solve(full, np.vstack([rhs_a, rhs_b]))
    return x[:rhs_a.shape[0]], x[rhs_a.shape[0]:], -1


def check_panel_encounter(ship: EncounterShip, other: EncounterShip, water: Water, kind: str,
                          separation_m: float, *, density: MeshDensity | None = None,
                          density_other: MeshDensity | None = None,
                          n_positions: int = DEFAULT_POSITIONS) -> list[str]:
    """Refuse what :func:`panel_encounter` cannot compute, before any work; its warnings.

    Raises
    ------
    InputError, PhysicsError
        Naming the field: the checks of the slender-body encounter (overlap, aground, ...),
        open water only, ``Fh < 0.9``, the mesh limit, at least 5 positions.
    """
    if kind not in KINDS:
        raise InputError("kind", f"must be one of {', '.join(KINDS)} (got {kind!r})")
    if int(n_positions) < 5:
        raise InputError("n_positions", f"must be at least 5 (got {n_positions})")
    (density or MeshDensity()).check("mesh")
    (density_other or density or MeshDensity()).check("mesh")
    placed = EncounterShip(other.hull, other.speed_m_s, ship.track_offset_m + separation_m,
                           other.label)
    check_encounter_inputs(ship, placed, water, kind, separation_m)
    return _check_panel_water(water, [ship.speed_m_s, other.speed_m_s], ["ship", "other"])


def panel_encounter(ship: EncounterShip, other: EncounterShip, water: Water, kind: str,
                    separation_m: float, *, density: MeshDensity | None = None,
                    density_other: MeshDensity | None = None,
                    n_positions: int = DEFAULT_POSITIONS, quadratic: bool = True,
                    mutual: bool = True, progress=None) -> PanelEncounterResult:
    """Sinkage and trim of two ships through a passing encounter, by the 3-D panel method.

    Parameters
    ----------
    ship, other : EncounterShip
        Base ship and other ship (``other.track_offset_m`` is ignored: it sails
        ``separation_m`` to port of ``ship``).
    water : Water
        Open water of finite depth.
    kind : {"head_on", "overtaking"}
    separation_m : float
        Transverse distance between the centrelines, m.
    density, density_other : MeshDensity, optional
        Panels of each hull (``density_other`` defaults to ``density``).
    n_positions : int
        Relative positions along the encounter (spaced as in :func:`position_grid`).
    quadratic : bool
        Keep the quadratic term ``|grad phi|^2 / 2`` of the Bernoulli equation (default);
        without it the pressure is the linear ``-rho d phi/dt`` of slender-body theory, which
        also drops the cross term ``rho grad phi^(1) . grad phi^(2)`` of the two ships' flows
        (see the module notes: the difference it makes is physics the linear superposition
        of Gourlay 2009 leaves out).
    mutual : bool
        Solve the coupled problem, each hull in the flow around the other (default); without,
        each ship's sources are those it has alone (the superposition of Gourlay 2009, for
        comparison).
    progress : callable, optional
        ``progress(done, total)`` after each position.

    Returns
    -------
    PanelEncounterResult
        ``result`` in the shape of :func:`solver.passing.encounter` (quasi-steady).
    """
    density = density or MeshDensity()
    n_positions = int(n_positions)
    warnings = check_panel_encounter(ship, other, water, kind, separation_m,
                                     density=density, density_other=density_other,
                                     n_positions=n_positions)
    other = EncounterShip(other.hull, other.speed_m_s, ship.track_offset_m + separation_m,
                          other.label)
    depth = water.depth_m
    hulls = (_Hull.build(ship.hull, density, depth),
             _Hull.build(other.hull, density_other or density, depth))
    u = (ship.speed_m_s, other.speed_m_s)
    headings = (1.0, -1.0 if kind == "head_on" else 1.0)
    velocity = (u[0], headings[1] * u[1])                       # earth x components
    relative = u[0] + u[1] if kind == "head_on" else abs(u[1] - u[0])
    lengths = [h.hull.submerged_length_m for h in hulls]
    betas = [1.0 / _prandtl_glauert(water, s) for s in u]
    x_cc = position_grid(min(lengths), max(lengths), max(betas) * separation_m, n_positions,
                         extent=POSITION_EXTENT)
    time = -x_cc / relative
    # the other ship's midships ahead of the base ship's, along the base ship's heading
    ahead = x_cc if kind == "head_on" else np.sign(u[0] - u[1]) * x_cc
    makers = [g for g in range(2) if u[g] > 0.0]
    # Each maker's problem is solved with the separation compressed by its beta (module notes);
    # makers with the same beta share one geometry.
    least = 0.5 * (hulls[0].hull.hydrostatics.beam_m + hulls[1].hull.hydrostatics.beam_m) \
        + 0.25 * min(h.hull.hydrostatics.beam_m for h in hulls)
    groups: dict[float, list[int]] = {}
    for g in makers:
        groups.setdefault(max(betas[g] * separation_m, least), []).append(g)
    if any(lateral < betas[g] * separation_m * (1.0 - 1e-12) or lateral > betas[g]
           * separation_m * (1.0 + 1e-12) for lateral, gs in groups.items() for g in gs):
        warnings.append("the ships pass so close that the Prandtl-Glauert compression of the "
                        "separation would make them touch: it is limited, and the "
                        "shallow-water speed effect on the interaction is less certain")
    base_mesh = hulls[0].placed(0.0, ship.track_offset_m, 1.0)
    m = [h.mesh.n_panels for h in hulls]
    potential = [np.zeros((n_positions, m[k], len(makers))) for k in range(2)]
    surface = [np.zeros((n_positions, 3, m[k], len(makers))) for k in range(2)]
    iterations = []
    for step, d in enumerate(ahead):
        for lateral, group in groups.items():
            other_mesh = hulls[1].placed(float(d), ship.track_offset_m + lateral, headings[1])
            normals = (base_mesh.normals, other_mesh.normals)
            on_a = layer_influence(other_mesh, depth, base_mesh.centroids, normals=normals[0])
            on_b = layer_influence(base_mesh, depth, other_mesh.centroids, normals=normals[1])
            columns = [makers.index(g) for g in group]
            rhs = [np.zeros((m[k], len(group))) for k in range(2)]
            for column, g in enumerate(group):
                rhs[g][:, column] = velocity[g] * normals[g][:, 0]
            if mutual:
                sa, sb, count = _solve_coupled(hulls[0], hulls[1], on_a.normal_velocity,
                                               on_b.normal_velocity, rhs[0], rhs[1])
            else:
                sa, sb, count = (scipy.linalg.lu_solve(hulls[0].lu, rhs[0]),
                                 scipy.linalg.lu_solve(hulls[1].lu, rhs[1]), 0)
            iterations.append(count)
            for k, (own, cross, s_own, s_cross) in enumerate(((hulls[0], on_a, sa, sb),
                                                              (hulls[1], on_b, sb, sa))):
                potential[k][step][:, columns] = (own.potential @ s_own
                                                  + cross.potential @ s_cross)
                surface[k][step][:, :, columns] = (
                    own.surface_velocity(s_own, headings[k])
                    + np.einsum("kij,jr->kir", cross.velocity, s_cross))
        if progress is not None:
            progress(step + 1, n_positions)
    scale = np.array([_prandtl_glauert(water, u[g]) for g in makers])
    rho = water.density_kg_m3
    histories = []
    steady_warnings = [f"panel method: {FREE_SURFACE_MODEL}"]
    for k in range(2):
        phi = potential[k] @ scale                                # (n, m)
        grad = surface[k] @ scale                                 # (n, 3, m) earth axes
        rate = np.gradient(phi, time, axis=0, edge_order=2)
        unsteady = rate - velocity[k] * grad[:, 0]
        pressure = -rho * (unsteady + 0.5 * quadratic * np.einsum("nkj,nkj->nj", grad, grad))
        force, moment = _pressure_force(hulls[k], pressure, water)
        sink, trim = _balance(hulls[k], force, moment, water)
        steady = _steady(hulls[k], u[k], water, steady_warnings, quadratic)
        who = (ship, other)[k]
        histories.append(ship_history(who, steady, hulls[k].hull, water, x_cc, time, force, moment,
                                  sink, trim, sink, trim, False, None, None))
    warnings.append(f"panel method: {FREE_SURFACE_MODEL}")
    warnings.extend(theory_warnings(lengths, separation_m, water, kind, *u, far_field=False))
    result = EncounterResult(kind=kind, separation_m=separation_m, relative_speed_m_s=relative,
                             time_s=time, x_cc_m=x_cc, ships=tuple(histories),
                             warnings=tuple(warnings))
    return PanelEncounterResult(result, (m[0], m[1]), n_positions, FREE_SURFACE_MODEL,
                                tuple(iterations))
