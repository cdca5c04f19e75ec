"""Two ships on parallel courses: passing-ship sinkage and trim (Gourlay 2009)."""

from solver.passing.dynamics import HeavePitchCoefficients, table2_coefficients
from solver.passing.encounter import (
    KINDS,
    EncounterResult,
    EncounterShip,
    Peak,
    ShipHistory,
    encounter,
    position_grid,
)
from solver.passing.simplified import SimplifiedEstimate, f_bow, f_lcf, f_stern

__all__ = ["KINDS", "EncounterResult", "EncounterShip", "HeavePitchCoefficients", "Peak",
           "ShipHistory", "SimplifiedEstimate", "encounter", "f_bow", "f_lcf", "f_stern",
           "position_grid", "table2_coefficients"]
