"""The water a ship sails in: depth, density and the channel cross-section.

Three cross-sections, as in Gourlay (2008), "Slender-body methods for predicting ship squat",
Ocean Engineering 35(2):

- :class:`OpenWater` -- unrestricted water of constant depth ``h``;
- :class:`Canal` -- a rectangular canal of width ``W`` and depth ``h`` with vertical walls;
- :class:`DredgedChannel` -- a trench of width ``W`` and depth ``h`` dredged in surrounding
  water of depth ``h1 < h`` extending sideways to infinity.

Lateral positions (``track_offset_m``) are measured from the channel centreline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from solver.constants import (
    DENSITY_RANGE_KG_M3,
    GRAVITY_M_S2,
    GRAVITY_RANGE_M_S2,
    MAX_LENGTH_M,
    MIN_LENGTH_M,
    SEAWATER_DENSITY_KG_M3,
)
from solver.errors import InputError
from solver.validation import in_range


def length(value, name: str) -> float:
    """A width or depth, m, within the solver's limits."""
    return in_range(value, name, MIN_LENGTH_M, MAX_LENGTH_M, unit=" m")


@dataclass(frozen=True)
class OpenWater:
    """Open water of constant depth."""

    kind: str = field(default="open", init=False)


@dataclass(frozen=True)
class Canal:
    """Rectangular canal with vertical walls.

    Parameters
    ----------
    width_m : float
        Width between the walls, m.
    """

    width_m: float
    kind: str = field(default="canal", init=False)

    def __post_init__(self):
        object.__setattr__(self, "width_m", length(self.width_m, "channel.width_m"))


@dataclass(frozen=True)
class DredgedChannel:
    """Dredged channel: a trench of width ``W`` in shallower surrounding water.

    Parameters
    ----------
    width_m : float
        Width of the trench, m.
    outer_depth_m : float
        Depth of the surrounding water ``h1``, m (less than the trench depth).
    """

    width_m: float
    outer_depth_m: float
    kind: str = field(default="dredged", init=False)

    def __post_init__(self):
        object.__setattr__(self, "width_m", length(self.width_m, "channel.width_m"))
        object.__setattr__(self, "outer_depth_m",
                           length(self.outer_depth_m, "channel.outer_depth_m"))


Channel = OpenWater | Canal | DredgedChannel


@dataclass(frozen=True)
class Water:
    """Water depth, density and channel.

    Parameters
    ----------
    depth_m : float
        Undisturbed depth ``h`` (in the trench, for a dredged channel), m.
    density_kg_m3 : float
        Water density, kg/m^3.
    channel : OpenWater | Canal | DredgedChannel
    gravity_m_s2 : float
        Acceleration of gravity, m/s^2.
    """

    depth_m: float
    density_kg_m3: float = SEAWATER_DENSITY_KG_M3
    channel: Channel = field(default_factory=OpenWater)
    gravity_m_s2: float = GRAVITY_M_S2

    def __post_init__(self):
        object.__setattr__(self, "depth_m", length(self.depth_m, "water.depth_m"))
        object.__setattr__(self, "density_kg_m3",
                           in_range(self.density_kg_m3, "water.density_kg_m3",
                                    *DENSITY_RANGE_KG_M3, unit=" kg/m^3"))
        object.__setattr__(self, "gravity_m_s2",
                           in_range(self.gravity_m_s2, "water.gravity_m_s2",
                                    *GRAVITY_RANGE_M_S2, unit=" m/s^2"))
        if not isinstance(self.channel, OpenWater | Canal | DredgedChannel):
            raise InputError("water.channel", "must be open water, a canal or a dredged channel")
        if isinstance(self.channel, DredgedChannel) and \
                self.channel.outer_depth_m >= self.depth_m:
            raise InputError("water.channel.outer_depth_m",
                             f"the water outside the trench ({self.channel.outer_depth_m:g} m) "
                             f"must be shallower than the trench ({self.depth_m:g} m)")

    def depth_froude(self, speed_m_s: float) -> float:
        """Depth Froude number ``Fh = U / sqrt(g h)`` (Gourlay 2009, eq 2)."""
        return speed_m_s / math.sqrt(self.gravity_m_s2 * self.depth_m)

    def outer_depth_froude(self, speed_m_s: float) -> float | None:
        """Depth Froude number over the surrounding shallows of a dredged channel."""
        if isinstance(self.channel, DredgedChannel):
            return speed_m_s / math.sqrt(self.gravity_m_s2 * self.channel.outer_depth_m)
        return None
