"""RAOs from a table: heave, pitch and roll of a 3-D panel run (or any other source) on a grid
of wave frequencies and directions, interpolated in frequency and direction.

Conventions as :mod:`solver.seakeeping.closed_form`: heave up (m/m), pitch bow down (rad/m),
roll port up (rad/m) about the table's reference point ``x_ref_m``; direction ``beta`` of the
waves relative to the ship (180 deg head seas, 90 deg beam seas from starboard, 0 following);
frequencies are wave frequencies in the earth frame.  The phases must all refer to one wave
crest (any one: a common phase drops out of the keel-point motion); those of
:class:`solver.panel.motions.MotionResponse` do.

Interpolation: bilinear in (frequency, direction) on the real and imaginary parts.  A table
on ``0 <= beta <= 180`` deg is taken as a port-starboard symmetric ship and mirrored
(``beta -> 360 - beta``: heave and pitch unchanged, roll reversed); otherwise the directions
are periodic (360 deg).  Below the lowest frequency the first row is held (long waves); above
the highest the RAOs are zero (short waves), and :func:`solver.seakeeping.response.keel_motion`
warns when more than 1 % of the wave energy lies outside the table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.errors import InputError
from solver.seakeeping.closed_form import Raos
from solver.validation import finite_number, finite_vector


def _complex_table(values, name: str, shape) -> np.ndarray:
    try:
        array = np.array(values, dtype=complex)
    except (TypeError, ValueError) as exc:
        raise InputError(name, "must be an array of (complex) numbers") from exc
    if array.shape != shape:
        raise InputError(name, f"must have shape {shape} (frequencies, directions); got "
                         f"{array.shape}")
    if not np.all(np.isfinite(array)):
        raise InputError(name, "must be finite (got NaN or infinity)")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class RaoTable:
    """Complex RAOs of heave, pitch and roll on a frequency-direction grid.

    Parameters
    ----------
    omega_rad_s : array_like, shape (nw,)
        Wave frequencies (earth frame), increasing, rad/s.
    beta_deg : array_like, shape (nb,)
        Wave directions relative to the ship, increasing, deg (see the module notes).
    heave, pitch, roll : array_like of complex, shape (nw, nb)
        m/m, rad/m, rad/m (conventions in the module notes).
    x_ref_m : float
        Reference point of the motions, m forward of the AP.
    speed_m_s : float
        Forward speed the table was computed at, m/s.
    source : str
        Where the table comes from (e.g. the panel run's id).
    """

    omega_rad_s: np.ndarray
    beta_deg: np.ndarray
    heave: np.ndarray
    pitch: np.ndarray
    roll: np.ndarray
    x_ref_m: float
    speed_m_s: float = 0.0
    source: str = "RAO table"

    def __post_init__(self):
        w = finite_vector(self.omega_rad_s, "raos.omega_rad_s")
        b = finite_vector(self.beta_deg, "raos.beta_deg")
        if w.size < 2 or np.any(w <= 0.0) or np.any(np.diff(w) <= 0.0):
            raise InputError("raos.omega_rad_s", "must be two or more increasing positive "
                             "frequencies")
        if b.size < 1 or np.any(np.diff(b) <= 0.0) or b[-1] - b[0] >= 360.0:
            raise InputError("raos.beta_deg", "must be increasing directions spanning less "
                             "than 360 deg")
        object.__setattr__(self, "omega_rad_s", w)
        object.__setattr__(self, "beta_deg", b)
        for name in ("heave", "pitch", "roll"):
            object.__setattr__(self, name, _complex_table(getattr(self, name), f"raos.{name}",
                                                          (w.size, b.size)))
        object.__setattr__(self, "x_ref_m", finite_number(self.x_ref_m, "raos.x_ref_m"))
        object.__setattr__(self, "speed_m_s", finite_number(self.speed_m_s, "raos.speed_m_s"))

    @property
    def mirrored(self) -> bool:
        """The table covers ``[0, 180]`` deg only and is mirrored to port."""
        return bool(self.beta_deg[0] >= 0.0 and self.beta_deg[-1] <= 180.0)

    def at(self, omega, beta_rad, omega_e) -> Raos:
        """The RAOs interpolated at ``omega`` (rad/s) and ``beta_rad`` (broadcast)."""
        w, beta = np.broadcast_arrays(np.asarray(omega, dtype=float),
                                      np.asarray(beta_rad, dtype=float))
        deg = np.mod(np.degrees(beta), 360.0)
        sign = np.ones_like(deg)
        table_b = self.beta_deg
        if self.mirrored:
            port = deg > 180.0
            deg = np.where(port, 360.0 - deg, deg)
            sign = np.where(port, -1.0, 1.0)
            if table_b.size == 1:
                jb0 = np.zeros(deg.shape, dtype=int)
                jb1, tb = jb0, np.zeros_like(deg)
            else:
                jb1 = np.clip(np.searchsorted(table_b, deg), 1, table_b.size - 1)
                jb0 = jb1 - 1
                tb = np.clip((deg - table_b[jb0]) / (table_b[jb1] - table_b[jb0]), 0.0, 1.0)
        else:
            ext = np.concatenate([table_b, [table_b[0] + 360.0]])
            rel = np.mod(deg - table_b[0], 360.0) + table_b[0]
            j1 = np.clip(np.searchsorted(ext, rel), 1, ext.size - 1)
            jb0 = j1 - 1
            tb = (rel - ext[jb0]) / (ext[j1] - ext[jb0])
            jb1 = np.where(j1 == table_b.size, 0, j1)
        tw_grid = self.omega_rad_s
        jw1 = np.clip(np.searchsorted(tw_grid, w), 1, tw_grid.size - 1)
        jw0 = jw1 - 1
        tw = np.clip((w - tw_grid[jw0]) / (tw_grid[jw1] - tw_grid[jw0]), 0.0, 1.0)
        above = w > tw_grid[-1]

        def interp(table):
            v = ((1.0 - tw) * ((1.0 - tb) * table[jw0, jb0] + tb * table[jw0, jb1])
                 + tw * ((1.0 - tb) * table[jw1, jb0] + tb * table[jw1, jb1]))
            return np.where(above, 0.0, v)

        return Raos(omega=w, beta=beta, omega_e=np.asarray(omega_e, dtype=float),
                    heave=interp(self.heave), pitch=interp(self.pitch),
                    roll=sign * interp(self.roll), x_ref_m=self.x_ref_m)

    def covers(self) -> tuple[float, float]:
        """The lowest and highest tabulated frequency (for coverage warnings), rad/s."""
        return float(self.omega_rad_s[0]), float(self.omega_rad_s[-1])


def heading_to_beta_deg(heading_deg: float, direction_deg: float) -> float:
    """Wave direction relative to the ship from the ship's heading and the direction the waves
    come from (both true, deg): ``beta = heading - direction + 180`` (mod 360).

    Equal values are head seas (180); waves from 90 deg to starboard of the heading give 90
    (beam seas from starboard, travelling to port).
    """
    return math.fmod(math.fmod(heading_deg - direction_deg + 180.0, 360.0) + 360.0, 360.0)


def rao_table_from_dataset(ds, *, body: int = 0, x_offset_m: float = 0.0,
                           source: str = "3-D panel wave run") -> RaoTable:
    """The heave, pitch and roll RAOs of one body of a panel wave run as a :class:`RaoTable`.

    Parameters
    ----------
    ds : xarray.Dataset
        A wave run's dataset with motions (:func:`solver.panel.dataset.wave_dataset`:
        ``RAO[omega, heading, radiating_dof]``, ``wave_omega[omega, heading]``,
        ``reference_point[body, space_coordinate]``; attrs ``speed_m_s``).  With forward
        speed its ``omega`` is the encounter frequency: each heading's RAOs are put on the
        wave frequencies of the first heading (linear interpolation in wave frequency).
    body : int
        Which body (ship) of the run.
    x_offset_m : float
        Where the run's ``x = 0`` lies, m forward of this ship's AP (the run places the
        first ship's submerged midships at the origin).
    source : str

    Returns
    -------
    RaoTable
        Phases as the run's (to the wave crest at the run's origin: common to all three
        motions, so they drop out of the keel-point motion).
    """
    if "RAO" not in ds:
        raise InputError("wave_run", "the wave run has no motions (RAO) to take")
    dofs = [str(d) for d in ds["radiating_dof"].values]
    names = [str(n) for n in ds["body"].values] if "body" in ds.coords else []
    if not 0 <= body < max(len(names), 1):
        raise InputError("wave_run", f"the run has no body {body}")
    prefix = f"{names[body]}__" if len(names) > 1 else ""

    def mode(name: str) -> np.ndarray:
        label = prefix + name
        if label not in dofs:
            raise InputError("wave_run", f"the run has no {label} motion")
        return ds["RAO"].sel(radiating_dof=label).transpose("omega", "heading").values

    heave, pitch, roll = mode("heave"), mode("pitch"), mode("roll")
    wave_omega = ds["wave_omega"].transpose("omega", "heading").values
    beta = np.degrees(ds["heading"].values.astype(float))
    beta = np.mod(beta, 360.0)
    roll_sign = 1.0
    if np.all(beta >= 180.0) and np.any(beta > 180.0):
        beta = np.mod(360.0 - beta, 360.0)         # waves from port only: their mirror image
        roll_sign = -1.0
    order = np.argsort(beta)
    beta, heave, pitch, roll, wave_omega = (beta[order], heave[:, order], pitch[:, order],
                                            roll_sign * roll[:, order], wave_omega[:, order])
    grid = np.sort(wave_omega[:, 0])

    def on_grid(values: np.ndarray) -> np.ndarray:
        out = np.empty((grid.size, values.shape[1]), dtype=complex)
        for j in range(values.shape[1]):     # per heading (a handful): its own frequencies
            w = wave_omega[:, j]
            idx = np.argsort(w)
            out[:, j] = (np.interp(grid, w[idx], values[idx, j].real)
                         + 1j * np.interp(grid, w[idx], values[idx, j].imag))
        return out

    reference = ds["reference_point"].values[body]
    return RaoTable(grid, beta, on_grid(heave), on_grid(pitch), on_grid(roll),
                    x_ref_m=float(reference[0]) + float(x_offset_m),
                    speed_m_s=float(ds.attrs.get("speed_m_s", 0.0)), source=source)
