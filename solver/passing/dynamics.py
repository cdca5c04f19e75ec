"""Dynamic heave and pitch through an encounter (Gourlay 2009 eq 11-17, Table 2).

Uncoupled heave and pitch about the LCF (valid when the LCF is close to the LCB;
Bhattacharyya 1978):

    (m + a_z) s'' + b_z s' + c_z s = -Z(t)                          (11)
    (I + dI) theta'' + b_theta theta' + c_theta theta = M_LCF(t)     (13)

with strip-theory sums over the sections (eq 12, 14-17) of the representative coefficients of
Table 2:

    m_n = rho S_n,   a_n = m_n,   b_n = rho omega_e B_n^2,   c_n = rho g B_n,

so that ``c_z = rho g A`` and ``c_theta = rho g I_LCF`` are the hydrostatic stiffnesses of
eq 8-9.  ``omega_e = 4 pi U_rel / (L_1 + L_2)`` generalises Table 2's representative encounter
frequency ``4 pi U / L`` (two identical ships meeting at equal speeds) to any pair.  The
equations start from the steady state (``s = -Z_self / c_z``, ``theta = M_self / c_theta``,
at rest) and are integrated with scipy's ``solve_ivp`` (DOP853), the forcing interpolated by
cubic splines in time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline


@dataclass(frozen=True)
class HeavePitchCoefficients:
    """Coefficients of eq 11 and 13 (SI: kg, kg m^2, N s/m, N m s, N/m, N m)."""

    mass: float
    added_mass: float
    heave_damping: float
    heave_stiffness: float
    pitch_inertia: float
    added_pitch_inertia: float
    pitch_damping: float
    pitch_stiffness: float

    @property
    def heave_period_s(self) -> float:
        return 2.0 * math.pi * math.sqrt((self.mass + self.added_mass) / self.heave_stiffness)

    @property
    def pitch_period_s(self) -> float:
        return 2.0 * math.pi * math.sqrt((self.pitch_inertia + self.added_pitch_inertia)
                                         / self.pitch_stiffness)


def table2_coefficients(dist, density: float, gravity: float,
                        encounter_frequency: float) -> HeavePitchCoefficients:
    """Strip sums (eq 12, 14-17) of the Table 2 section coefficients over ``dist``'s nodes."""
    w = dist.weights
    lever2 = dist.lever ** 2
    m_n = density * dist.area
    b_n = density * encounter_frequency * dist.beam ** 2
    return HeavePitchCoefficients(
        mass=float(w @ m_n), added_mass=float(w @ m_n), heave_damping=float(w @ b_n),
        heave_stiffness=density * gravity * dist.waterplane_area,
        pitch_inertia=float(w @ (lever2 * m_n)), added_pitch_inertia=float(w @ (lever2 * m_n)),
        pitch_damping=float(w @ (lever2 * b_n)),
        pitch_stiffness=density * gravity * dist.waterplane_inertia,
    )


def integrate_heave_pitch(time_s: np.ndarray, force_n: np.ndarray, moment_nm: np.ndarray,
                          coefficients: HeavePitchCoefficients, encounter_s: float | None = None,
                          max_step_s: float | None = None):
    """Solve eq 11 and 13 from the steady state at ``time_s[0]``.

    Parameters
    ----------
    time_s : ndarray
        Increasing times, s.
    force_n, moment_nm : ndarray
        Total upward force ``Z(t)`` (N) and bow-down moment ``M_LCF(t)`` (N m).
    coefficients : HeavePitchCoefficients
    encounter_s : float, optional
        Duration of the encounter (bows abeam to sterns abeam), s: the step is kept below a
        twentieth of it so that the adaptive solver cannot step over the forcing.
    max_step_s : float, optional
        Override of the largest step, s (default: the shorter natural period, or a twentieth
        of the encounter if that is shorter).  Error control (rtol 1e-8) sets the accuracy.

    Returns
    -------
    (sinkage_m, trim_rad) : ndarray, ndarray
        On ``time_s``.
    """
    c = coefficients
    force = CubicSpline(time_s, force_n)
    moment = CubicSpline(time_s, moment_nm)
    heave_mass = c.mass + c.added_mass
    pitch_inertia = c.pitch_inertia + c.added_pitch_inertia

    def rhs(t, y):
        s, ds, theta, dtheta = y
        return [ds, (-force(t) - c.heave_damping * ds - c.heave_stiffness * s) / heave_mass,
                dtheta, (moment(t) - c.pitch_damping * dtheta - c.pitch_stiffness * theta)
                / pitch_inertia]

    start = [-force_n[0] / c.heave_stiffness, 0.0, moment_nm[0] / c.pitch_stiffness, 0.0]
    max_step = max_step_s or min(c.heave_period_s, c.pitch_period_s,
                                 (encounter_s or np.inf) / 20.0)
    solution = solve_ivp(rhs, (time_s[0], time_s[-1]), start, t_eval=time_s, method="DOP853",
                         rtol=1e-8, atol=1e-12, max_step=max_step)
    if not solution.success:  # pragma: no cover - DOP853 on a linear damped system
        raise RuntimeError(f"heave/pitch integration failed: {solution.message}")
    return solution.y[0], solution.y[2]
