"""Benchmark: a whole 3-D panel encounter (run by hand: `python bench/bench_panel_encounter.py`).

The paper's sample case (Gourlay 2009: two containerships of Table 1, 15 m deep, 200 m apart,
head-on at 15 kn), each hull of about 1,500 panels (``--length`` x ``--girth`` x 2), 100
positions.  Prints the time to build and factorise each hull's own block (once), the time per
position (two cross blocks and the block Gauss-Seidel solve), what one full dense solve of
the coupled system costs for comparison, and the whole encounter.

Measured (2026-12-13, this 2-core machine, 1500 panels per hull, 100 positions): own block
4.0 s per hull, a cross block 0.32 s (the far-field logarithm only, 200 m apart in 15 m),
dense solve of the 3000 system 0.57 s, 0.55 s per position (at most 6 Gauss-Seidel
iterations), whole encounter 63 s; a position solved from scratch would cost about 9.2 s.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from solver.constants import knots_to_m_s
from solver.hull.library import library_hull
from solver.panel.encounter import MeshDensity, _Hull, panel_encounter
from solver.panel.layer import layer_influence
from solver.passing import EncounterShip
from solver.squat import Water


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--length", type=int, default=75)
    parser.add_argument("--girth", type=int, default=10)
    parser.add_argument("--positions", type=int, default=100)
    args = parser.parse_args()
    hull = library_hull("gourlay_containership")
    water = Water(15.0)
    density = MeshDensity(args.length, args.girth)
    start = time.perf_counter()
    built = _Hull.build(hull, density, water.depth_m)
    own = time.perf_counter() - start
    m = built.mesh.n_panels
    placed_a = built.placed(0.0, 0.0, 1.0)
    placed_b = built.placed(50.0, 200.0, -1.0)
    start = time.perf_counter()
    cross = layer_influence(placed_b, water.depth_m, placed_a.centroids,
                            normals=placed_a.normals)
    cross_s = time.perf_counter() - start
    full = np.block([[built.system, cross.normal_velocity],
                     [cross.normal_velocity.T, built.system]])
    start = time.perf_counter()
    np.linalg.solve(full, np.ones((2 * m, 1)))
    dense_s = time.perf_counter() - start
    speed = knots_to_m_s(15.0)
    ships = EncounterShip(hull, speed, label="a"), EncounterShip(hull, speed, label="b")
    start = time.perf_counter()
    run = panel_encounter(*ships, water, "head_on", 200.0, density=density,
                          n_positions=args.positions)
    whole = time.perf_counter() - start
    per_position = (whole - 2 * own) / args.positions
    print(f"panels per hull: {m} ({args.length} x {args.girth} x 2), positions: "
          f"{args.positions}")
    print(f"own block (influence + LU), once per hull: {own:8.2f} s")
    print(f"one cross block ({m} x {m}):              {cross_s:8.3f} s")
    print(f"dense solve of the coupled {2 * m} system:  {dense_s:8.3f} s")
    print(f"per position (2 cross blocks + Gauss-Seidel, {max(run.gauss_seidel_iterations)} "
          f"iterations at most): {per_position:8.3f} s")
    full = 2 * own + 2 * cross_s + dense_s
    print(f"one full solve of a position from scratch (both own blocks, both cross blocks, "
          f"dense solve): {full:8.2f} s = {full / per_position:.0f} x a position here")
    print(f"whole encounter:                          {whole:8.1f} s")
    a = run.result.ships[0]
    print(f"ship a: steady LCF sinkage {a.steady.sinkage_lcf_m:.3f} m, peak "
          f"{a.peak_sinkage_lcf.value:.3f} m at x_cc = {a.peak_sinkage_lcf.x_cc_m:.0f} m, "
          f"trim {np.degrees(a.peak_trim_bow_down.value):.3f} deg bow-down peak")


if __name__ == "__main__":
    main()
