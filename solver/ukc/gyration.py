"""Default radii of gyration by ship type, each with its published source.

The wave response (``solver.seakeeping.closed_form.MotionShip``) takes the roll radius of
gyration *with the added inertia* -- the one that sets the natural roll period,
``T_4 = 2 pi r44 / sqrt(g GM)`` -- and the pitch radius of gyration of the mass.  When the
request gives neither, the check takes them from the ship's type:

``unspecified`` (the default)
    Roll: the roll period of the IMO weather criterion, ``T = 2 C B / sqrt(GM)`` with
    ``C = 0.373 + 0.023 B/d - 0.043 L/100`` (IMO 2008, Intact Stability Code, Part A 2.3),
    i.e. ``r44 = C B sqrt(g) / pi``.  Pitch: ``L / sqrt(12)``, the homogeneous box of Jensen,
    Mansour & Olsen (2004).  (What the check used before ship types existed.)
``tanker``, ``bulk_carrier``
    Roll: ``k_r = 0.35 B`` in the full load condition, IACS Common Structural Rules for Bulk
    Carriers and Oil Tankers (2015), Pt 1, Ch 4, Sec 3, [2.1.1], Table 1 (oil tankers) and
    Table 2 (bulk carriers, homogeneous loading); the rules' roll period ``T = 2.3 pi k_r /
    sqrt(g GM)`` puts the added inertia in the factor 2.3 / 2, so ``r44 = 1.15 k_r``.  The
    full-load value is taken because the UKC matters at the deep drafts.  Pitch: ``0.25 L``
    (Journee & Massie 2001, *Offshore Hydromechanics*, TU Delft, ch. 6: ``k_yy`` 0.22 L to
    0.28 L for ships).
``container_ship``, ``general_cargo``, ``ro_ro_passenger``, ``lng_carrier``
    Roll: the IMO weather criterion's roll period as for ``unspecified`` (the Code's
    formula is the one published for every cargo and passenger ship; the class rules give
    tabulated radii only for tankers and bulk carriers).  Pitch: ``0.25 L`` (Journee &
    Massie 2001).

Give the ship's own radii (``roll_radius_m``, ``pitch_radius_m``) whenever the loading
manual has them: these defaults are for a ship described by its hull alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from solver.errors import InputError
from solver.seakeeping.closed_form import imo_roll_radius_m
from solver.validation import positive

SHIP_TYPES = ("unspecified", "tanker", "bulk_carrier", "container_ship", "general_cargo",
              "ro_ro_passenger", "lng_carrier")
"""The ship types of :func:`default_radii` (``unspecified``: the default)."""

CSR_FULL_LOAD_ROLL_RADIUS_BEAM = 0.35
"""IACS CSR (2015) Pt 1 Ch 4 Sec 3 Tables 1-2: ``k_r / B`` in the full load condition."""
CSR_ROLL_PERIOD_FACTOR = 2.3
"""IACS CSR (2015) Pt 1 Ch 4 Sec 3 [2.1.1]: ``T = 2.3 pi k_r / sqrt(g GM)``."""
PITCH_RADIUS_LENGTH = 0.25
"""Journee & Massie (2001) ch. 6: ``k_yy / L`` of ships (0.22 to 0.28)."""

IMO_SOURCE = ("IMO 2008 Intact Stability Code, Part A 2.3: T = 2 C B / sqrt(GM), C = 0.373 "
              "+ 0.023 B/d - 0.043 L/100, r44 = C B sqrt(g) / pi")
CSR_SOURCE = ("IACS Common Structural Rules for Bulk Carriers and Oil Tankers 2015, Pt 1 Ch 4 "
              "Sec 3 [2.1.1], Tables 1-2: k_r = 0.35 B at full load, T = 2.3 pi k_r / "
              "sqrt(g GM), so r44 = 1.15 k_r with the added inertia")
BOX_SOURCE = "L / sqrt(12), the homogeneous box of Jensen, Mansour & Olsen 2004"
PITCH_SOURCE = "0.25 L, Journee & Massie 2001 Offshore Hydromechanics ch. 6 (0.22-0.28 L)"


@dataclass(frozen=True)
class GyrationDefaults:
    """The default radii of gyration of a ship type, with their sources.

    Attributes
    ----------
    roll_radius_m : float
        Roll radius of gyration with the added inertia, m.
    pitch_radius_m : float
        Pitch radius of gyration of the mass, m.
    roll_source, pitch_source : str
        Where each comes from (author or organisation, year, clause or equation).
    """

    roll_radius_m: float
    pitch_radius_m: float
    roll_source: str
    pitch_source: str


def default_radii(ship_type: str, lpp_m: float, beam_m: float,
                  draft_m: float) -> GyrationDefaults:
    """The default radii of gyration of a ship of ``ship_type`` (module notes).

    Parameters
    ----------
    ship_type : str
        One of :data:`SHIP_TYPES`.
    lpp_m, beam_m, draft_m : float
        Length between perpendiculars, beam and mean draft, m.

    Returns
    -------
    GyrationDefaults

    Raises
    ------
    InputError
        An unknown ship type (``ship.ship_type``), or a dimension that is not positive.
    """
    if ship_type not in SHIP_TYPES:
        raise InputError("ship.ship_type", f"must be one of {', '.join(SHIP_TYPES)} (got "
                         f"{ship_type!r})")
    lpp = positive(lpp_m, "ship.lpp_m")
    beam = positive(beam_m, "ship.beam_m")
    draft = positive(draft_m, "ship.draft_m")
    if ship_type in ("tanker", "bulk_carrier"):
        roll = CSR_ROLL_PERIOD_FACTOR / 2.0 * CSR_FULL_LOAD_ROLL_RADIUS_BEAM * beam
        roll_source = CSR_SOURCE
    else:
        roll, roll_source = imo_roll_radius_m(lpp, beam, draft), IMO_SOURCE
    if ship_type == "unspecified":
        pitch, pitch_source = lpp / math.sqrt(12.0), BOX_SOURCE
    else:
        pitch, pitch_source = PITCH_RADIUS_LENGTH * lpp, PITCH_SOURCE
    return GyrationDefaults(roll, pitch, roll_source, pitch_source)


__all__ = ["SHIP_TYPES", "GyrationDefaults", "default_radii"]
