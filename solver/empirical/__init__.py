"""Empirical squat formulas of the PIANC WG 121 (2014) set and their relatives.

ICORELS (1980), Huuska (1976)/Guliev (1971), Barrass (2004), Eryuzlu et al. (1994),
Römisch (1989), Yoshimura (1986), Hooft (1974), Millward (1990/1992) and Norrbin (1986), each
returning its squat in metres (positive down), whether the case lies inside the formula's
stated validity range and, if not, which conditions it violates.

>>> from solver.empirical import EmpiricalCase, evaluate_all
>>> case = EmpiricalCase(lpp_m=225.0, beam_m=32.2, draft_m=12.0, block_coefficient=0.8,
...                      speed_m_s=5.0, depth_m=14.4)
>>> [r.name for r in evaluate_all(case)][:3]
['icorels', 'huuska_guliev', 'barrass']
"""

from solver.empirical.case import EmpiricalCase, EmpiricalResult, empirical_case
from solver.empirical.formulas import FORMULAS, evaluate_all

__all__ = ["FORMULAS", "EmpiricalCase", "EmpiricalResult", "empirical_case", "evaluate_all"]
