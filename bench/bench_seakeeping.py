"""Benchmark: the wave allowance of one UKC check, ``keel_motion`` (run by hand:
`python bench/bench_seakeeping.py [repeats]`).

Times warm calls (min and median of the repeats) for
- one long-crested JONSWAP sea in 15 m of water (TMA), closed-form RAOs, four keel points;
- swell + short-crested wind sea (two components, 24 directions), the same points;
- the same two-component sea with tabulated RAOs (a 60 x 7 table, as from a panel run);
beside references measured in the same run on arrays of the same size: the complex
``|z|^2 @ weights`` of the keel points (a plain numpy product), and one ``np.exp`` over the
flattened frequency-direction list, so that the figures can be read against the machine.
"""

from __future__ import annotations

import sys

import numpy as np
from timing import timings

from solver.seakeeping import (
    MotionShip,
    RaoTable,
    SeaState,
    WaveComponent,
    closed_form_raos,
    keel_motion,
)


def main() -> None:
    repeat = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    ship = MotionShip(200.0, 32.0, 12.0, 0.7, 2.0)
    x, y = [0.0, 200.0, 100.0, 100.0], [0.0, 0.0, 16.0, -16.0]
    one = SeaState((WaveComponent(2.0, 10.0, 250.0),), 15.0)
    two = SeaState((WaveComponent(1.0, 14.0, 200.0),
                    WaveComponent(1.5, 6.0, 270.0, spreading_s=4.0)), 15.0)
    w = np.linspace(0.1, 3.0, 60)
    b = np.linspace(0.0, 180.0, 7)
    r = closed_form_raos(ship, w[:, None], np.radians(b)[None, :], 4.0, 15.0)
    table = RaoTable(w, b, r.heave, r.pitch, r.roll, ship.x_ref_m, speed_m_s=4.0)

    cases = [
        ("1 component, long-crested, closed form", lambda: keel_motion(
            ship, one, 4.0, 250.0, x, y, 3600.0)),
        ("2 components, 24 directions, closed form", lambda: keel_motion(
            ship, two, 4.0, 250.0, x, y, 3600.0)),
        ("2 components, 24 directions, RAO table", lambda: keel_motion(
            ship, two, 4.0, 250.0, x, y, 3600.0, raos=table)),
    ]
    n_two = 120 + 120 * 24          # upper bound of the two-component sea's pairs
    rng = np.random.default_rng(0)
    z = rng.normal(size=(4, n_two)) + 1j * rng.normal(size=(4, n_two))
    weights = rng.random(n_two)
    ref_dot = timings(lambda: (z.real ** 2 + z.imag ** 2) @ weights, repeat)
    ref_exp = timings(lambda: np.exp(weights), repeat)

    print(f"keel_motion, warm, {repeat} repeats (min / median, ms)")
    for name, fn in cases:
        lo, med = timings(fn, repeat)
        print(f"  {name:44s} {lo * 1e3:7.3f} / {med * 1e3:7.3f}")
    print("references on the two-component size "
          f"({n_two} frequency-direction pairs, 4 points)")
    print(f"  {'|z|^2 @ weights (numpy)':44s} {ref_dot[0] * 1e3:7.3f} / {ref_dot[1] * 1e3:7.3f}")
    print(f"  {'np.exp over the pairs':44s} {ref_exp[0] * 1e3:7.3f} / {ref_exp[1] * 1e3:7.3f}")


if __name__ == "__main__":
    main()
