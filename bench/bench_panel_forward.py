"""Benchmark: two ships advancing in waves, of the size of Yuan, Incecik & Day's (2014) cases
(run by hand).

``python bench/bench_panel_forward.py [panels_per_wavelength] [n_length] [n_girth]
[kelvin_panels] [formulation]``

Yuan, Incecik & Day's (2014) Model 1 (:data:`solver.panel.cases.WAVE_CASES`,
``yuan_model1_supply_frigate``): the supply ship and the frigate side by side, 52.7 m apart, 6.18
m/s (Fn 0.15), head seas, deep water, one wavelength (lambda / L_a = 1).  The paper ran 378 + 414
body, 5400 free-surface and 2432 control-surface panels (8624 in all).  Prints the panel counts, the
memory the solver's guard estimates and the peak resident memory, and where the time goes:
influence matrices (once per mesh), the upwind operators and ``S_F D_x``, ``S_F D_xx`` (once per
mesh), and the per-frequency system (form, factorise, solve the 12 radiation problems and the
diffraction problem).

Measured 2026-12-13 on this 2-core machine (nothing else running), tau = 0.505, with the
free surface meshed for the ring waves as the paper's grids are (``kelvin_panels`` 0, the
default here; the solver's default of 4 makes these meshes up to 9 times larger):

    args       body  free  control  unknowns  guard GiB  influence  per freq  peak RSS GiB
    10 24 8     768  1708     1372      3848       0.65       2.8 s     2.4 s          0.81
    18 24 8     768  2680     1989      5437       1.32       5.2 s     5.6 s          1.56
    30 36 10   1440  6169     3900     11509       5.99      21.8 s    39.1 s          6.78

At the paper's size the per-frequency LU factorisation of the complex system dominates (39 s
against 22 s for all influence matrices, built once per mesh; the upwind operators take 0.6 s
and their products with the free surface's source influence are part of the 22 s).  The
coefficients move by 1-5 % from the smallest to the largest mesh (supply ship heave added mass
2.708, 2.742, 2.737e7 kg; damping 1.300, 1.257, 1.273e7 kg/s; frigate 6.65, 7.02, 7.03e6 kg;
cross-coupling 7.25, 7.22, 7.12e6 kg).
"""

from __future__ import annotations

import math
import resource
import sys
import time

import numpy as np

from solver.hull.library import library_hull
from solver.panel.cases import wave_case
from solver.panel.forward import encounter_frequency, upwind_operators
from solver.panel.freesurface import FreeSurfaceOptions
from solver.panel.mesh import hull_mesh
from solver.panel.problems import plan_wave_meshes, solve_wave_problems


def main() -> None:
    ppw = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
    n_length = int(sys.argv[2]) if len(sys.argv) > 2 else 24
    n_girth = int(sys.argv[3]) if len(sys.argv) > 3 else 8
    kelvin = float(sys.argv[4]) if len(sys.argv) > 4 else 0.0
    formulation = sys.argv[5] if len(sys.argv) > 5 else "direct"
    case = wave_case("yuan_model1_supply_frigate")
    meshes, refs = [], []
    for ship, placement in zip(case.ships, case.placements(), strict=True):
        mesh = hull_mesh(library_hull(ship.hull), n_length, n_girth, spacing="cosine",
                         name=ship.name)
        meshes.append(mesh.translated(placement.mesh_offset_m))
        refs.append(placement.center_of_gravity_m)
    bodies = meshes[0].merged(meshes[1])
    lam = case.ship_a.lpp_m
    k0 = 2 * math.pi / lam
    w0 = math.sqrt(case.gravity_m_s2 * k0)
    u = case.forward_speed_m_s
    we = float(encounter_frequency(w0, k0, u, case.heading_rad))
    options = FreeSurfaceOptions(panels_per_wavelength=ppw, kelvin_panels=kelvin)
    plan = plan_wave_meshes(bodies, [we], None, free_surface=options, speed_m_s=u,
                            headings=[case.heading_rad])[0]
    print(f"Model 1, Fn {case.froude_number:.2f}, lambda/L_a 1, tau {u * we / 9.80665:.3f}; "
          f"{ppw:g} panels per wavelength, {kelvin:g} per Kelvin wavelength, {formulation} "
          "formulation")
    print(f"panels: {bodies.n_panels} body, {plan.domain.free_surface.n_panels} free surface, "
          f"{plan.domain.control_surface.n_panels} control surface = {plan.n_panels}; "
          f"dense matrices (guard's estimate) {plan.memory_bytes / 2 ** 30:.2f} GiB")
    start = time.perf_counter()
    upwind_operators(plan.domain.free_surface, u)
    operators = time.perf_counter() - start
    start = time.perf_counter()
    solution = solve_wave_problems(bodies, [we], [case.heading_rad], None,
                                   rho=case.rho_kg_m3, reference_points=refs, speed_m_s=u,
                                   free_surface=options, formulation=formulation)
    total = time.perf_counter() - start
    band = solution.bands[0]
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2 ** 20
    print(f"influence + upwind products {band.seconds_influence:.1f} s (upwind operators "
          f"alone {operators:.2f} s); per frequency {band.seconds_per_frequency:.1f} s; "
          f"total {total:.1f} s; peak resident memory {peak:.2f} GiB")
    c = solution.coefficients
    heave_a = c.index("supply_ship__heave")
    heave_b = c.index("frigate__heave")
    print(f"heave A, B: supply ship {c.added_mass[0, heave_a, heave_a]:.3e} kg, "
          f"{c.damping[0, heave_a, heave_a]:.3e} kg/s; frigate "
          f"{c.added_mass[0, heave_b, heave_b]:.3e} kg, {c.damping[0, heave_b, heave_b]:.3e} "
          f"kg/s; cross {np.abs(c.added_mass[0, heave_a, heave_b]):.3e} kg")


if __name__ == "__main__":
    main()
