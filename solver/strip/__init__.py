"""Strip theory for the heave, pitch, sway and roll of a ship with forward speed (an
independent check of the 3-D panel method, and the fast wave response of the UKC check).

- :mod:`solver.strip.sections` -- 2-D added mass and damping of ship sections in deep water
  by Frank's (1967) close-fit source method (heave; sway and roll), with the section
  integrals of the heave wave excitation;
- :mod:`solver.strip.finite_depth` -- the same in finite depth for the rectangle of each
  section's beam and area, by matched eigenfunction expansions, tabulated over frequency;
- :mod:`solver.strip.stf` -- the motions of Salvesen, Tuck & Faltinsen (1970) in regular
  waves: coupled heave and pitch with the forward-speed terms, coupled sway and roll (yaw
  held), Froude-Krylov and diffraction excitation, RAOs.
"""

from solver.strip.sections import SectionCoefficients, section_coefficients, semicircle_contour
from solver.strip.stf import (
    StripHull,
    StripResult,
    strip_hull_from_half_breadth,
    strip_hull_from_section_hull,
    strip_theory_motions,
    wigley_strip_hull,
)

__all__ = [
    "SectionCoefficients", "StripHull", "StripResult", "section_coefficients",
    "semicircle_contour", "strip_hull_from_half_breadth", "strip_hull_from_section_hull",
    "strip_theory_motions", "wigley_strip_hull",
]
