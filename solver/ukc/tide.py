"""The water level above chart datum over time: a forecast or gauge series, or a harmonic
prediction from tidal constituents.

Harmonic prediction (Pawlowicz, Beardsley & Lentz 2002; Codiga 2011, the UTide formulation)::

    eta(t) = Z_0 + sum_j f_j(t) A_j cos(2 pi (V_j(t) + u_j(t)) - g_j)

with the amplitudes ``A_j`` and Greenwich phase lags ``g_j`` of the constituents (as published
by a harmonic analysis of the port's gauge), the nodal amplitude factors ``f_j``, nodal phase
corrections ``u_j`` and astronomical arguments ``V_j`` at time ``t``, evaluated by ``utide``.

Times are seconds since 1970-01-01 UTC (POSIX) throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.errors import InputError
from solver.validation import finite_number, finite_vector

DAY_S = 86400.0
PREDICTION_STEP_S = 120.0
"""Spacing of the harmonic prediction that a window's arrival times are interpolated on, s."""
EPOCH = "1970-01-01"


@dataclass(frozen=True)
class WaterLevelSeries:
    """Water levels above chart datum at strictly increasing times, linear between them.

    Parameters
    ----------
    times_s : array_like
        POSIX seconds (UTC).
    levels_m : array_like
        Water level above chart datum, m.
    residual_m : float
        A surge or offset added to every value, m.
    """

    times_s: np.ndarray
    levels_m: np.ndarray
    residual_m: float = 0.0
    field: str = "water_level.series"

    def __post_init__(self):
        t = finite_vector(self.times_s, f"{self.field}.time")
        z = finite_vector(self.levels_m, f"{self.field}.water_level_m", size=t.size)
        if t.size < 2:
            raise InputError(self.field, "needs at least two values")
        steps = np.flatnonzero(np.diff(t) <= 0.0)
        if steps.size:
            raise InputError(f"{self.field}[{steps[0] + 1}].time",
                             "times must be strictly increasing")
        object.__setattr__(self, "times_s", t)
        object.__setattr__(self, "levels_m", z)
        object.__setattr__(self, "residual_m", finite_number(self.residual_m,
                                                             "water_level.residual_m"))

    def covers(self, start_s: float, end_s: float) -> None:
        """Refuse times outside the series (no extrapolation of a forecast)."""
        if start_s < self.times_s[0] or end_s > self.times_s[-1]:
            raise InputError(self.field, "the series does not cover the transit: it runs "
                             f"from {_iso(self.times_s[0])} to {_iso(self.times_s[-1])}, the "
                             f"transit needs {_iso(start_s)} to {_iso(end_s)}")

    def level_at(self, times_s) -> np.ndarray:
        t = np.asarray(times_s, dtype=float)
        self.covers(float(t.min()), float(t.max()))
        return np.interp(t, self.times_s, self.levels_m) + self.residual_m


@dataclass(frozen=True)
class Constituent:
    name: str
    amplitude_m: float
    phase_deg: float


@dataclass(frozen=True)
class HarmonicTide:
    """A harmonic prediction (UTide's nodal corrections and astronomical arguments).

    Parameters
    ----------
    constituents : tuple of Constituent
        Standard names (``M2``, ``S2``, ``K1``, ...), amplitudes, Greenwich phase lags.
    mean_level_m : float
        ``Z_0``: mean water level above chart datum, m.
    latitude_deg : float
        Latitude of the station, deg (for the nodal corrections).
    residual_m : float
        A surge or offset added to every value, m.
    """

    constituents: tuple[Constituent, ...]
    mean_level_m: float
    latitude_deg: float
    residual_m: float = 0.0

    def __post_init__(self):
        from utide._ut_constants import ut_constants

        names = list(ut_constants.const.name)
        if not self.constituents:
            raise InputError("water_level.constituents", "needs at least one constituent")
        for i, c in enumerate(self.constituents):
            if c.name not in names:
                raise InputError(f"water_level.constituents[{i}].name",
                                 f"unknown constituent {c.name!r} (UTide's standard names, "
                                 "e.g. M2, S2, N2, K1, O1)")
        lat = finite_number(self.latitude_deg, "water_level.latitude_deg")
        if not -90.0 <= lat <= 90.0:
            raise InputError("water_level.latitude_deg", "must lie in -90..90")

    def coefficients(self, reference_s: float):
        """The ``coef`` structure of ``utide.solve`` for these constituents."""
        from utide._ut_constants import ut_constants
        from utide.utilities import Bunch

        names = list(ut_constants.const.name)
        lind = np.array([names.index(c.name) for c in self.constituents])
        opt = Bunch(twodim=False, nodiagn=1, nodsatlint=False, nodsatnone=False,
                    gwchlint=False, gwchnone=False, prefilt=[], notrend=True, epoch=EPOCH)
        aux = Bunch(frq=np.asarray(ut_constants.const.freq)[lind], lind=lind,
                    reftime=_datenum(reference_s), lat=float(self.latitude_deg), opt=opt)
        return Bunch(name=np.array([c.name for c in self.constituents]),
                     A=np.array([c.amplitude_m for c in self.constituents], dtype=float),
                     g=np.array([c.phase_deg for c in self.constituents], dtype=float),
                     mean=float(self.mean_level_m), aux=aux)

    def covers(self, start_s: float, end_s: float) -> None:
        """A prediction covers any time."""

    def predict(self, times_s) -> np.ndarray:
        """The harmonic prediction at each time (UTide's reconstruction), m."""
        import utide

        t = np.asarray(times_s, dtype=float).ravel()
        coef = self.coefficients(float(np.median(t)))
        return utide.reconstruct(t / DAY_S, coef, epoch=EPOCH, verbose=False).h

    def level_at(self, times_s) -> np.ndarray:
        """The water level at each time, m: the prediction on a grid of ``PREDICTION_STEP_S``
        over the times asked for, linear between (for M2, an error below
        ``A (omega dt)^2 / 8``, 0.05 mm per metre of amplitude; a window's thousands of
        arrival times cost one short prediction)."""
        t = np.asarray(times_s, dtype=float)
        lo, hi = float(t.min()), float(t.max())
        n = max(int(math.ceil((hi - lo) / PREDICTION_STEP_S)), 1) + 1
        grid = np.linspace(lo, lo + (n - 1) * PREDICTION_STEP_S, n)
        return np.interp(t, grid, self.predict(grid)) + self.residual_m


def _datenum(posix_s: float) -> float:
    """UTide's reference time: days since 0000-12-31 (Python's proleptic ordinal)."""
    return posix_s / DAY_S + 719163.0


def _iso(posix_s: float) -> str:
    from datetime import UTC, datetime

    if not math.isfinite(posix_s):
        return str(posix_s)
    return datetime.fromtimestamp(posix_s, UTC).isoformat().replace("+00:00", "Z")
