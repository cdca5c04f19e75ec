"""The hull object every calculation uses: sections at the static floating position.

A :class:`SectionHull` holds, at stations ``x`` (m, forward from the AP), the submerged
section area ``S(x)`` and the waterline beam ``B(x)`` of the hull floating at rest, and
optionally the keel depth below the still waterline at each station (which carries a static
trim).  Every other hull description (offsets, STL, Wigley, principal particulars) is turned
into one of these by its own module.

Between stations both curves are interpolated with the shape-preserving piecewise-cubic
Hermite interpolant of Fritsch & Carlson (1980) (``scipy.interpolate.PchipInterpolator``):
it never overshoots the data, so areas and beams stay non-negative next to a transom or a bulb,
and it is third-order accurate on smooth data.  All integrals of the hull (hydrostatics, squat)
are taken of these interpolants.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.interpolate import PchipInterpolator

from solver.constants import MAX_AREA_M2, MAX_LENGTH_M, MIN_LENGTH_M
from solver.errors import InputError
from solver.validation import in_range, vector_in_range

MIN_STATIONS = 5


def _zero_outside(values: np.ndarray) -> np.ndarray:
    """Interpolant values with the NaN it returns off the hull replaced by zero."""
    values = np.asarray(values)
    values[np.isnan(values)] = 0.0
    return values


@dataclass(frozen=True, eq=False)
class SectionHull:
    """A hull at its static floating position, described by sections.

    Parameters
    ----------
    x_m : array_like
        Stations, m, forward from the aft perpendicular; strictly increasing, at least 5.
        The first and last stations are the submerged aft and forward extremities.
    area_m2 : array_like
        Submerged section area ``S(x)`` at each station, m^2, non-negative.  A non-zero area
        at the aft end is a transom; the forward end should close (see
        :mod:`solver.squat.sources` for how an open forward end is treated).
    beam_m : array_like
        Waterline beam ``B(x)`` at each station, m, non-negative (zero where a bulb lies
        below the waterline).
    lpp_m : float, optional
        Length between perpendiculars, m: the FP is at ``x = lpp_m``.  Default: the forward
        end of the table.
    draft_m : float, optional
        Static draft amidships, m.  Default: the largest keel depth, or
        ``max(S/B)`` as a rough estimate when no keel depth is given.
    keel_depth_m : array_like, optional
        Depth of the keel below the still waterline at each station, m (static trim lies in
        its slope).  Default: ``draft_m`` everywhere.
    name, description : str
        Labels.
    """

    x_m: np.ndarray
    area_m2: np.ndarray
    beam_m: np.ndarray
    lpp_m: float | None = None
    draft_m: float | None = None
    keel_depth_m: np.ndarray | None = None
    name: str = "hull"
    description: str = ""
    draft_estimated: bool = field(default=False, init=False)

    def __post_init__(self):
        x = vector_in_range(self.x_m, "x_m", -MAX_LENGTH_M, MAX_LENGTH_M, unit=" m")
        if x.size < MIN_STATIONS:
            raise InputError("x_m", f"needs at least {MIN_STATIONS} stations (got {x.size})")
        steps = np.diff(x)
        if np.any(steps <= 0.0):
            i = int(np.flatnonzero(steps <= 0.0)[0]) + 1
            raise InputError(f"x_m[{i}]", "stations must be strictly increasing")
        if x[-1] - x[0] < MIN_LENGTH_M:
            raise InputError("x_m", f"the stations span {x[-1] - x[0]:g} m: less than the "
                             f"shortest hull, {MIN_LENGTH_M:g} m")
        arrays = {}
        for name, high in (("area_m2", MAX_AREA_M2), ("beam_m", MAX_LENGTH_M)):
            values = vector_in_range(getattr(self, name), name, None, high)
            if values.size != x.size:
                raise InputError(name, f"has {values.size} values for {x.size} stations")
            negative = np.flatnonzero(values < 0.0)
            if negative.size:
                raise InputError(f"{name}[{negative[0]}]", "must not be negative")
            arrays[name] = values
        if not np.any(arrays["area_m2"] > 0.0):
            raise InputError("area_m2", "all section areas are zero: nothing is submerged")
        if not np.any(arrays["beam_m"] > 0.0):
            raise InputError("beam_m", "all waterline beams are zero: no waterplane")
        keel = None
        if self.keel_depth_m is not None:
            keel = vector_in_range(self.keel_depth_m, "keel_depth_m", None, MAX_LENGTH_M,
                                   unit=" m")
            if keel.size != x.size:
                raise InputError("keel_depth_m", f"has {keel.size} values for {x.size} stations")
            if np.any(keel < 0.0):
                i = int(np.flatnonzero(keel < 0.0)[0])
                raise InputError(f"keel_depth_m[{i}]", "must not be negative")
        lpp = x[-1] if self.lpp_m is None else in_range(self.lpp_m, "lpp_m", MIN_LENGTH_M,
                                                         MAX_LENGTH_M, unit=" m")
        if self.lpp_m is not None and not (x[0] < lpp and 0.0 < x[-1]
                                           and x[0] < 0.5 * lpp < x[-1]):
            raise InputError("lpp_m", "the perpendiculars (x = 0 and x = lpp_m) must lie "
                             "within or near the stations, and midships (x = lpp_m / 2) "
                             "within them")
        if self.draft_m is not None:
            draft = in_range(self.draft_m, "draft_m", MIN_LENGTH_M, MAX_LENGTH_M, unit=" m")
        elif keel is not None:
            draft = float(np.interp(0.5 * lpp, x, keel))
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(arrays["beam_m"] > 0, arrays["area_m2"] / arrays["beam_m"], 0.0)
            draft = float(ratio.max()) / 0.95  # a midship coefficient of about 0.95
            object.__setattr__(self, "draft_estimated", True)
        object.__setattr__(self, "x_m", x)
        object.__setattr__(self, "area_m2", arrays["area_m2"])
        object.__setattr__(self, "beam_m", arrays["beam_m"])
        object.__setattr__(self, "keel_depth_m", keel)
        object.__setattr__(self, "lpp_m", float(lpp))
        object.__setattr__(self, "draft_m", float(draft))

    # ------------------------------------------------------------------ geometry
    @property
    def n_stations(self) -> int:
        return int(self.x_m.size)

    @property
    def x_aft_m(self) -> float:
        """Aft extremity of the submerged hull, m from the AP."""
        return float(self.x_m[0])

    @property
    def x_fwd_m(self) -> float:
        """Forward extremity of the submerged hull (e.g. the front of the bulb), m from the AP."""
        return float(self.x_m[-1])

    @property
    def submerged_length_m(self) -> float:
        """Length overall submerged, m: forward minus aft extremity."""
        return self.x_fwd_m - self.x_aft_m

    @property
    def submerged_midships_m(self) -> float:
        """Submerged midships: halfway between the submerged extremities, m from the AP."""
        return 0.5 * (self.x_fwd_m + self.x_aft_m)

    @property
    def fp_m(self) -> float:
        """The forward perpendicular, m from the AP."""
        return float(self.lpp_m)

    @property
    def ap_m(self) -> float:
        """The aft perpendicular: the origin of ``x``."""
        return 0.0

    @property
    def has_transom(self) -> bool:
        """True when the section area does not close at the aft end (> 1 % of the largest)."""
        return bool(self.area_m2[0] > 0.01 * self.area_m2.max())

    @cached_property
    def area_curve(self) -> PchipInterpolator:
        """Shape-preserving interpolant of ``S(x)``, m^2 (zero outside the hull)."""
        return PchipInterpolator(self.x_m, self.area_m2, extrapolate=False)

    @cached_property
    def beam_curve(self) -> PchipInterpolator:
        """Shape-preserving interpolant of ``B(x)``, m (zero outside the hull)."""
        return PchipInterpolator(self.x_m, self.beam_m, extrapolate=False)

    def area_at(self, x) -> np.ndarray:
        """Section area ``S(x)``, m^2, at positions ``x`` (m from the AP); 0 off the hull."""
        return _zero_outside(self.area_curve(np.asarray(x, dtype=float)))

    def beam_at(self, x) -> np.ndarray:
        """Waterline beam ``B(x)``, m, at positions ``x`` (m from the AP); 0 off the hull."""
        return _zero_outside(self.beam_curve(np.asarray(x, dtype=float)))

    def keel_depth_at(self, x) -> np.ndarray:
        """Depth of the keel below the still waterline at ``x``, m (linear between stations)."""
        x = np.asarray(x, dtype=float)
        if self.keel_depth_m is None:
            return np.full_like(x, self.draft_m)
        return np.interp(x, self.x_m, self.keel_depth_m)

    @cached_property
    def waterplane_transverse_inertia_m4(self) -> float:
        """Transverse second moment of the waterplane about the centreline,
        ``I_T = int B(x)^3 / 12 dx``, m^4 (on the beam curve)."""
        x = np.linspace(self.x_aft_m, self.x_fwd_m, 801)
        return float(np.trapezoid(self.beam_at(x) ** 3 / 12.0, x))

    @property
    def max_keel_depth_m(self) -> float:
        """Deepest keel point below the still waterline, m."""
        return float(self.draft_m if self.keel_depth_m is None else
                     max(self.keel_depth_m.max(), self.draft_m))

    @cached_property
    def hydrostatics(self):
        """The hull's hydrostatics (:class:`solver.hull.hydrostatics.Hydrostatics`)."""
        from solver.hull.hydrostatics import compute_hydrostatics

        return compute_hydrostatics(self)

    # ------------------------------------------------------------------ transformations
    def scaled(self, scale: float, name: str | None = None) -> SectionHull:
        """Geometrically similar hull: lengths times ``scale``, areas times ``scale**2``."""
        s = in_range(scale, "scale", 1e-6, 1e6)
        keel = None if self.keel_depth_m is None else self.keel_depth_m * s
        return SectionHull(
            x_m=self.x_m * s, area_m2=self.area_m2 * s * s, beam_m=self.beam_m * s,
            lpp_m=self.lpp_m * s, draft_m=self.draft_m * s, keel_depth_m=keel,
            name=name or (self.name if s == 1.0 else f"{self.name} x{s:g}"),
            description=self.description,
        )

    def with_stations(self, n: int) -> SectionHull:
        """The same hull re-tabulated at ``n`` equally spaced stations (for convergence studies)."""
        x = np.linspace(self.x_aft_m, self.x_fwd_m, int(n))
        keel = None if self.keel_depth_m is None else self.keel_depth_at(x)
        return SectionHull(x_m=x, area_m2=self.area_at(x), beam_m=self.beam_at(x),
                           lpp_m=self.lpp_m, draft_m=self.draft_m, keel_depth_m=keel,
                           name=self.name, description=self.description)

    def summary(self) -> dict:
        """Principal particulars and hydrostatics as a plain dict (SI, unit-suffixed keys)."""
        return {"name": self.name, "description": self.description,
                "n_stations": self.n_stations, **self.hydrostatics.as_dict()}
