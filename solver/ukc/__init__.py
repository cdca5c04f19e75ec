"""The under-keel clearance (UKC) check: every allowance against a port's policy.

- :mod:`solver.ukc.loading` -- the ship at her sailing drafts: re-flotation, the fresh-water
  allowance from displacement and waterplane area, KB, BM and GM;
- :mod:`solver.ukc.heel` -- heel in a turn and from beam wind, and the drop of the bilge;
- :mod:`solver.ukc.policy` -- the required net UKC (metres, % of draft, the larger of both),
  the gross UKC ratio, the wave exceedance level; named presets;
- :mod:`solver.ukc.check` -- the check at one place: the allowance table at each keel point,
  the verdict, the safe speed, the sailing draft, the speed-UKC table;
- :mod:`solver.ukc.tide` -- the water level: a series or harmonic constituents;
- :mod:`solver.ukc.transit` -- a route over the tide: the UKC along it for one departure and
  the tidal window over many.

Conventions: SI units; ``x`` forward from the AP, ``y`` to port; sinkage and every allowance
positive when it takes water from under the keel.
"""

from solver.ukc.check import (
    HeelInput,
    KeelPoint,
    Methods,
    PassingInput,
    Site,
    UkcCase,
    UkcResult,
    UkcShip,
    check_ukc,
    max_draft,
    max_speed,
    search_evaluations,
    speed_table,
)
from solver.ukc.heel import bilge_drop_m, heel_from_wind_rad, heel_in_turn_rad
from solver.ukc.loading import (
    fresh_water_sinkage_m,
    metacentric_height_m,
    refloat_wall_sided,
    transverse_metacentre_m,
)
from solver.ukc.policy import POLICY_PRESETS, Policy

__all__ = [
    "POLICY_PRESETS", "HeelInput", "KeelPoint", "Methods", "PassingInput", "Policy", "Site",
    "UkcCase", "UkcResult", "UkcShip", "bilge_drop_m", "check_ukc", "fresh_water_sinkage_m",
    "heel_from_wind_rad", "heel_in_turn_rad", "max_draft", "max_speed",
    "metacentric_height_m", "refloat_wall_sided", "search_evaluations", "speed_table",
    "transverse_metacentre_m",
]
