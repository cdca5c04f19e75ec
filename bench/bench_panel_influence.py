"""Benchmark: influence-matrix assembly against panel count, with the bare LAPACK solve as the
floor (run by hand: ``python bench/bench_panel_influence.py [max_panels]``).

For Wigley-hull meshes of about 1,000 to 8,000 panels, prints per size:

- ``S+dn``: assembly of the potential and normal-velocity matrices (the source formulation:
  two n x n matrices), unbounded fluid;
- ``+dip``: the same plus the dipole matrix (the direct formulation: three matrices);
- ``+bed``: ``S+dn`` with the seabed image of Yuan, Incecik & Day 2014 eq 39 (twice the pairs);
- ``solve``: ``numpy.linalg.solve`` of the real n x n system with 6 right-hand sides (one per
  rigid-body mode), and ``csolve`` of a complex one (the per-frequency system of the later
  free-surface problems), the floor any per-frequency cost is measured against;
- the memory of one n x n float64 matrix.

Assembly is done once per geometry; every frequency and problem reuses it.  Times are
averages after a warm-up call (``bench/timing.py``).
"""

from __future__ import annotations

import sys

import numpy as np
from timing import per_call

from solver.hull import wigley_hull
from solver.panel import ImageSystem, hull_mesh, influence_matrices

SIZES = ((50, 10), (70, 14), (100, 20), (125, 25), (200, 20))  # 1000 ... 8000 panels


def main(max_panels: int = 8000) -> None:
    hull = wigley_hull()
    rng = np.random.default_rng(0)
    print("influence assembly, Wigley hull (L = 100 m), numpy "
          f"{np.__version__}; times in s")
    print(f"{'panels':>7} {'S+dn':>7} {'+dip':>7} {'+bed':>7} {'solve':>7} {'csolve':>7} "
          f"{'S+dn/solve':>10} {'MB/matrix':>9}")
    for n_length, n_girth in SIZES:
        mesh = hull_mesh(hull, n_length, n_girth)
        n = mesh.n_panels
        if n > max_panels:
            break
        repeat = 3 if n <= 2000 else 1   # per_call adds one warm-up call
        source = per_call(lambda m=mesh: influence_matrices(m, velocity=False), repeat)
        direct = per_call(lambda m=mesh: influence_matrices(m, velocity=False, dipole=True), repeat)
        seabed = per_call(lambda m=mesh: influence_matrices(m, velocity=False,
                                                         images=ImageSystem(depth_m=12.0)),
                       repeat)
        matrix = rng.standard_normal((n, n)) + n * np.eye(n)
        rhs = rng.standard_normal((n, 6))
        solve = per_call(lambda a=matrix, b=rhs: np.linalg.solve(a, b), repeat)
        cmatrix = matrix + 1j * rng.standard_normal((n, n))
        csolve = per_call(lambda a=cmatrix, b=rhs: np.linalg.solve(a, b), repeat)
        del matrix, cmatrix
        print(f"{n:7d} {source:7.2f} {direct:7.2f} {seabed:7.2f} {solve:7.2f} {csolve:7.2f} "
              f"{source / solve:10.2f} {n * n * 8 / 2 ** 20:9.0f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 8000)
