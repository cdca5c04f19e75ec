"""A port's UKC policy: what net and gross under-keel clearance the check must leave.

The required net UKC is a fixed margin in metres, a percentage of the static draft, or the
larger (``rule="max"``) or smaller (``rule="min"``) of both; a gross UKC ratio ``h / T``
(water depth over static draft) may be required besides.  The wave allowance is taken at an
exceedance level: the most probable maximum over the exposure time (default), or the
clearance exceeded with a given probability over it (a probability of bottom touch, as
PROTIDE- and ProToel-style probabilistic rules).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from solver.errors import InputError

DEFAULT_EXPOSURE_S = 1800.0
"""Exposure time of a point check to the waves when the policy gives none, s (half an hour
in the waves at the point, the order of a pilot's passage through one reach)."""


@dataclass(frozen=True)
class Policy:
    """Required clearances.

    Parameters
    ----------
    net_ukc_m : float, optional
        Required net UKC, m.
    net_ukc_percent_of_draft : float, optional
        Required net UKC as a percentage of the static (deepest) draft.
    rule : {"max", "min"}
        With both criteria: the larger (default) or the smaller.
    gross_ukc_ratio : float, optional
        Least ``h / T`` (depth over static draft), > 1.
    wave_exceedance_probability : float, optional
        The wave allowance is the clearance exceeded with this probability over the exposure
        (absent: the most probable maximum).
    exposure_s : float
        Time in the waves the exceedance refers to, s.
    name : str
        A preset's name, or ``"custom"``.
    """

    net_ukc_m: float | None = None
    net_ukc_percent_of_draft: float | None = None
    rule: str = "max"
    gross_ukc_ratio: float | None = None
    wave_exceedance_probability: float | None = None
    exposure_s: float = DEFAULT_EXPOSURE_S
    name: str = "custom"
    source: str = ""

    def __post_init__(self):
        if (self.net_ukc_m is None and self.net_ukc_percent_of_draft is None
                and self.gross_ukc_ratio is None):
            raise InputError("policy", "a policy needs at least one criterion: net_ukc_m, "
                             "net_ukc_percent_of_draft or gross_ukc_ratio")
        if self.rule not in ("max", "min"):
            raise InputError("policy.rule", f"must be 'max' or 'min' (got {self.rule!r})")
        if self.net_ukc_m is not None and not (math.isfinite(self.net_ukc_m)
                                               and self.net_ukc_m >= 0.0):
            raise InputError("policy.net_ukc_m", "must be a finite clearance >= 0 m")
        if self.net_ukc_percent_of_draft is not None and not (
                0.0 <= self.net_ukc_percent_of_draft <= 100.0):
            raise InputError("policy.net_ukc_percent_of_draft", "must lie in 0-100 %")
        if self.gross_ukc_ratio is not None and not (1.0 <= self.gross_ukc_ratio <= 3.0):
            raise InputError("policy.gross_ukc_ratio", "must lie in 1-3 (depth over draft)")
        p = self.wave_exceedance_probability
        if p is not None and not (1e-9 <= p <= 0.5):
            raise InputError("policy.wave_exceedance_probability", "must lie in 1e-9..0.5")
        if not (math.isfinite(self.exposure_s) and self.exposure_s > 0.0):
            raise InputError("policy.exposure_s", "must be a positive time, s")

    def required_net_ukc_m(self, static_draft_m: float) -> float:
        """The net UKC this policy requires of a ship of static draft ``static_draft_m``."""
        values = []
        if self.net_ukc_m is not None:
            values.append(self.net_ukc_m)
        if self.net_ukc_percent_of_draft is not None:
            values.append(0.01 * self.net_ukc_percent_of_draft * static_draft_m)
        if not values:
            return 0.0
        return max(values) if self.rule == "max" else min(values)

    def describe(self) -> str:
        parts = []
        if self.net_ukc_m is not None:
            parts.append(f"{self.net_ukc_m:g} m")
        if self.net_ukc_percent_of_draft is not None:
            parts.append(f"{self.net_ukc_percent_of_draft:g} % of the static draft")
        text = (" or ".join(parts) + (" whichever is larger" if self.rule == "max" else
                                      " whichever is smaller")) if len(parts) == 2 else \
            "".join(parts)
        if self.gross_ukc_ratio is not None:
            text += ("; " if text else "") + f"h/T >= {self.gross_ukc_ratio:g}"
        return f"net UKC >= {text}" if parts else text


POLICY_PRESETS: dict[str, Policy] = {
    "net_10_percent": Policy(net_ukc_percent_of_draft=10.0, name="net_10_percent",
                             source="a common port rule: net UKC 10 % of the static draft"),
    "net_12_5_percent": Policy(net_ukc_percent_of_draft=12.5, name="net_12_5_percent",
                               source="net UKC 12.5 % of the static draft (the rule quoted for "
                                      "Antwerp's approaches)"),
    "net_15_percent_min_1_5_m": Policy(net_ukc_m=1.5, net_ukc_percent_of_draft=15.0,
                                       rule="max", name="net_15_percent_min_1_5_m",
                                       source="15 % of the static draft, at least 1.5 m"),
    "pianc_gross_1_10": Policy(gross_ukc_ratio=1.10, name="pianc_gross_1_10",
                               source="PIANC 2014 (Report 121), concept design: gross UKC ratio "
                                      "h/T >= 1.10 in sheltered water without waves"),
}
"""Named policies (``{"preset": NAME}`` in a request)."""
