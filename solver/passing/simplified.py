"""Simplified maximum sinkage of two similar ships passing (Gourlay 2009, s. 8, eq 21-27).

For identical hulls, the largest LCF, bow and stern sinkage during a head-on or overtaking
encounter follow from the steady values and a dimensionless function of the scaled
separation ``eta = y_p sqrt(1 - F_p^2) / L`` (``L`` the submerged length):

    s_LCF,max   = (1 + eps_LCF) s_LCF,steady                                   (21)
    eps_X       = U_p^2 sqrt(1 - F_h^2) / (U^2 sqrt(1 - F_p^2)) f_X(eta)        (22, 26)
    f_LCF(eta)  = 1 / (2.2 + 9.4 eta^2)                                         (24)
    s_bow,max   = s_bow,steady + eps_bow s_LCF,steady,   f_bow   = 1 / (0.5 + 8.5 eta^2)
    s_stern,max = s_stern,steady + eps_stern s_LCF,steady, f_stern = 1 / (0.5 + 8.6 eta^2)
                                                                               (25, 27)

The fits were made for a containership and a bulk carrier, base ship at 10 kn, passing ship
at 5-15 kn, separations 0.5-4 submerged lengths (s. 8.1; overtaking s. 8.2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

FIT_SEPARATION_RANGE = (0.5, 4.0)   # y_p / L of the paper's data
FIT_SPEED_RATIO_RANGE = (0.5, 1.5)  # U_p / U of the paper's data (5-15 kn against 10 kn)


def f_lcf(eta: float) -> float:
    """Eq 24."""
    return 1.0 / (2.2 + 9.4 * eta * eta)


def f_bow(eta: float) -> float:
    """Eq 27 (bow)."""
    return 1.0 / (0.5 + 8.5 * eta * eta)


def f_stern(eta: float) -> float:
    """Eq 27 (stern)."""
    return 1.0 / (0.5 + 8.6 * eta * eta)


def speed_factor(froude_base: float, froude_passing: float, speed_base: float,
                 speed_passing: float) -> float:
    """``U_p^2 sqrt(1 - F_h^2) / (U^2 sqrt(1 - F_p^2))`` of eq 22 and 26."""
    return (speed_passing ** 2 * math.sqrt(1.0 - froude_base ** 2)
            / (speed_base ** 2 * math.sqrt(1.0 - froude_passing ** 2)))


def scaled_separation(separation: float, froude_passing: float, length: float) -> float:
    """``eta = y_p sqrt(1 - F_p^2) / L``."""
    return separation * math.sqrt(1.0 - froude_passing ** 2) / length


@dataclass(frozen=True)
class SimplifiedEstimate:
    """Eq 21-27 for one ship taken as the base ship (SI, sinkage positive down)."""

    eta: float
    eps_lcf: float
    eps_bow: float
    eps_stern: float
    max_sinkage_lcf_m: float
    max_bow_sinkage_m: float
    max_stern_sinkage_m: float
    in_validity_range: bool
    notes: tuple[str, ...]


def simplified_estimate(steady, speed_base: float, speed_passing: float, froude_base: float,
                        froude_passing: float, separation: float,
                        length: float) -> SimplifiedEstimate | None:
    """Eq 21-27 for the base ship whose steady squat is ``steady`` (a SquatResult).

    Returns ``None`` when the formulae cannot be applied (base ship stopped or nearly so,
    either ship supercritical).
    """
    if not speed_base ** 2 > 0.0 or froude_base >= 1.0 or froude_passing >= 1.0:
        return None  # stopped (or so slow that U^2 underflows), or supercritical
    eta = scaled_separation(separation, froude_passing, length)
    factor = speed_factor(froude_base, froude_passing, speed_base, speed_passing)
    if not math.isfinite(factor):
        return None  # the base ship nearly stopped beside a moving one
    eps_l, eps_b, eps_s = factor * f_lcf(eta), factor * f_bow(eta), factor * f_stern(eta)
    notes = []
    ratio = separation / length
    lo, hi = FIT_SEPARATION_RANGE
    if not lo <= ratio <= hi:
        notes.append(f"separation {ratio:.2f} submerged lengths outside the fitted {lo}-{hi}")
    speed_ratio = speed_passing / speed_base
    lo, hi = FIT_SPEED_RATIO_RANGE
    if not lo <= speed_ratio <= hi:
        notes.append(f"speed ratio {speed_ratio:.2f} outside the fitted {lo}-{hi}")
    return SimplifiedEstimate(
        eta=eta, eps_lcf=eps_l, eps_bow=eps_b, eps_stern=eps_s,
        max_sinkage_lcf_m=(1.0 + eps_l) * steady.sinkage_lcf_m,
        max_bow_sinkage_m=steady.bow_sinkage_m + eps_b * steady.sinkage_lcf_m,
        max_stern_sinkage_m=steady.stern_sinkage_m + eps_s * steady.sinkage_lcf_m,
        in_validity_range=not notes, notes=tuple(notes),
    )
