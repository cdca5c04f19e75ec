"""Labelled frequency-domain hydrodynamic coefficients of one or more bodies in waves.

The one result type that the wave problems (:mod:`solver.panel.problems`) produce and that the
motions (:mod:`solver.panel.motions`) and the datasets (:mod:`solver.panel.dataset`) consume.

Conventions
-----------
- Time dependence ``exp(-i omega t)`` (Yuan, Incecik & Day 2014 eq 1): a quantity ``q(t) = Re[Q
  exp(-i omega t)]``; so a velocity is ``-i omega`` times its displacement amplitude.
- Incident wave of amplitude ``zeta_a`` travelling in direction ``beta`` (Yuan, Incecik & Day 2014
  section 2.1: the angle between the propagation direction and the x axis; ``beta = pi`` head seas,
  ``pi/2`` beam seas from starboard):  ``zeta_0 = zeta_a Re[exp(i (k (x cos beta + y sin beta) -
  omega t))]`` at the origin of the earth axes.
- Radiation force in mode ``i`` from motion ``eta_j``: ``F_i = (omega^2 A_ij + i omega B_ij)
  eta_j``, i.e. ``-A`` times the acceleration minus ``B`` times the velocity.  Motions solve
  ``[-omega^2 (M + A) - i omega B + C] eta = F_exc`` (Yuan, Incecik & Day 2014 eq 35-36, whose
  ``+ i omega B`` belongs to ``exp(+i omega t)``).
- Modes: the six rigid-body modes of each body (:data:`solver.panel.mesh.RIGID_BODY_DOFS`)
  about its reference point, labelled ``"dof"`` for one body and ``"body__dof"`` for several
  (:attr:`solver.panel.mesh.PanelMesh.dof_names`).  Rotations in radians.
- Excitation per unit wave amplitude: N/m for forces, N for moments.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solver.errors import InputError


@dataclass(frozen=True, eq=False)
class WaveCoefficients:
    """Added mass, damping and wave excitation of a set of bodies at a list of frequencies.

    Attributes
    ----------
    omega : ndarray, shape (nw,)
        Frequencies at which the bodies oscillate (the encounter frequency ``omega_e`` with
        forward speed), rad/s, increasing.
    wave_omega : ndarray, shape (nw, nh)
        Absolute wave frequency of each (frequency, heading), rad/s (``= omega`` at zero speed).
    headings : ndarray, shape (nh,)
        Wave directions ``beta``, rad.
    dofs : tuple of str
        Mode labels, length ``n = 6 nb``.
    body_names : tuple of str
    added_mass : ndarray, shape (nw, n, n)
        ``A_ij``, kg, kg m, kg m^2.
    damping : ndarray, shape (nw, n, n)
        ``B_ij``, kg/s, kg m/s, kg m^2/s.
    froude_krylov : ndarray of complex, shape (nw, nh, n)
        Excitation from the incident-wave pressure alone
        (Yuan, Incecik & Day 2014 eq 33-34 with ``p_0``).
    diffraction : ndarray of complex, shape (nw, nh, n)
        Excitation from the diffraction pressure (eq 33-34 with ``p_7``).
    reference_points : ndarray, shape (nb, 3)
        Each body's centre of rotation, m.
    rho : float
        Water density, kg/m^3.
    gravity : float
        m/s^2.
    depth_m : float or None
        Water depth; None for deep water.
    speed_m_s : float
        Common forward speed ``u0`` (0 at zero speed).
    wavenumber : ndarray, shape (nw, nh)
        Incident wavenumber ``k`` (finite-depth dispersion), rad/m.
    method : str
        Plain words: the solver, its boundary conditions and mesh sizes.
    """

    omega: np.ndarray
    wave_omega: np.ndarray
    headings: np.ndarray
    dofs: tuple[str, ...]
    body_names: tuple[str, ...]
    added_mass: np.ndarray
    damping: np.ndarray
    froude_krylov: np.ndarray
    diffraction: np.ndarray
    reference_points: np.ndarray
    rho: float
    gravity: float
    depth_m: float | None
    speed_m_s: float
    wavenumber: np.ndarray
    method: str = ""

    def __post_init__(self):
        nw, nh, n = self.omega.size, self.headings.size, len(self.dofs)
        shapes = {"added_mass": (nw, n, n), "damping": (nw, n, n),
                  "froude_krylov": (nw, nh, n), "diffraction": (nw, nh, n),
                  "wave_omega": (nw, nh), "wavenumber": (nw, nh),
                  "reference_points": (len(self.body_names), 3)}
        for name, shape in shapes.items():
            if np.shape(getattr(self, name)) != shape:
                raise InputError(name, f"must have shape {shape} "
                                 f"(got {np.shape(getattr(self, name))})")
        if n != 6 * len(self.body_names):
            raise InputError("dofs", "must hold six modes per body")

    @property
    def excitation(self) -> np.ndarray:
        """Total wave excitation ``F_FK + F_D`` (eq 33-34), shape (nw, nh, n), complex."""
        return self.froude_krylov + self.diffraction

    def index(self, dof: str) -> int:
        """Position of a mode label in :attr:`dofs`."""
        try:
            return self.dofs.index(dof)
        except ValueError:
            raise InputError("dof", f"must be one of {list(self.dofs)} (got {dof!r})") from None
