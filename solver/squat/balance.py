"""Hydrostatic balance: from vertical force and trim moment to sinkage and trim.

Quasi-steady balance (Gourlay 2009, eq 8-10; Tuck 1966):

    Z = -rho g A s_LCF          (8)      M_LCF = rho g I_LCF theta      (9)

with ``A`` the waterplane area and ``I_LCF`` its longitudinal second moment about the LCF
(eq 10).  Sinkage ``s`` is positive down and trim ``theta`` positive bow-down (radians).  For a
rigid hull the sinkage anywhere along it is ``s(x) = s_LCF + theta (x - x_LCF)``; at the FP
that is the bow sinkage, at the AP the stern sinkage (Gourlay 2009, s. 4).
"""

from __future__ import annotations

import numpy as np


def sinkage_from_force(force_up_n, density, gravity, waterplane_area):
    """LCF sinkage ``s = -Z / (rho g A)`` (eq 8), m, positive down; ``Z`` upward, N."""
    return -np.asarray(force_up_n) / (density * gravity * waterplane_area)


def trim_from_moment(moment_bow_down_nm, density, gravity, waterplane_inertia):
    """Trim ``theta = M_LCF / (rho g I_LCF)`` (eq 9), rad, positive bow-down."""
    return np.asarray(moment_bow_down_nm) / (density * gravity * waterplane_inertia)


def sinkage_at(x, sinkage_lcf, trim_rad, lcf):
    """Sinkage of the hull at ``x`` (m from the AP) for a rigid hull, m, positive down."""
    return np.asarray(sinkage_lcf) + np.asarray(trim_rad) * (x - lcf)
