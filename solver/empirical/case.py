"""Input and output records of the empirical squat formulas.

:class:`EmpiricalCase` is one ship at one speed in one channel; it checks itself on
construction and raises :class:`solver.errors.InputError` (malformed number) or
:class:`solver.errors.PhysicsError` (well-formed but impossible, e.g. draft >= depth), both
subclasses of :class:`ValueError` that name the offending field.

:class:`EmpiricalResult` is what one formula says about that case.
"""

from __future__ import annotations

from dataclasses import dataclass

from solver.constants import (
    GRAVITY_M_S2,
    GRAVITY_RANGE_M_S2,
    MAX_LENGTH_M,
    MAX_SPEED_M_S,
    MAX_VOLUME_M3,
    MIN_LENGTH_M,
)
from solver.errors import InputError, PhysicsError
from solver.validation import coefficient, in_range


def _length(value, name: str) -> float:
    return in_range(value, name, MIN_LENGTH_M, MAX_LENGTH_M, unit=" m")

CHANNELS = ("open", "canal", "dredged")
"""Channel configurations understood by the formulas (PIANC 2014: U, C and R)."""


@dataclass(frozen=True)
class EmpiricalCase:
    """One ship at one speed in one channel, as the empirical squat formulas see it.

    Parameters
    ----------
    lpp_m : float
        Length between perpendiculars L_pp, m.
    beam_m : float
        Moulded beam B, m.
    draft_m : float
        Draft T at rest (even keel), m.
    block_coefficient : float
        Block coefficient C_B = displacement / (L_pp B T), dimensionless, in (0, 1].
    speed_m_s : float
        Ship speed through the water U, m/s (>= 0).
    depth_m : float
        Water depth h at the ship (in the canal, or in the dredged trench), m. Must exceed
        the draft.
    channel : {"open", "canal", "dredged"}
        ``"open"``: unrestricted shallow water of depth h (PIANC "U");
        ``"canal"``: rectangular canal of width ``width_m`` (PIANC "C");
        ``"dredged"``: trench of bottom width ``width_m`` and depth h cut in surrounding
        water of depth ``outer_depth_m`` (PIANC "R", restricted channel).
    width_m : float, optional
        Canal width, or trench (bottom) width, W, m. Required for ``"canal"`` and
        ``"dredged"``; must exceed the beam. Ignored for ``"open"``.
    outer_depth_m : float, optional
        Depth of the water outside the trench h_0, m; required for ``"dredged"``,
        0 < h_0 < h. The trench height is h_T = h - h_0.
    waterplane_coefficient : float, optional
        Waterplane coefficient C_WP, in (0, 1]. Accepted for completeness; none of the
        formulas of this package uses it.
    midship_coefficient : float, optional
        Midship-section coefficient C_M, in (0, 1]. When absent the formulas that need the
        midship area A_s = C_M B T use C_M = 0.98 (PIANC 2014's default).
    displacement_m3 : float, optional
        Displaced volume, m^3. Default C_B L_pp B T.
    gravity_m_s2 : float
        Acceleration of gravity g, m/s^2.

    Raises
    ------
    solver.errors.InputError
        A non-numeric, non-finite, non-positive or out-of-range value, an unknown channel,
        or a missing width / outer depth.
    solver.errors.PhysicsError
        Draft >= depth, channel narrower than the ship, outer depth >= trench depth.
    """

    lpp_m: float
    beam_m: float
    draft_m: float
    block_coefficient: float
    speed_m_s: float
    depth_m: float
    channel: str = "open"
    width_m: float | None = None
    outer_depth_m: float | None = None
    waterplane_coefficient: float | None = None
    midship_coefficient: float | None = None
    displacement_m3: float | None = None
    gravity_m_s2: float = GRAVITY_M_S2

    def __post_init__(self) -> None:
        put = object.__setattr__
        put(self, "lpp_m", _length(self.lpp_m, "lpp_m"))
        put(self, "beam_m", _length(self.beam_m, "beam_m"))
        put(self, "draft_m", _length(self.draft_m, "draft_m"))
        put(self, "block_coefficient", coefficient(self.block_coefficient, "block_coefficient"))
        put(self, "speed_m_s", in_range(self.speed_m_s, "speed_m_s", 0.0, MAX_SPEED_M_S,
                                        unit=" m/s"))
        put(self, "depth_m", _length(self.depth_m, "depth_m"))
        put(self, "gravity_m_s2", in_range(self.gravity_m_s2, "gravity_m_s2",
                                           *GRAVITY_RANGE_M_S2, unit=" m/s^2"))
        if self.draft_m >= self.depth_m:
            raise PhysicsError(
                "draft_m",
                f"draft {self.draft_m:g} m must be less than the depth {self.depth_m:g} m",
            )
        if self.channel not in CHANNELS:
            raise InputError("channel", f"must be one of {CHANNELS} (got {self.channel!r})")

        if self.width_m is not None:
            put(self, "width_m", _length(self.width_m, "width_m"))
        if self.outer_depth_m is not None:
            put(self, "outer_depth_m", _length(self.outer_depth_m, "outer_depth_m"))
        if self.channel in ("canal", "dredged"):
            if self.width_m is None:
                raise InputError("width_m", f"is required for channel={self.channel!r}")
            if self.width_m <= self.beam_m:
                raise PhysicsError(
                    "width_m",
                    f"channel width {self.width_m:g} m must exceed the beam {self.beam_m:g} m",
                )
        if self.channel == "dredged":
            if self.outer_depth_m is None:
                raise InputError("outer_depth_m", "is required for channel='dredged'")
            if self.outer_depth_m >= self.depth_m:
                raise PhysicsError(
                    "outer_depth_m",
                    f"outer depth {self.outer_depth_m:g} m must be less than the trench "
                    f"depth {self.depth_m:g} m",
                )

        for name in ("waterplane_coefficient", "midship_coefficient"):
            value = getattr(self, name)
            if value is not None:
                put(self, name, coefficient(value, name))
        if self.displacement_m3 is not None:
            put(self, "displacement_m3", in_range(self.displacement_m3, "displacement_m3", 0.0,
                                                  MAX_VOLUME_M3, low_open=True, unit=" m^3"))


@dataclass(frozen=True)
class EmpiricalResult:
    """What one empirical formula predicts for one :class:`EmpiricalCase`.

    Attributes
    ----------
    name : str
        Machine name of the formula (a key of :data:`solver.empirical.FORMULAS`).
    reference : str
        Author, year and where the formula was published.
    applicable : bool
        False when the formula says nothing about this channel configuration (e.g. an
        open-water formula asked about a canal); all squat values are then ``None`` and
        ``notes`` gives the reason.
    max_squat_m : float or None
        The formula's maximum squat (bow or stern, whichever it gives as the larger), m,
        positive downward. ``None`` when not applicable or when the formula is undefined
        for the case (e.g. depth Froude number >= 1).
    bow_squat_m, stern_squat_m : float or None
        Sinkage at the forward / aft perpendicular, m, positive down, where the formula
        gives it.
    midship_sinkage_m : float or None
        Sinkage amidships (mean bodily sinkage), m, positive down, where the formula gives it.
    in_validity_range : bool
        True when the case lies inside every stated validity condition of the formula.
    notes : tuple of str
        Violated validity conditions (e.g. ``"Cb = 0.85 outside 0.6–0.8"``) followed by
        other remarks, in plain words.
    """

    name: str
    reference: str
    applicable: bool
    max_squat_m: float | None
    bow_squat_m: float | None
    stern_squat_m: float | None
    midship_sinkage_m: float | None
    in_validity_range: bool
    notes: tuple[str, ...]


def empirical_case(hull, speed_m_s: float, water) -> EmpiricalCase:
    """The :class:`EmpiricalCase` of a :class:`solver.hull.SectionHull` at ``speed_m_s`` in
    ``water`` (:class:`solver.squat.Water`): particulars from the hull's hydrostatics (form
    coefficients capped at 1), the channel's width and outer depth where it has them."""
    hydro = hull.hydrostatics
    channel = water.channel
    return EmpiricalCase(
        lpp_m=hydro.lpp_m, beam_m=hydro.beam_m, draft_m=hydro.draft_m,
        block_coefficient=min(hydro.block_coefficient, 1.0), speed_m_s=speed_m_s,
        depth_m=water.depth_m, channel=channel.kind, width_m=getattr(channel, "width_m", None),
        outer_depth_m=getattr(channel, "outer_depth_m", None),
        waterplane_coefficient=min(hydro.waterplane_coefficient, 1.0),
        midship_coefficient=min(hydro.midship_coefficient, 1.0),
        displacement_m3=hydro.displacement_m3, gravity_m_s2=water.gravity_m_s2)
