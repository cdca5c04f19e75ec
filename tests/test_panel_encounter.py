"""3-D squat by the panel method: the layer Green function, one ship, two ships passing.

Oracles: the direct image sum of the Green function (module notes of solver.panel.layer),
finite differences of the potential, Tuck's slender-body squat (solver.squat, itself tested
against closed forms) and the slender-body encounter (Gourlay 2009) where the far-field theory
holds; symmetries of identical ships.
"""

import math

import numpy as np
import pytest

from solver.errors import InputError, PhysicsError
from solver.hull.library import library_hull
from solver.panel import hull_mesh
from solver.panel.encounter import (
    MAX_PANELS_PER_HULL,
    MeshDensity,
    panel_encounter,
    panel_squat,
)
from solver.panel.influence import ImageSystem, influence_matrices
from solver.panel.layer import layer_green_function, layer_influence
from solver.panel.mesh import PanelMesh
from solver.passing import EncounterShip, encounter
from solver.squat import Canal, Water, steady_squat

G = 9.80665
COARSE = MeshDensity(30, 6)


@pytest.fixture(scope="module")
def wigley():
    return library_hull("wigley")


def _lattice_sum(points, sources, depth, n=20000):
    """The defining image series of the layer Green function, summed directly."""
    total = np.zeros(len(points))
    k = np.arange(-n, n + 1)
    regular = np.where(k == 0, 0.0, 1.0 / (2.0 * np.abs(k) * depth + (k == 0)))
    for i, (p, s) in enumerate(zip(points, sources, strict=True)):
        r2 = (p[0] - s[0]) ** 2 + (p[1] - s[1]) ** 2
        for z in (p[2] - s[2], p[2] + s[2]):
            total[i] += np.sum(1.0 / np.sqrt(r2 + (z + 2.0 * k * depth) ** 2) - regular)
    return total


def test_eigenfunction_form_is_the_image_series():
    depth = 7.0
    points = np.array([[0.5, 0.2, -1.0], [3.0, -2.0, -6.5], [20.0, 1.0, -3.0], [0.1, 0, -0.2]])
    sources = np.array([[0.0, 0.0, -2.0], [0.0, 0.0, -0.5], [0.0, 0.0, -6.9], [0, 0, -0.3]])
    direct = _lattice_sum(points, sources, depth)
    # the tail beyond n of the direct sum is ~ (2 Z^2 - R^2) / (16 h^3 n^2): below 1e-9 here
    np.testing.assert_allclose(layer_green_function(points, sources, depth), direct, atol=1e-9)


def _one_panel(size=1.0, z=-4.0):
    s = 0.5 * size
    v = np.array([[-s, -s, z], [-s, s, z], [s, s, z], [s, -s, z]], float)
    return PanelMesh(v, np.array([[0, 1, 2, 3]]))


def test_near_and_far_forms_meet_at_the_switch():
    depth = 10.0
    mesh = _one_panel()
    radii = np.array([19.999, 20.001])       # the switch is at 2 h = 20 m
    points = np.column_stack([radii, np.zeros(2), np.full(2, -2.5)])
    influence = layer_influence(mesh, depth, points)
    point_source = layer_green_function(points, np.repeat(mesh.centroids, 2, 0), depth)
    # near (images + multipole tail) against far (eigenfunctions of a point source): the
    # panel-versus-point difference here is the quadrupole, ~ (D/R)^2/24 = 1e-4 at most
    np.testing.assert_allclose(influence.potential[:, 0], point_source, rtol=2e-4)
    # no jump across the switch beyond the smooth change of G over 2 mm
    jump = influence.potential[0, 0] - influence.potential[1, 0]
    assert abs(jump - (point_source[0] - point_source[1])) < 2e-4 * abs(point_source[0])


def test_velocity_is_the_gradient_of_the_potential(wigley):
    mesh = hull_mesh(wigley, 16, 4)
    depth = 1.5 * wigley.max_keel_depth_m
    rng = np.random.default_rng(3)
    points = np.column_stack([rng.uniform(-30, 130, 30), rng.uniform(-40, 40, 30),
                              rng.uniform(-0.97 * depth, -0.05, 30)])
    influence = layer_influence(mesh, depth, points)
    step = 1e-5
    for axis in range(3):
        shift = np.zeros(3)
        shift[axis] = step
        difference = (layer_influence(mesh, depth, points + shift).potential
                      - layer_influence(mesh, depth, points - shift).potential) / (2 * step)
        np.testing.assert_allclose(influence.velocity[axis], difference, atol=1e-7)


def test_layer_agrees_with_the_truncated_image_series_nearby(wigley):
    """Close to the hull (R < h) the older truncated series is accurate: velocities agree."""
    mesh = hull_mesh(wigley, 16, 4)
    depth = 1.5 * wigley.max_keel_depth_m
    points = mesh.centroids[::7] + np.array([0.0, 3.0, 0.0]) * np.sign(mesh.centroids[::7, 1:2])
    points[:, 2] = np.clip(points[:, 2], -0.95 * depth, -0.1)
    new = layer_influence(mesh, depth, points)
    old = influence_matrices(mesh, points, images=ImageSystem("rigid_lid", depth_m=depth))
    near = np.hypot(points[:, None, 0] - mesh.centroids[None, :, 0],
                    points[:, None, 1] - mesh.centroids[None, :, 1]) < 0.5 * depth
    for axis in range(3):
        scale = np.abs(new.velocity[axis][near]).max()
        assert np.abs(new.velocity[axis][near] - old.velocity[axis][near]).max() < 3e-3 * scale


# --------------------------------------------------------------------------- one ship
@pytest.mark.parametrize("froude", [0.3, 0.6])
def test_wigley_squat_agrees_with_tuck_in_shallow_water(wigley, froude):
    """h/T = 1.5: slender-body theory holds (h << L); measured within 1-2 % at 1000 panels."""
    water = Water(depth_m=1.5 * wigley.max_keel_depth_m)
    speed = froude * math.sqrt(G * water.depth_m)
    tuck = steady_squat(wigley, speed, water)
    panel = panel_squat(wigley, speed, water, density=MeshDensity(50, 10))
    assert panel.sinkage_lcf_m == pytest.approx(tuck.sinkage_lcf_m, rel=0.03)
    # fore-aft symmetric hull: no trim
    assert abs(panel.trim_rad) * wigley.lpp_m < 1e-6 * panel.sinkage_lcf_m
    assert any("Prandtl-Glauert" in w for w in panel.warnings)


def test_squat_converges_with_panels(wigley):
    water = Water(depth_m=1.5 * wigley.max_keel_depth_m)
    speed = 0.5 * math.sqrt(G * water.depth_m)
    values = [panel_squat(wigley, speed, water, density=MeshDensity(n, g)).sinkage_lcf_m
              for n, g in ((20, 4), (30, 6), (45, 9))]
    # measured: 0.11117, 0.11406, 0.11551 m (and 0.11610 at 60 x 12): about first order in
    # the panel size, as the source formulation on a curved hull (solver.panel.influence)
    first, second = abs(values[1] - values[0]), abs(values[2] - values[1])
    assert second < 0.7 * first
    assert second < 0.015 * values[2]


def test_speed_effect_follows_prandtl_glauert(wigley):
    """Sinkage / U^2 grows like 1 / sqrt(1 - Fh^2) (Tuck's factor, carried by the rule)."""
    water = Water(depth_m=1.5 * wigley.max_keel_depth_m)
    result = {f: panel_squat(wigley, f * math.sqrt(G * water.depth_m), water, density=COARSE)
              for f in (0.2, 0.6)}
    ratio = (result[0.6].sinkage_lcf_m / 0.6 ** 2) / (result[0.2].sinkage_lcf_m / 0.2 ** 2)
    expected = math.sqrt(1 - 0.2 ** 2) / math.sqrt(1 - 0.6 ** 2)
    # the quadratic part of the pressure grows like 1/beta^2: a little more than Tuck
    assert expected <= ratio < 1.03 * expected


def test_deeper_water_departs_from_shallow_water_theory(wigley):
    """At h/T = 3 the flow under the keel is no longer uniform over the depth (h is not small
    against the beam and draft): the 3-D sinkage exceeds Tuck's by about 20 % (measured
    1.18-1.23 from 360 to 2240 panels), as expected."""
    water = Water(depth_m=3.0 * wigley.max_keel_depth_m)
    speed = 0.5 * math.sqrt(G * water.depth_m)
    ratio = (panel_squat(wigley, speed, water, density=COARSE).sinkage_lcf_m
             / steady_squat(wigley, speed, water).sinkage_lcf_m)
    assert 1.1 < ratio < 1.35


def test_refusals(wigley):
    water = Water(depth_m=1.5 * wigley.max_keel_depth_m)
    with pytest.raises(InputError) as info:
        panel_squat(wigley, 3.0, Water(depth_m=water.depth_m, channel=Canal(width_m=200.0)))
    assert info.value.field == "water.channel"
    with pytest.raises(PhysicsError) as info:
        panel_squat(wigley, 0.95 * math.sqrt(G * water.depth_m), water)
    assert info.value.field == "ship.speed_kn" and "critical" in info.value.reason
    big = MeshDensity(200, 20)
    assert big.panels > MAX_PANELS_PER_HULL
    with pytest.raises(InputError) as info:
        panel_squat(wigley, 3.0, water, density=big)
    assert info.value.field == "mesh" and str(MAX_PANELS_PER_HULL) in info.value.reason


# --------------------------------------------------------------------------- encounters
def _pair(wigley, kind, separation, speed_other=1.0, n_positions=41, density=COARSE):
    water = Water(depth_m=1.5 * wigley.max_keel_depth_m)
    speed = 0.4 * math.sqrt(G * water.depth_m)
    ship = EncounterShip(wigley, speed, label="a")
    other = EncounterShip(wigley, speed_other * speed, label="b")
    panel = panel_encounter(ship, other, water, kind, separation, density=density,
                            n_positions=n_positions)
    slender = encounter(ship, other, water, kind, separation)
    return panel, slender


@pytest.fixture(scope="module")
def head_on(wigley):
    return _pair(wigley, "head_on", 100.0)


def test_identical_ships_head_on_are_symmetric(head_on):
    result = head_on[0].result
    a, b = result.ships
    np.testing.assert_allclose(a.sinkage_lcf_m, b.sinkage_lcf_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.trim_rad, b.trim_rad, rtol=0, atol=1e-14)
    # the grid is symmetric in x_cc: sinkage even, trim odd in time
    np.testing.assert_allclose(result.x_cc_m, -result.x_cc_m[::-1], atol=1e-9)
    np.testing.assert_allclose(a.sinkage_lcf_m, a.sinkage_lcf_m[::-1], atol=1e-9)
    np.testing.assert_allclose(a.trim_rad, -a.trim_rad[::-1], atol=1e-12)


def test_head_on_at_one_length_agrees_with_slender_body(head_on):
    """Separation = L: within 15 % (measured 2 % in sinkage, 1.5 % in trim at 360 panels)."""
    panel, slender = head_on
    for p, s in zip(panel.result.ships, slender.ships, strict=True):
        x = panel.result.x_cc_m
        s_sink = np.interp(-x, -slender.x_cc_m, s.sinkage_lcf_m) - s.steady.sinkage_lcf_m
        s_trim = np.interp(-x, -slender.x_cc_m, s.trim_rad)
        p_sink = p.sinkage_lcf_m - p.steady.sinkage_lcf_m
        assert np.abs(p_sink - s_sink).max() < 0.15 * np.abs(s_sink).max()
        assert np.abs(p.trim_rad - s_trim).max() < 0.15 * np.abs(s_trim).max()
        assert p.peak_trim_bow_down.value == pytest.approx(s.peak_trim_bow_down.value,
                                                           rel=0.15)
        # far away, the steady squat of the ship alone is recovered
        excursion = np.abs(p_sink).max()
        assert abs(p_sink[0]) < 0.01 * excursion and abs(p_sink[-1]) < 0.01 * excursion


def test_close_passing_differs_from_slender_body(wigley):
    """At 0.3 L the near field matters: the 3-D excursion is larger (measured +21 %)."""
    panel, slender = _pair(wigley, "head_on", 30.0, n_positions=31)
    p, s = panel.result.ships[0], slender.ships[0]
    p_excursion = p.peak_sinkage_lcf.value - p.steady.sinkage_lcf_m
    s_excursion = s.peak_sinkage_lcf.value - s.steady.sinkage_lcf_m
    assert 1.1 < p_excursion / s_excursion < 1.4
    assert not any("far-field assumption of slender-body" in w for w in panel.result.warnings)


def test_swapping_roles_swaps_results(wigley):
    water = Water(depth_m=1.5 * wigley.max_keel_depth_m)
    fast, slow = EncounterShip(wigley, 4.0, label="fast"), EncounterShip(wigley, 2.0, label="s")
    one = panel_encounter(fast, slow, water, "head_on", 100.0, density=MeshDensity(16, 4),
                          n_positions=21).result
    two = panel_encounter(slow, fast, water, "head_on", 100.0, density=MeshDensity(16, 4),
                          n_positions=21).result
    for i, j in ((0, 1), (1, 0)):
        # the mirror image (the other ship to starboard instead of port) is the same flow
        np.testing.assert_allclose(one.ships[i].sinkage_lcf_m, two.ships[j].sinkage_lcf_m,
                                   rtol=1e-9, atol=1e-12)


def test_moored_ship_feels_the_passing_ship(wigley):
    panel, slender = _pair(wigley, "head_on", 100.0, speed_other=0.0, n_positions=31)
    moored = panel.result.ships[1]
    assert moored.steady.sinkage_lcf_m == 0.0
    assert abs(moored.sinkage_lcf_m[0]) < 0.02 * np.abs(moored.sinkage_lcf_m).max()
    s = slender.ships[1]
    assert np.abs(moored.sinkage_lcf_m).max() == pytest.approx(np.abs(s.sinkage_lcf_m).max(),
                                                               rel=0.25)


def test_encounter_converges_with_positions(wigley):
    coarse, _ = _pair(wigley, "head_on", 100.0, n_positions=61, density=MeshDensity(16, 4))
    fine, _ = _pair(wigley, "head_on", 100.0, n_positions=121, density=MeshDensity(16, 4))
    for name in ("peak_sinkage_lcf", "peak_trim_bow_down"):
        a = getattr(coarse.result.ships[0], name).value
        b = getattr(fine.result.ships[0], name).value
        assert a == pytest.approx(b, rel=0.03)


def test_full_hull_departs_as_the_keel_gap_narrows():
    """Series 60 Cb 0.80 at Fh 0.5: Tuck's sinkage does not depend on h/T at a given Fh; the
    3-D flow squeezed under the keel does -- measured 3-D / Tuck = 1.015 at h/T = 1.5 and 1.065
    at h/T = 1.2 (converged to 0.002 from 360 to 1680 panels); the trim is about 8 % below
    Tuck's (the full ends, where the slender-body assumption is weakest)."""
    hull = library_hull("series60_cb080")
    ratios = []
    for ratio in (1.5, 1.2):
        water = Water(depth_m=ratio * hull.max_keel_depth_m)
        speed = 0.5 * math.sqrt(G * water.depth_m)
        tuck = steady_squat(hull, speed, water)
        panel = panel_squat(hull, speed, water, density=COARSE)
        ratios.append(panel.sinkage_lcf_m / tuck.sinkage_lcf_m)
        assert 0.8 < panel.trim_rad / tuck.trim_rad < 1.0
    assert 0.99 < ratios[0] < 1.04 and 1.03 < ratios[1] < 1.10 and ratios[1] > ratios[0] + 0.03


def test_overtaking_difference_is_the_physics_superposition_leaves_out(wigley):
    """Overtaking at 1 L (speeds U and U/2): the faster ship's 3-D excursion is 32 % above the
    slender-body one (measured; +25 % at 2 L, +24 % at 3 L).  Taking out what Gourlay's (2009)
    linear superposition leaves out -- the quadratic Bernoulli term (with the cross term of the two
    flows) and each hull's flow around the other (``mutual``) -- the two agree within 5 %
    (measured 4.6 % and 4.2 %): the difference is that physics, not an error."""
    water = Water(depth_m=1.5 * wigley.max_keel_depth_m)
    speed = 0.4 * math.sqrt(G * water.depth_m)
    ship, other = EncounterShip(wigley, speed, label="a"), EncounterShip(wigley, 0.5 * speed)
    slender = encounter(ship, other, water, "overtaking", 100.0)
    runs = {flags: panel_encounter(ship, other, water, "overtaking", 100.0, density=COARSE,
                                   n_positions=41, quadratic=flags[0], mutual=flags[1]).result
            for flags in ((True, True), (False, False))}
    for k in range(2):
        s = slender.ships[k]
        reference = np.abs(s.sinkage_lcf_m - s.steady.sinkage_lcf_m).max()
        ratio = {flags: np.abs(r.ships[k].sinkage_lcf_m - r.ships[k].steady.sinkage_lcf_m
                               ).max() / reference for flags, r in runs.items()}
        assert abs(ratio[False, False] - 1.0) < 0.07
        assert ratio[True, True] > ratio[False, False]
    assert ratio[True, True] < 1.2  # the slower ship (k = 1): 3-D effects are smaller
