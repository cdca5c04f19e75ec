"""Wave-induced vertical motion of a ship: the wave allowance of an under-keel clearance check.

- :mod:`solver.seakeeping.spectra` -- Pierson-Moskowitz, JONSWAP and TMA spectra, sea-state
  checks;
- :mod:`solver.seakeeping.closed_form` -- heave, pitch and roll RAOs of any ship from its
  particulars (Jensen, Mansour & Olsen 2004) with the finite-depth incident wave;
- :mod:`solver.seakeeping.raos` -- tabulated RAOs (e.g. of a 3-D panel run), interpolated;
- :mod:`solver.seakeeping.response` -- keel-point motion spectra, moments, the most probable
  maximum and the probability of exceeding a clearance over an exposure.

Entry point: :func:`keel_motion`.
"""

from solver.seakeeping.closed_form import MotionShip, Raos, closed_form_raos
from solver.seakeeping.raos import RaoTable, heading_to_beta_deg
from solver.seakeeping.response import (
    KeelMotion,
    MotionOptions,
    SeaState,
    WaveComponent,
    encounter_spectrum,
    exceedance_probability,
    keel_motion,
    most_probable_maximum,
)
from solver.seakeeping.spectra import (
    jonswap,
    kitaigorodskii_factor,
    pierson_moskowitz,
    spectral_moment,
    tma,
)

__all__ = [
    "KeelMotion", "MotionOptions", "MotionShip", "RaoTable", "Raos", "SeaState",
    "WaveComponent", "closed_form_raos", "encounter_spectrum", "exceedance_probability",
    "heading_to_beta_deg", "jonswap", "keel_motion", "kitaigorodskii_factor",
    "most_probable_maximum", "pierson_moskowitz", "spectral_moment", "tma",
]
