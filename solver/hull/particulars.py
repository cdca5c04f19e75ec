r"""A plausible merchant-ship hull generated from its principal particulars.

Users without offsets give ``Lpp``, ``B``, ``T`` and the block coefficient (or the displacement),
and optionally the midship and waterplane coefficients, the LCB and LCF, the submerged
extremities (a bulb ahead of the FP, a waterline or transom behind the AP) and the immersed
transom area.  :func:`hull_from_particulars` turns them into a :class:`SectionHull` whose
hydrostatics reproduce every given particular, and fills in the missing ones with standard
estimates (listed below), saying in the hull's ``description`` which were given and which
estimated.

Method
------
Two curves are built in the same way: the sectional-area curve ``a(x) = S(x) / A_M`` (with
``A_M = C_M B T``) and the waterline curve ``b(x) = B(x) / B``.  Each is split at midships
(``x = Lpp/2``, where ``a = b = 1``, so ``C_M`` and the maximum beam hold exactly) into a fore
half of length ``h_F = Lpp/2`` (midships to the FP) and an aft half of length
``h_A = Lpp/2 + aft_extremity`` (midships to the aft extremity).  A half is a parallel portion
followed by a run of length ``L`` towards its end value ``e`` (the transom fraction, or the bulb
area at the FP, or zero),

.. math:: a = e + (1 - e)\,R(t),\qquad t = \text{distance into the run} / L \in [0, 1],

with one of two smooth, monotone, non-negative run shapes of fullness ``phi = int_0^1 R dt``:

- ``phi >= 2/3``: ``R = 1 - t^n`` with ``n = phi / (1 - phi) >= 2`` (a full run that meets the
  parallel portion with zero slope and ends with a finite slope: a closed bow or stern);
- ``phi < 2/3``, section-area curve: ``R = (1 - t)^m (1 + m t)`` with ``m = 2/phi - 2 > 1``,
  the S-shaped run of a fine form, which meets midships with zero slope and closes with zero
  slope;
- ``1/2 <= phi < 2/3``, waterline: ``R = 1 - (1 + k) t^2 + k t^3`` with ``k = 8 - 12 phi``, a
  run that is hollow near its end but keeps a finite entrance angle (slope ``k - 2``).

At ``phi = 2/3`` all three are ``1 - t^2``, so the shape changes continuously with ``phi``; all
meet the shoulder with zero slope and finite curvature (``n >= 2``).

A single parameter, the half's fullness ``c``, sets both the length of the run and its shape:
below an onset fullness ``c_0`` there is no parallel portion (``L = h``, ``phi = c``); above it
the run keeps the onset shape (``phi = c_0``) and shortens, ``L = h (1 - c) / (1 - c_0)``, so a
parallel middle body grows continuously with fullness (``c_0 = 0.70`` for the sectional area,
``0.75`` for the waterline, which has the longer parallel portion in the Series 60 parents, Todd
1963).  In both regimes the half's area is ``h (e + (1 - e) c)``: linear in ``c``.

The two fullnesses ``(c_F, c_A)`` of each curve are found from its two integral conditions --
``int a dx = C_P Lpp`` with ``C_P = C_B / C_M`` and ``int x a dx = LCB C_P Lpp`` for the area
curve, ``int b dx = C_WP Lpp`` and ``int x b dx = LCF C_WP Lpp`` for the waterline.  The area
condition gives ``c_A`` linearly in ``c_F``; the moment condition is then one monotone equation
in ``c_F``, solved by :func:`scipy.optimize.brentq`, whose bracket ends give the LCB (LCF) range
the form can reach: a requested value outside it is refused.  The integrals of the analytic
curves are in closed form; the hull's own hydrostatics integrate the shape-preserving cubic
through the station values (:mod:`solver.hull.sections`), so the targets are corrected by the
difference of the two and the solve repeated (a few fixed-point passes) until the *tabulated*
hull reproduces ``C_B``, ``C_P``, ``C_WP``, LCB and LCF to ~1e-9.  Stations lie at midships, at
the perpendiculars and at the extremities, so ``C_M`` is exact and the kinks at the bulb are
stations.

Ends
----
- **Bulb** (forward extremity ahead of the FP, protrusion ``L_PR``): the section area at the FP is
  ``A_BT = C_ABT A_M`` with ``C_ABT = 4 L_PR / Lpp``, at most 0.12 -- a choice that
  maps Kracht's (1978) usual protrusion range ``L_PR / Lpp = 0.018-0.031`` onto his usual bulb
  area range ``A_BT / A_M = 0.064-0.122``.  Ahead of the FP the area falls as
  ``A_BT (1 - s^2)``, ``s = (x - Lpp) / L_PR`` (an elliptic nose), and the waterline beam is zero.
- **Transom** (``transom_area_fraction = f > 0``): the section area at the aft extremity is
  ``f A_M``.  Its waterline beam is preferably ``min(0.9, 3 sqrt f) B`` -- a broad, shallow
  transom (immersion about ``sqrt(f) T / 2.5``), a modelling choice rather than a correlation;
  when that beam would make some afterbody section fuller than its circumscribing rectangle, or
  would need an estimate moved, narrower (deeper) transoms down to ``sqrt(f) B`` are tried.
- Otherwise both curves close at the extremities.

Refusals
--------
Besides malformed numbers and contradictions between given values (C_B above C_M or C_WP,
C_B against the displacement), the form refuses an LCB more than 6 % Lpp or an LCF more than
8 % Lpp from midships (merchant ships lie within about 4 %), an LCB or LCF outside the range
the form can reach for the given coefficients and ends, and a given C_WP so close to C_B that
some section would exceed its circumscribing rectangle ``B(x) T`` by more than 2 % (outside
the bulb, which legitimately does).  A smaller excess is accepted and reported.

Estimates of missing particulars
--------------------------------
- ``C_B = V / (Lpp B T)`` when only the displacement is given (and when both are, they must
  agree within 1 %; the displacement is then used).
- ``C_M = 1.006 - 0.0056 C_B^{-3.56}`` (Kerlen 1970, as quoted by Schneekluth & Bertram 1998,
  *Ship Design for Efficiency and Economy*, and by Parsons 2003), at most 0.998.
- ``C_WP = 0.180 + 0.860 C_P``, the Series 60 regression quoted by Parsons (2003, "Parametric
  design", ch. 11 of *Ship Design and Construction*, SNAME); it reproduces the waterplane of the
  five Series 60 parents (Todd 1963) within 0.01.
- ``LCB = Lpp/2 + 0.20 (C_B - 0.675) Lpp``: the LCB of the Series 60 parents (1.5 % Lpp aft at
  ``C_B = 0.60`` to 2.5 % forward at 0.80, Todd 1963), kept within 3.5 % Lpp of midships.
  (Schneekluth's ``lcb = 8.80 - 38.9 F_n`` needs a speed, which particulars do not carry.)
- ``LCF = LCB - 0.021 Lpp``: the five Series 60 parents have their LCF 2.0-2.3 % Lpp aft of
  their LCB (computed from Todd's offsets).
An estimated C_WP, LCB or LCF the form cannot reach is moved just inside the range it can,
and the description says so.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq

from solver.constants import MAX_LENGTH_M, MAX_VOLUME_M3, MIN_LENGTH_M
from solver.errors import InputError
from solver.hull.hydrostatics import quadrature_nodes
from solver.hull.sections import SectionHull
from solver.validation import finite_number, in_range, non_negative

BLOCK_COEFFICIENT_RANGE = (0.30, 0.95)
"""Open interval of block coefficients accepted."""

DISPLACEMENT_TOLERANCE = 0.01
"""Largest relative disagreement accepted between a given C_B and a given displacement."""

MAX_EXTREMITY_FRACTION = 0.10
"""Largest submerged extension beyond either perpendicular, as a fraction of Lpp."""

MAX_TRANSOM_FRACTION = 0.30
"""Largest immersed transom area accepted, as a fraction of the midship section area."""

MAX_LCB_OFFSET = 0.06
"""Largest distance of a given LCB from midships, fraction of Lpp (merchant ships: within 4 %)."""

MAX_LCF_OFFSET = 0.08
"""Largest distance of a given LCF from midships, fraction of Lpp."""

MAX_SECTION_EXCESS = 0.02
"""A given C_WP is refused when some section's ``S / (B(x) T)`` would exceed 1 by more."""

MAX_MIDSHIP_COEFFICIENT_ESTIMATE = 0.998
"""Cap on the Kerlen estimate of C_M."""

ESTIMATED_LCB_LIMIT = 0.035
"""Estimated LCB kept within this fraction of Lpp of midships."""

SERIES60_LCF_AFT_OF_LCB = 0.021
"""LCB - LCF of the Series 60 parents, fraction of Lpp."""

MIN_STATIONS = 21

# Fullness limits and onset of the parallel portion of each curve (see the module docstring).
_AREA_FULLNESS = (0.30, 0.97)
_AREA_ONSET = 0.70
_WATERLINE_FULLNESS = (0.50, 0.97)
_WATERLINE_ONSET = 0.75

_BULB_AREA_PER_PROTRUSION = 4.0
_BULB_AREA_MAX = 0.12
_TRANSOM_BEAM_FACTOR = 3.0
_TRANSOM_BEAM_MAX = 0.9

_TOLERANCE = 1e-10
_MAX_PASSES = 12


# --------------------------------------------------------------------------- input
@dataclass(frozen=True)
class Particulars:
    """Principal particulars of a ship at rest on even keel (SI; x forward from the AP).

    Parameters
    ----------
    lpp_m, beam_m, draft_m : float
        Length between perpendiculars, moulded beam and draft, m.
    block_coefficient : float, optional
        ``C_B = V / (Lpp B T)``, in (0.30, 0.95).  Required unless ``displacement_m3`` is given.
    waterplane_coefficient : float, optional
        ``C_WP = A_WP / (Lpp B)``, in (C_B, 1].
    midship_coefficient : float, optional
        ``C_M = A_M / (B T)``, in (C_B, 1].
    lcb_m, lcf_m : float, optional
        Longitudinal centres of buoyancy and flotation, m forward of the AP.
    displacement_m3 : float, optional
        Displacement volume, m^3; with ``block_coefficient`` they must agree within 1 %.
    aft_extremity_m : float
        How far the submerged hull (waterline or transom) reaches behind the AP, m (>= 0).
    forward_extremity_m : float
        How far the submerged hull (a bulb) reaches ahead of the FP, m (>= 0).
    transom_area_fraction : float
        Immersed transom area at the aft extremity over the midship section area, in
        [0, 0.30]; 0 for a stern that closes.

    Raises
    ------
    InputError
        A missing, non-finite or out-of-range value, or two given values that contradict each
        other (C_B and displacement, C_B above C_M or C_WP); the field is named.
    """

    lpp_m: float
    beam_m: float
    draft_m: float
    block_coefficient: float | None = None
    waterplane_coefficient: float | None = None
    midship_coefficient: float | None = None
    lcb_m: float | None = None
    lcf_m: float | None = None
    displacement_m3: float | None = None
    aft_extremity_m: float = 0.0
    forward_extremity_m: float = 0.0
    transom_area_fraction: float = 0.0

    def __post_init__(self):
        values = {
            "lpp_m": in_range(self.lpp_m, "lpp_m", MIN_LENGTH_M, MAX_LENGTH_M, unit=" m"),
            "beam_m": in_range(self.beam_m, "beam_m", MIN_LENGTH_M, MAX_LENGTH_M, unit=" m"),
            "draft_m": in_range(self.draft_m, "draft_m", MIN_LENGTH_M, MAX_LENGTH_M,
                                unit=" m"),
            "block_coefficient": finite_number(self.block_coefficient, "block_coefficient",
                                         optional=True),
            "waterplane_coefficient": finite_number(self.waterplane_coefficient,
                                              "waterplane_coefficient", optional=True),
            "midship_coefficient": finite_number(self.midship_coefficient, "midship_coefficient",
                                           optional=True),
            "lcb_m": in_range(self.lcb_m, "lcb_m", -MAX_LENGTH_M, MAX_LENGTH_M, unit=" m",
                              optional=True),
            "lcf_m": in_range(self.lcf_m, "lcf_m", -MAX_LENGTH_M, MAX_LENGTH_M, unit=" m",
                              optional=True),
            "displacement_m3": in_range(self.displacement_m3, "displacement_m3", 0.0,
                                        MAX_VOLUME_M3, low_open=True, unit=" m^3",
                                        optional=True),
            "aft_extremity_m": non_negative(self.aft_extremity_m, "aft_extremity_m"),
            "forward_extremity_m": non_negative(self.forward_extremity_m,
                                                 "forward_extremity_m"),
            "transom_area_fraction": non_negative(self.transom_area_fraction,
                                                   "transom_area_fraction"),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)
        lpp = self.lpp_m
        cb, cm, cwp = self.block_coefficient, self.midship_coefficient, self.waterplane_coefficient
        if cb is None and self.displacement_m3 is None:
            raise InputError("block_coefficient",
                             "give the block coefficient or the displacement (neither was given)")
        if cb is not None:
            lo, hi = BLOCK_COEFFICIENT_RANGE
            if not lo < cb < hi:
                raise InputError("block_coefficient",
                                 f"must lie between {lo} and {hi} (got {cb:g})")
        if self.displacement_m3 is not None:
            implied = self.displacement_m3 / (lpp * self.beam_m * self.draft_m)
            if cb is None:
                lo, hi = BLOCK_COEFFICIENT_RANGE
                if not lo < implied < hi:
                    raise InputError("displacement_m3",
                                     f"gives a block coefficient {implied:.4f}, outside "
                                     f"({lo}, {hi})")
            elif abs(implied - cb) > DISPLACEMENT_TOLERANCE * cb:
                raise InputError("displacement_m3",
                                 f"gives a block coefficient {implied:.4f} that disagrees with "
                                 f"the given block_coefficient {cb:.4f} by more than "
                                 f"{DISPLACEMENT_TOLERANCE:.0%}")
            cb = implied
        for name, value in (("midship_coefficient", cm), ("waterplane_coefficient", cwp)):
            if value is None:
                continue
            if not 0.0 < value <= 1.0:
                raise InputError(name, f"must lie in (0, 1] (got {value:g})")
            if value <= cb:
                raise InputError(name, f"must exceed the block coefficient {cb:.4f} (got "
                                       f"{value:g}): the hull cannot be fuller than its "
                                       "circumscribing prism")
        for name in ("aft_extremity_m", "forward_extremity_m"):
            if getattr(self, name) > MAX_EXTREMITY_FRACTION * lpp:
                raise InputError(name, f"must not exceed {MAX_EXTREMITY_FRACTION:.0%} of Lpp "
                                       f"({MAX_EXTREMITY_FRACTION * lpp:g} m)")
        if self.transom_area_fraction > MAX_TRANSOM_FRACTION:
            raise InputError("transom_area_fraction",
                             f"must not exceed {MAX_TRANSOM_FRACTION} of the midship area "
                             f"(got {self.transom_area_fraction:g})")
        for name, limit in (("lcb_m", MAX_LCB_OFFSET), ("lcf_m", MAX_LCF_OFFSET)):
            value = getattr(self, name)
            if value is not None and abs(value - 0.5 * lpp) > limit * lpp:
                raise InputError(name, f"{value:g} m is beyond the reach of this merchant-ship "
                                       f"form, which keeps the {name[:3].upper()} within "
                                       f"{limit:.0%} of Lpp of midships ({(0.5 - limit) * lpp:g} "
                                       f"to {(0.5 + limit) * lpp:g} m from the AP)")


# --------------------------------------------------------------------------- estimates
def kerlen_midship_coefficient(block_coefficient: float) -> float:
    """Midship coefficient estimated from the block coefficient (Kerlen 1970).

    ``C_M = 1.006 - 0.0056 C_B^{-3.56}`` (as quoted by Schneekluth & Bertram 1998 and Parsons
    2003), capped at 0.998.

    Parameters
    ----------
    block_coefficient : float
        ``C_B``.

    Returns
    -------
    float
        ``C_M``.
    """
    return min(MAX_MIDSHIP_COEFFICIENT_ESTIMATE,
               1.006 - 0.0056 * block_coefficient ** -3.56)


def series60_waterplane_coefficient(prismatic_coefficient: float) -> float:
    """Waterplane coefficient estimated from the prismatic coefficient (Series 60 regression).

    ``C_WP = 0.180 + 0.860 C_P`` (as quoted by Parsons 2003), at most 1.

    Parameters
    ----------
    prismatic_coefficient : float
        ``C_P = C_B / C_M``.

    Returns
    -------
    float
        ``C_WP``.
    """
    return min(1.0, 0.180 + 0.860 * prismatic_coefficient)


def series60_lcb_m(lpp_m: float, block_coefficient: float) -> float:
    """LCB of the Series 60 parents as a function of C_B, m forward of the AP.

    ``LCB - Lpp/2 = 0.20 (C_B - 0.675) Lpp`` (Todd 1963: 1.5 % Lpp aft at C_B 0.60, 2.5 %
    forward at 0.80), kept within 3.5 % Lpp of midships.
    """
    offset = float(np.clip(0.20 * (block_coefficient - 0.675),
                           -ESTIMATED_LCB_LIMIT, ESTIMATED_LCB_LIMIT))
    return lpp_m * (0.5 + offset)


def series60_lcf_m(lpp_m: float, lcb_m: float) -> float:
    """LCF estimated from the LCB, m forward of the AP: ``LCF = LCB - 0.021 Lpp`` (Series 60)."""
    return lcb_m - SERIES60_LCF_AFT_OF_LCB * lpp_m


# --------------------------------------------------------------------------- curve family
@dataclass(frozen=True)
class _HalfCurve:
    """One half (fore or aft of midships) of a curve: parallel portion, then a run.

    ``length`` from midships to the end (m), ``end`` the normalised value there, ``onset`` the
    fullness at which a parallel portion begins, ``tangent_fine_runs`` whether runs finer than
    2/3 close with zero slope (section areas) or keep a finite end slope (waterlines).
    """

    length: float
    end: float
    onset: float
    tangent_fine_runs: bool

    def run(self, fullness: float) -> tuple[float, float]:
        """Run length (m) and run-shape fullness ``phi`` for the half's fullness ``c``."""
        if fullness <= self.onset:
            return self.length, fullness
        return self.length * (1.0 - fullness) / (1.0 - self.onset), self.onset

    def area(self, fullness: float) -> float:
        """``int a dd`` over the half, m (normalised value times length)."""
        return self.length * (self.end + (1.0 - self.end) * fullness)

    def moment(self, fullness: float) -> float:
        """``int d a dd`` over the half, d the distance from midships, m^2."""
        run, phi = self.run(fullness)
        flat = self.length - run
        mean = self.end + (1.0 - self.end) * phi
        first = 0.5 * self.end + (1.0 - self.end) * _shape_moment(phi, self.tangent_fine_runs)
        return 0.5 * flat * flat + run * flat * mean + run * run * first

    def values(self, distance: np.ndarray, fullness: float) -> np.ndarray:
        """Normalised curve at ``distance`` (m) from midships towards this half's end."""
        run, phi = self.run(fullness)
        t = np.clip((distance - (self.length - run)) / run, 0.0, 1.0)
        t[distance >= self.length * (1.0 - 1e-12)] = 1.0  # the end value exactly at the end
        return self.end + (1.0 - self.end) * _shape(t, phi, self.tangent_fine_runs)


def _shape(t: np.ndarray, phi: float, tangent_fine_runs: bool) -> np.ndarray:
    """Run shape ``R(t)``, 1 at the shoulder (t = 0) and 0 at the end (t = 1), of fullness phi."""
    if phi >= 2.0 / 3.0:
        return 1.0 - t ** (phi / (1.0 - phi))
    if tangent_fine_runs:
        m = 2.0 / phi - 2.0
        return (1.0 - t) ** m * (1.0 + m * t)
    hollow = 8.0 - 12.0 * phi
    return (1.0 - t) * (1.0 + t - hollow * t * t)  # = 1 - (1 + k) t^2 + k t^3


def _shape_moment(phi: float, tangent_fine_runs: bool) -> float:
    """``int_0^1 t R(t) dt`` of the run shape of fullness phi."""
    if phi >= 2.0 / 3.0:
        n = phi / (1.0 - phi)
        return 0.5 - 1.0 / (n + 2.0)
    if tangent_fine_runs:
        m = 2.0 / phi - 2.0
        return 3.0 / ((m + 2.0) * (m + 3.0))
    hollow = 8.0 - 12.0 * phi
    return 0.25 - hollow / 20.0


class _Unreachable(Exception):
    """The curve's integral conditions cannot be met; ``kind`` is 'area' or 'moment'."""

    def __init__(self, kind: str, low: float, high: float):
        super().__init__(kind)
        self.kind, self.low, self.high = kind, low, high


@dataclass(frozen=True)
class _Curve:
    """A whole normalised curve: aft half, fore half and an optional fixed nose ahead of the FP."""

    fore: _HalfCurve
    aft: _HalfCurve
    fullness_range: tuple[float, float]
    midship_m: float
    nose_length_m: float = 0.0  # bulb protrusion ahead of the fore half's end
    nose_value: float = 0.0

    @property
    def nose_area(self) -> float:
        return self.nose_value * self.nose_length_m * 2.0 / 3.0

    @property
    def nose_moment(self) -> float:
        lp = self.nose_length_m
        return self.nose_value * lp * (self.fore.length * 2.0 / 3.0 + lp / 4.0)

    def _fore_bounds(self, area: float) -> tuple[float, float, Callable[[float], float]]:
        """Bracket of the fore fullness for which both fullnesses stay in range, and the aft
        fullness the area condition then gives."""
        lo, hi = self.fullness_range
        fore, aft = self.fore, self.aft
        rest = area - self.nose_area - fore.length * fore.end - aft.length * aft.end
        # rest = h_F (1 - e_F) c_F + h_A (1 - e_A) c_A
        kf, ka = fore.length * (1.0 - fore.end), aft.length * (1.0 - aft.end)

        def aft_fullness(c_fore: float) -> float:
            return (rest - kf * c_fore) / ka

        c_lo = max(lo, (rest - ka * hi) / kf)
        c_hi = min(hi, (rest - ka * lo) / kf)
        if c_lo > c_hi:
            low = self.nose_area + fore.area(lo) + aft.area(lo)
            high = self.nose_area + fore.area(hi) + aft.area(hi)
            raise _Unreachable("area", low, high)
        return c_lo, c_hi, aft_fullness

    def moment_about_midship(self, c_fore: float, c_aft: float) -> float:
        return self.nose_moment + self.fore.moment(c_fore) - self.aft.moment(c_aft)

    def solve(self, area: float, moment: float) -> tuple[float, float]:
        """Fullnesses (fore, aft) giving ``int a dx = area`` and ``int (x - mid) a dx = moment``."""
        c_lo, c_hi, aft_fullness = self._fore_bounds(area)

        def residual(c_fore: float) -> float:
            return self.moment_about_midship(c_fore, aft_fullness(c_fore)) - moment

        r_lo, r_hi = residual(c_lo), residual(c_hi)
        if r_lo > 0.0 or r_hi < 0.0:
            raise _Unreachable("moment", self.midship_m + (r_lo + moment) / area,
                               self.midship_m + (r_hi + moment) / area)
        if r_lo == 0.0:
            c_fore = c_lo
        elif r_hi == 0.0:
            c_fore = c_hi
        else:
            c_fore = brentq(residual, c_lo, c_hi, xtol=1e-14, rtol=1e-14)
        return c_fore, aft_fullness(c_fore)

    def centroid_range(self, area: float) -> tuple[float, float]:
        """Reachable centroid positions (m from the AP) for the given area."""
        c_lo, c_hi, aft_fullness = self._fore_bounds(area)
        low = self.moment_about_midship(c_lo, aft_fullness(c_lo)) / area
        high = self.moment_about_midship(c_hi, aft_fullness(c_hi)) / area
        return self.midship_m + low, self.midship_m + high

    def values(self, x: np.ndarray, c_fore: float, c_aft: float, fp_m: float) -> np.ndarray:
        """Normalised curve at stations ``x`` (m from the AP)."""
        d = x - self.midship_m
        out = np.where(d >= 0.0, self.fore.values(np.abs(d), c_fore),
                       self.aft.values(np.abs(d), c_aft))
        ahead = x > fp_m
        if np.any(ahead):
            if self.nose_length_m > 0.0:
                s = np.clip((x[ahead] - fp_m) / self.nose_length_m, 0.0, 1.0)
                s[x[ahead] >= fp_m + self.nose_length_m * (1.0 - 1e-12)] = 1.0
                out[ahead] = self.nose_value * (1.0 - s) * (1.0 + s)
            else:
                out[ahead] = 0.0
        return out


def _discrete_integrals(x: np.ndarray, values: np.ndarray, midship: float) -> tuple[float, float]:
    """``int v dx`` and ``int (x - mid) v dx`` of the shape-preserving cubic through the stations
    (the interpolation and quadrature :class:`SectionHull` and its hydrostatics use)."""
    nodes, weights = quadrature_nodes(x)
    curve = PchipInterpolator(x, values, extrapolate=False)(nodes)
    return float(weights @ curve), float(weights @ ((nodes - midship) * curve))


def _fit_curve(curve: _Curve, x: np.ndarray, fp_m: float, area: float,
               centroid_m: float) -> tuple[np.ndarray, float, float]:
    """Station values of ``curve`` whose tabulated integrals match ``area`` and ``centroid_m``.

    Solves the analytic conditions, then corrects their targets by the tabulation's error
    until the shape-preserving cubic through the stations meets them.

    Returns
    -------
    values, c_fore, c_aft
    """
    moment = (centroid_m - curve.midship_m) * area
    goal_area, goal_moment = area, moment
    for _ in range(_MAX_PASSES):
        c_fore, c_aft = curve.solve(goal_area, goal_moment)
        values = curve.values(x, c_fore, c_aft, fp_m)
        got_area, got_moment = _discrete_integrals(x, values, curve.midship_m)
        err_area, err_moment = area - got_area, moment - got_moment
        if (abs(err_area) <= _TOLERANCE * area
                and abs(err_moment) <= _TOLERANCE * area * fp_m):
            break
        goal_area += err_area
        goal_moment += err_moment
    else:  # the tabulation error does not settle: only at the very edge of the form's range
        low, high = curve.centroid_range(area)
        raise _Unreachable("moment", low, high)
    return values, c_fore, c_aft


# --------------------------------------------------------------------------- stations
def _stations(x_aft: float, lpp: float, x_fwd: float, n: int) -> np.ndarray:
    """``n`` stations from ``x_aft`` to ``x_fwd``, uniform within each of the segments
    [aft extremity, AP], [AP, midships], [midships, FP], [FP, forward extremity] (the empty ones
    dropped), so that midships, the perpendiculars and the extremities are stations."""
    breaks = [x_aft] if x_aft < 0.0 else []
    breaks += [0.0, 0.5 * lpp, lpp]
    if x_fwd > lpp:
        breaks.append(x_fwd)
    edges = np.array(breaks)
    lengths = np.diff(edges)
    minimum = np.where(lengths < 0.5 * lpp, 3, 4)  # at least 3 intervals on a short end segment
    intervals = np.maximum(minimum, np.round((n - 1) * lengths / lengths.sum()).astype(int))
    excess = intervals.sum() - (n - 1)
    order = np.argsort(-lengths)  # take from / give to the longest segments first
    i = 0
    while excess != 0:
        k = order[i % len(order)]
        step = 1 if excess > 0 else -1
        if intervals[k] - step >= minimum[k]:
            intervals[k] -= step
            excess -= step
        i += 1
    pieces = [np.linspace(a, b, m + 1)[:-1] for a, b, m in zip(edges[:-1], edges[1:], intervals,
                                                                strict=True)]
    return np.concatenate(pieces + [edges[-1:]])


# --------------------------------------------------------------------------- builder
@dataclass(frozen=True)
class _Fit:
    """A fitted curve: station values, half-body fullnesses and the integrals it meets."""

    values: np.ndarray
    c_fore: float
    c_aft: float
    coefficient: float  # int v dx / Lpp
    centroid_m: float
    coefficient_moved: bool
    centroid_moved: bool


def _fit(curve: _Curve, x: np.ndarray, lpp: float, coefficient: float, coefficient_given: bool,
         centroid: float | None, centroid_estimate: float) -> _Fit:
    """Fit ``curve`` to ``int v dx = coefficient Lpp`` and its centroid.

    A given coefficient or centroid the form cannot reach raises :class:`_Unreachable`; an
    estimated one is moved inside the reachable range (by 2 % resp. 5 % of that range, away from
    its edges, where the runs become too short to tabulate well).
    """
    area = coefficient * lpp
    moved_coefficient = False
    try:
        reach = curve.centroid_range(area)
    except _Unreachable as exc:
        if coefficient_given:
            raise
        low, high = exc.low / lpp, exc.high / lpp
        coefficient = float(np.clip(coefficient, low + 0.02 * (high - low),
                                    high - 0.02 * (high - low)))
        area, moved_coefficient = coefficient * lpp, True
        reach = curve.centroid_range(area)
    moved_centroid = False
    if centroid is not None:
        margin = 1e-4 * lpp
        if not reach[0] + margin <= centroid <= reach[1] - margin:
            raise _Unreachable("moment", *reach)
        target = centroid
    else:
        inset = 0.05 * (reach[1] - reach[0])
        target = float(np.clip(centroid_estimate, reach[0] + inset, reach[1] - inset))
        moved_centroid = target != centroid_estimate
    values, c_fore, c_aft = _fit_curve(curve, x, lpp, area, target)
    return _Fit(values, c_fore, c_aft, coefficient, target, moved_coefficient, moved_centroid)


def _percent_from_midships(x: float, lpp: float) -> str:
    offset = 100.0 * (x - 0.5 * lpp) / lpp
    side = "forward of" if offset >= 0 else "aft of"
    return f"{x:.3f} m ({abs(offset):.2f} % Lpp {side} midships)"


def _bulb_area_fraction(protrusion_m: float, lpp_m: float) -> float:
    """Bulb section area at the FP over the midship area, from the protrusion (see module)."""
    if protrusion_m <= 0.0:
        return 0.0
    return min(_BULB_AREA_MAX, _BULB_AREA_PER_PROTRUSION * protrusion_m / lpp_m)


def _section_excess(x: np.ndarray, area: np.ndarray, waterline: np.ndarray, cm: float,
                    lpp: float, protrusion: float) -> float:
    """How far the largest section coefficient ``S / (B(x) T) = C_M a / b`` exceeds 1, where the
    waterline is at least 5 % of B and outside the bulb (within 5 protrusions of the FP)."""
    dense = np.linspace(x[0], x[-1], 2001)
    a = PchipInterpolator(x, area)(dense)
    b = PchipInterpolator(x, waterline)(dense)
    inside = (b > 0.05) & (dense <= lpp - 5.0 * protrusion)
    if not np.any(inside):
        return 0.0
    return max(0.0, float(np.max(cm * a[inside] / b[inside])) - 1.0)


def _transom_beam_candidates(transom_area_fraction: float) -> np.ndarray:
    """Transom waterline beams over B to try, preferred first: ``min(0.9, 3 sqrt f)`` down to
    ``sqrt f`` (a deeper, narrower transom) when the waterline cannot otherwise be met."""
    if transom_area_fraction <= 0.0:
        return np.zeros(1)
    floor = math.sqrt(transom_area_fraction)
    preferred = min(_TRANSOM_BEAM_MAX, _TRANSOM_BEAM_FACTOR * floor)
    if preferred <= floor:
        return np.array([preferred])
    return np.geomspace(preferred, floor, 8)


def hull_from_particulars(p: Particulars, n_stations: int = 81,
                          name: str = "particulars") -> SectionHull:
    """Generate a smooth merchant-ship hull form that reproduces the given particulars.

    See the module docstring for the form family and the estimates of missing particulars.

    Parameters
    ----------
    p : Particulars
        The principal particulars.
    n_stations : int
        Number of stations from the aft to the forward extremity (at least 21).
    name : str
        The hull's name.

    Returns
    -------
    SectionHull
        Stations, section areas (m^2) and waterline beams (m) whose hydrostatics give ``C_B``,
        ``C_M``, ``C_WP``, LCB and LCF as given or estimated (to about 1e-9); the description
        lists which were given and which estimated.

    Raises
    ------
    InputError
        Particulars the form cannot reproduce (LCB or LCF out of reach, coefficients too fine or
        too full for the ends), or too few stations; the field is named.
    """
    if not isinstance(p, Particulars):
        raise InputError("particulars", "must be a Particulars record")
    if isinstance(n_stations, bool) or not isinstance(n_stations, (int, np.integer)):
        raise InputError("n_stations", f"must be an integer (got {n_stations!r})")
    if n_stations < MIN_STATIONS:
        raise InputError("n_stations", f"must be at least {MIN_STATIONS} (got {n_stations})")
    lpp, beam, draft = p.lpp_m, p.beam_m, p.draft_m
    given, estimated = [], []

    # ---- coefficients
    if p.displacement_m3 is not None:
        cb = p.displacement_m3 / (lpp * beam * draft)
        given.append(f"displacement {p.displacement_m3:.6g} m^3 (C_B {cb:.4f})")
        if p.block_coefficient is not None:
            given.append(f"C_B {p.block_coefficient:.4f}")
    else:
        cb = p.block_coefficient
        given.append(f"C_B {cb:.4f}")
    if p.midship_coefficient is not None:
        cm = p.midship_coefficient
        given.append(f"C_M {cm:.4f}")
    else:
        cm = kerlen_midship_coefficient(cb)
        if cm <= cb:
            raise InputError("block_coefficient", f"{cb:.4f} is too full for the estimated "
                                                  f"midship coefficient {cm:.4f}; give C_M")
        estimated.append(f"C_M {cm:.4f} (Kerlen 1970)")
    cp = cb / cm

    # ---- section-area curve
    mid = 0.5 * lpp
    x_aft, x_fwd = -p.aft_extremity_m, lpp + p.forward_extremity_m
    x = _stations(x_aft, lpp, x_fwd, int(n_stations))
    protrusion = p.forward_extremity_m
    bulb = _bulb_area_fraction(protrusion, lpp)
    transom = p.transom_area_fraction
    area_curve = _Curve(
        fore=_HalfCurve(mid, bulb, _AREA_ONSET, True),
        aft=_HalfCurve(mid - x_aft, transom, _AREA_ONSET, True),
        fullness_range=_AREA_FULLNESS, midship_m=mid,
        nose_length_m=protrusion, nose_value=bulb)
    coefficient_field = ("midship_coefficient" if p.midship_coefficient is not None
                         else "block_coefficient")
    try:
        area = _fit(area_curve, x, lpp, cp, True, p.lcb_m, series60_lcb_m(lpp, cb))
    except _Unreachable as exc:
        if exc.kind == "area":
            raise InputError(coefficient_field,
                             f"gives a prismatic coefficient C_B/C_M = {cp:.4f} the section-area "
                             f"form cannot reach with these ends ({exc.low / lpp:.3f} to "
                             f"{exc.high / lpp:.3f})") from exc
        if p.lcb_m is not None:
            raise InputError("lcb_m",
                             f"{p.lcb_m:g} m is outside what the form can reach with these "
                             f"coefficients ({exc.low:.2f} to {exc.high:.2f} m from the AP)"
                             ) from exc
        raise InputError(coefficient_field, "the section-area curve cannot be fitted (edge of "
                                            "the form's range)") from exc
    lcb = area.centroid_m
    if p.lcb_m is not None:
        given.append(f"LCB {_percent_from_midships(lcb, lpp)}")
    else:
        moved = ", moved inside the form's reach" if area.centroid_moved else ""
        estimated.append(f"LCB {_percent_from_midships(lcb, lpp)} (Series 60 parents, Todd "
                         f"1963{moved})")

    # ---- waterline
    cwp_given = p.waterplane_coefficient is not None
    cwp = p.waterplane_coefficient if cwp_given else series60_waterplane_coefficient(cp)
    lcf_estimate = series60_lcf_m(lpp, lcb)
    failure, waterline, best_score = None, None, (math.inf, math.inf)
    for transom_beam in _transom_beam_candidates(transom):
        waterline_curve = _Curve(
            fore=_HalfCurve(mid, 0.0, _WATERLINE_ONSET, False),
            aft=_HalfCurve(mid - x_aft, float(transom_beam), _WATERLINE_ONSET, False),
            fullness_range=_WATERLINE_FULLNESS, midship_m=mid)
        try:
            candidate = _fit(waterline_curve, x, lpp, cwp, cwp_given, p.lcf_m, lcf_estimate)
        except _Unreachable as exc:
            failure = failure or exc
            continue
        # keep the transom beam whose sections all fit in their rectangles, then the one that
        # moves the estimates least (none, if possible), preferring the broader transom
        move = abs(candidate.coefficient - cwp) + (
            abs(candidate.centroid_m - lcf_estimate) / lpp if p.lcf_m is None else 0.0)
        excess = _section_excess(x, area.values, candidate.values, cm, lpp, protrusion)
        score = (round(excess, 9), round(move, 12))
        if score < best_score:
            waterline, best_score = candidate, score
        if score == (0.0, 0.0):
            break
    if waterline is None:
        if failure.kind == "area":
            raise InputError("waterplane_coefficient",
                             f"{cwp:g} is outside what the waterline form can reach with these "
                             f"ends ({failure.low / lpp:.3f} to {failure.high / lpp:.3f})"
                             ) from failure
        if p.lcf_m is not None:
            raise InputError("lcf_m",
                             f"{p.lcf_m:g} m is outside what the waterline form can reach with "
                             f"this waterplane coefficient ({failure.low:.2f} to "
                             f"{failure.high:.2f} m from the AP)") from failure
        raise InputError("waterplane_coefficient", "the waterline cannot be fitted (edge of "
                                                   "the form's range)") from failure
    excess = best_score[0]
    if excess > MAX_SECTION_EXCESS and cwp_given:
        raise InputError("waterplane_coefficient",
                         f"{cwp:g} is too small for C_B {cb:.4f} and the LCB/LCF: some sections "
                         f"would be fuller than their circumscribing rectangles (S/(B T) up to "
                         f"{1.0 + excess:.2f}), beyond the reach of this form")
    if cwp_given:
        given.append(f"C_WP {cwp:.4f}")
    else:
        moved = (f", raised from {cwp:.4f} to fit the ends" if waterline.coefficient_moved
                 else "")
        estimated.append(f"C_WP {waterline.coefficient:.4f} (Series 60 regression, Parsons "
                         f"2003{moved})")
    lcf = waterline.centroid_m
    if p.lcf_m is not None:
        given.append(f"LCF {_percent_from_midships(lcf, lpp)}")
    else:
        moved = ", moved inside the form's reach" if waterline.centroid_moved else ""
        estimated.append(f"LCF {_percent_from_midships(lcf, lpp)} (LCB - 0.021 Lpp, Series 60 "
                         f"parents{moved})")

    # ---- description
    ends = []
    if protrusion > 0.0:
        ends.append(f"bulb {protrusion:g} m ahead of the FP, section area {bulb:.3f} A_M at "
                    "the FP (Kracht 1978 range)")
    if transom > 0.0:
        ends.append(f"transom {p.aft_extremity_m:g} m behind the AP, immersed area "
                    f"{transom:.3f} A_M, waterline beam "
                    f"{waterline.values[0]:.2f} B")
    elif p.aft_extremity_m > 0.0:
        ends.append(f"waterline closing {p.aft_extremity_m:g} m behind the AP")
    run_fore, _ = area_curve.fore.run(area.c_fore)
    run_aft, _ = area_curve.aft.run(area.c_aft)
    parallel = max(0.0, (lpp - run_fore) - (x_aft + run_aft))
    description = (
        f"Hull form generated from principal particulars: Lpp {lpp:g} m, B {beam:g} m, "
        f"T {draft:g} m, C_P {cp:.4f}. Given: {'; '.join(given)}. "
        f"Estimated: {'; '.join(estimated) or 'none'}. "
        + (f"Ends: {'; '.join(ends)}. " if ends else "")
        + f"Section-area curve: half-body fullness fore {area.c_fore:.3f}, aft "
        f"{area.c_aft:.3f}, parallel middle body {parallel:.1f} m; waterline: fore "
        f"{waterline.c_fore:.3f}, aft {waterline.c_aft:.3f}."
    )
    if excess > 0.0:
        description += (" Unusual particulars: some sections are fuller than their "
                        f"circumscribing rectangles (S/(B T) up to {1.0 + excess:.3f}).")
    return SectionHull(x_m=x, area_m2=cm * beam * draft * area.values,
                       beam_m=beam * waterline.values, lpp_m=lpp, draft_m=draft, name=name,
                       description=description)
