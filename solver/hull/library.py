"""The bundled library of named hulls.

Every entry builds a :class:`~solver.hull.sections.SectionHull` at its design draft; any of
them can be geometrically scaled (:func:`library_hull` with ``scale``).

- ``wigley`` -- the analytic parabolic Wigley hull, L = 100 m, B = 10 m, T = 6.25 m.
- ``series60_cb060`` ... ``series60_cb080`` -- the five Series 60 parents (Todd 1963),
  integrated from their published offsets at Lpp = 121.92 m (400 ft).
- ``gourlay_containership`` -- the Panamax containership of Gourlay 2009 Table 1 (an S-175 scaled
  by 1.268), generated from its published particulars.
- ``gourlay_bulk_carrier`` -- the bulk carrier of Gourlay 2009 Table 3 (a JSRI 1704B), generated
  from its published particulars.
- ``yuan_supply_ship``, ``yuan_frigate`` -- Model 1 of Yuan, Incecik & Day 2014 section 5.1
  (Table 1, after Li 2001): the full-scale supply ship (Ship_a) and frigate (Ship_b), generated from
  their published particulars.
- ``ronaess_tanker``, ``ronaess_lng_carrier`` -- Model 2 of Yuan, Incecik & Day 2014 section 5.2
  (Table 2, after Ronaess 2002): the model-scale tanker (Ship_a) and LNG carrier (Ship_b), generated
  from their published particulars.

None of these six ships' lines are public here: their hulls are parametric forms that
reproduce the published Lpp, beam, draft, block coefficient or displacement, and whichever
of C_WP, LCB, LCF and submerged extremities the source gives
(:mod:`solver.hull.particulars`), not the actual lines.  For the four Yuan, Incecik & Day 2014 ships
the LCB is taken at the published longitudinal centre of gravity (a ship floating at rest has its
LCB and LCG on one vertical); their wave cases (mass properties, set-up, restraints) are in
:mod:`solver.panel.cases`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache, lru_cache

from solver.errors import InputError
from solver.hull.offsets import SERIES60_BLOCK_COEFFICIENTS, series60_parent
from solver.hull.particulars import Particulars, hull_from_particulars
from solver.hull.sections import SectionHull
from solver.hull.wigley import wigley_hull


@dataclass(frozen=True)
class LibraryEntry:
    """One bundled hull: its name, what it is, where it comes from, and how to build it."""

    name: str
    description: str
    source: str
    build: Callable[[], SectionHull]


def _containership() -> SectionHull:
    lpp = 221.9
    particulars = Particulars(
        lpp_m=lpp, beam_m=32.20, draft_m=12.05, displacement_m3=49_210.0,
        lcb_m=lpp * (0.5 - 0.014), lcf_m=lpp * (0.5 - 0.040),
        aft_extremity_m=4.1, forward_extremity_m=2.2)
    return hull_from_particulars(particulars, name="gourlay_containership")


def _bulk_carrier() -> SectionHull:
    lpp = 240.0
    particulars = Particulars(
        lpp_m=lpp, beam_m=36.92, draft_m=13.36, displacement_m3=94_980.0,
        lcb_m=lpp * (0.5 + 0.026), lcf_m=lpp * (0.5 - 0.003),
        aft_extremity_m=6.0, forward_extremity_m=6.2)
    return hull_from_particulars(particulars, name="gourlay_bulk_carrier")


def _seed001_hull(name: str, lpp_m: float, beam_m: float, draft_m: float,
                  block_coefficient: float, lcg_from_midships_m: float,
                  waterplane_coefficient: float | None = None) -> Callable[[], SectionHull]:
    """Builder of a Yuan, Incecik & Day 2014 section 5 hull from its Table 1/2 particulars.

    The LCB is put at the table's longitudinal centre of gravity (``x_G`` from midships,
    positive forward): a ship floating at rest has its centres of buoyancy and gravity on one
    vertical.  The hull shape follows the table's block coefficient (not its displacement,
    which for the Ronaess tanker disagrees with ``C_B L B T`` by 3.9 %).
    """
    def build() -> SectionHull:
        particulars = Particulars(
            lpp_m=lpp_m, beam_m=beam_m, draft_m=draft_m, block_coefficient=block_coefficient,
            waterplane_coefficient=waterplane_coefficient,
            lcb_m=0.5 * lpp_m + lcg_from_midships_m)
        return hull_from_particulars(particulars, name=name)
    return build


_YUAN_SOURCE = ("Yuan, Incecik & Day (2014), 'Verification of a new radiation condition for "
                "two ships advancing in waves', section 5.1 and Table 1, after Li (2001)")
_RONAESS_SOURCE = ("Yuan, Incecik & Day (2014), 'Verification of a new radiation condition for "
                   "two ships advancing in waves', section 5.2 and Table 2, after Ronaess (2002)")
_ESTIMATED_ALL = "C_M (Kerlen), C_WP (Series 60 regression) and the LCF"
_ESTIMATED_CM_LCF = "C_M (Kerlen) and the LCF"
_NOT_PUBLIC = ("Its lines are not public: this is a parametric form generated from those "
               "particulars (solver.hull.particulars), with {estimated} estimated.")


def _series60(cb: float) -> Callable[[], SectionHull]:
    return lambda: series60_parent(cb)


_ENTRIES = [
    LibraryEntry("wigley", "Analytic Wigley hull (parabolic waterplane and sections), "
                 "L = 100 m, B = 10 m, T = 6.25 m, Cb = 4/9.", "Wigley (1934); analytic",
                 lambda: wigley_hull(100.0, 10.0, 6.25, n_stations=81)),
    *[LibraryEntry(f"series60_cb{round(cb * 100):03d}",
                   f"Series 60 parent form, Cb {cb:.2f}, Lpp 121.92 m, integrated from the "
                   "published offsets at the design draft.",
                   "Todd (1963), DTMB Report 1712", _series60(cb))
      for cb in SERIES60_BLOCK_COEFFICIENTS],
    LibraryEntry("gourlay_containership",
                 "Panamax containership of Gourlay's passing-ship paper (S-175 scaled by "
                 "1.268): Lpp 221.9 m, B 32.2 m, T 12.05 m, 49,210 m3, LCB 1.4 % Lpp aft and "
                 "LCF 4.0 % Lpp aft of midships, bulb 2.2 m ahead of the FP, waterline 4.1 m "
                 "behind the AP. The S-175 lines are not public here: this is a parametric "
                 "form generated from those particulars.",
                 "Gourlay, 'Sinkage and trim of two ships passing each other on parallel "
                 "courses', Table 1", _containership),
    LibraryEntry("gourlay_bulk_carrier",
                 "Bulk carrier of Gourlay's passing-ship paper (JSRI 1704B at full load): Lpp "
                 "240 m, B 36.92 m, T 13.36 m, 94,980 m3, LCB 2.6 % Lpp forward and LCF 0.3 % "
                 "Lpp aft of midships, bulb 6.2 m ahead of the FP, waterline 6.0 m behind the "
                 "AP. The 1704B lines are not public here: this is a parametric form generated "
                 "from those particulars.",
                 "Gourlay, 'Sinkage and trim of two ships passing each other on parallel "
                 "courses', Table 3", _bulk_carrier),
    LibraryEntry("yuan_supply_ship",
                 "Supply ship (Ship_a of Model 1, full scale) of Yuan et al.'s two-ship wave "
                 "paper: Lpp 180 m, B 30.633 m, T 8.5 m, C_B 0.588 (27,559 m3; x 1.025 t/m3 "
                 "= 28,248 t against the table's 28,223.3 t: consistent within 0.1 %), LCB "
                 "taken at the table's LCG, 1.688 m aft of midships (at rest LCB = LCG). "
                 + _NOT_PUBLIC.format(estimated=_ESTIMATED_ALL),
                 _YUAN_SOURCE,
                 _seed001_hull("yuan_supply_ship", 180.0, 30.633, 8.5, 0.588, -1.688)),
    LibraryEntry("yuan_frigate",
                 "Frigate (Ship_b of Model 1, full scale) of Yuan et al.'s two-ship wave "
                 "paper: Lpp 122 m, B 14.78 m, T 4.5 m, C_B 0.484 (3,927 m3; x 1.025 t/m3 = "
                 "4,025 t against the table's 4,023.7 t: consistent within 0.1 %), LCB taken "
                 "at the table's LCG, 3.284 m forward of midships (at rest LCB = LCG). "
                 + _NOT_PUBLIC.format(estimated=_ESTIMATED_CM_LCF)
                 + " Table 1 gives no waterplane coefficient: C_WP 0.75, usual for a frigate, "
                 "is assumed (the merchant-ship estimate, 0.63 at C_P 0.52 below the Series 60 "
                 "range, would put the transverse metacentre, KM about 6.0 m, below the "
                 "table's centre of gravity, KG 6.55 m: an unstable ship; with 0.75, GM is "
                 "about 0.9 m and the roll period about 10 s).",
                 _YUAN_SOURCE,
                 _seed001_hull("yuan_frigate", 122.0, 14.78, 4.5, 0.484, 3.284, 0.75)),
    LibraryEntry("ronaess_tanker",
                 "Tanker model (Ship_a of Model 2, model scale) of Ronaess's two-ship "
                 "experiments as used by Yuan et al.: Lpp 3.76 m, B 0.625 m, T 0.232 m, C_B "
                 "0.83, C_WP 0.90, LCB taken at the table's LCG, 0.086 m forward of midships "
                 "(at rest LCB = LCG). The hull follows the block coefficient: C_B L B T = "
                 "0.4525 m3, while the table's displacement 0.4355 t is 0.4355 m3 of fresh "
                 "tank water (C_B 0.799): the table is inconsistent by 3.9 %. "
                 + _NOT_PUBLIC.format(estimated=_ESTIMATED_CM_LCF),
                 _RONAESS_SOURCE,
                 _seed001_hull("ronaess_tanker", 3.76, 0.625, 0.232, 0.83, 0.086, 0.90)),
    LibraryEntry("ronaess_lng_carrier",
                 "LNG carrier model (Ship_b of Model 2, model scale) of Ronaess's two-ship "
                 "experiments as used by Yuan et al.: Lpp 2.28 m, B 0.387 m, T 0.124 m, C_B "
                 "0.68 (0.0744 m3 against the table's 0.074 t of fresh water: consistent "
                 "within 0.6 %), C_WP 0.79, LCB taken at the table's LCG, 0.01 m aft of "
                 "midships (at rest LCB = LCG). " + _NOT_PUBLIC.format(estimated=_ESTIMATED_CM_LCF),
                 _RONAESS_SOURCE,
                 _seed001_hull("ronaess_lng_carrier", 2.28, 0.387, 0.124, 0.68, -0.010, 0.79)),
]
HULL_LIBRARY: dict[str, LibraryEntry] = {entry.name: entry for entry in _ENTRIES}


def library_names() -> list[str]:
    """Names of the bundled hulls."""
    return list(HULL_LIBRARY)


@cache
def _base_hull(name: str) -> SectionHull:
    return HULL_LIBRARY[name].build()


@lru_cache(maxsize=256)
def library_hull(name: str, scale: float = 1.0) -> SectionHull:
    """A bundled hull, geometrically scaled by ``scale`` (lengths x s, areas x s^2).

    Raises
    ------
    InputError
        Unknown name (field ``library``) or a non-positive scale (field ``scale``).
    """
    if name not in HULL_LIBRARY:
        raise InputError("library", f"unknown hull {name!r}; bundled hulls: "
                         + ", ".join(HULL_LIBRARY))
    hull = _base_hull(name)
    return hull if scale == 1.0 else hull.scaled(scale, name=f"{name} x{scale:g}")
