"""Zero-speed radiation and diffraction (Yuan, Incecik & Day 2014 at u0 = 0):
:mod:`solver.panel.freesurface` and :mod:`solver.panel.problems`.

Oracles
-------
- Floating hemisphere of radius ``a`` in deep water, Hulme (1982, J. Fluid Mech. 121,
  443-463): ``mu = A / (rho V)``, ``lambda = B / (rho V omega)``, ``V = 2/3 pi a^3``.  Heave:
  Hulme's table as transcribed in the public repository LHEEA/Hulme_Heaving_Sphere, file
  ``comparison/HulmeResult.dat``.  Surge added mass (and damping up to ``ka = 1.4``): Hulme's
  Table 2 as transcribed in a public repository's Python test data (``K_surge``, ``A_surge``,
  ``B_surge`` lists; found through the code search corpus, file not named there); it agrees
  with the brief's values (ka 0.5: 0.6439, 0.0987; 1.0: 0.5740, 0.3535; 2.0: 0.2493).  Surge
  damping at ``ka = 2, 3`` (not in that transcription): Capytaine 3.0, direct method, infinite
  depth, computed here (900-panel sphere, within 0.2 % of Capytaine at 1600 panels and of
  Hulme's added masses).
- McCamy & Fuchs (1954): horizontal force on a bottom-mounted vertical cylinder in depth
  ``h``, ``F = 4 rho g A tanh(kh) / (k^2 H1'(ka))`` (with ``exp(-i omega t)`` and the incident
  crest at the axis), and its wave field ``zeta = sum eps_m i^m [J_m(kr) - J_m'(ka) H_m(kr) /
  H_m'(ka)] cos(m theta)`` for the wave elevation.
- Capytaine 3.0 (direct method, deep water) for two hemispheres side by side: added mass,
  damping and excitation including the cross-body terms.
- Invariants: ``A`` and ``B`` symmetric, ``B`` positive semi-definite (12 x 12 for two
  bodies), mirror symmetry of two identical bodies placed symmetrically, the Haskind relation
  against the direct diffraction forces, the closure of the boundary (solid angles adding up
  to ``2 pi``), exact tiling of the free surface, a convergence assertion in body panels.

Measured (see the report): with 16 x 64 hemisphere panels the heave coefficients are within
1.5 % of Hulme over ``ka`` 0.1-3, surge within 3 % (at ``ka = 2, 3`` with 20 free-surface
panels per wavelength: the surge damping at ``ka = 3`` is 3.8 % low with the default 15).
"""

import math

import numpy as np
import pytest
from matplotlib.path import Path
from scipy.special import h1vp, hankel1, jv, jvp, kv, kvp

from solver.dispersion import evanescent_wavenumbers
from solver.errors import InputError
from solver.hull.library import library_hull, library_names
from solver.panel import (
    ImageSystem,
    bottom_mounted_cylinder_mesh,
    hemisphere_mesh,
    hull_mesh,
    influence_matrices,
    sphere_mesh,
)
from solver.panel.freesurface import FreeSurfaceOptions, free_surface_mesh, waterline
from solver.panel.problems import (
    EigenfunctionCondition,
    _combine,
    estimate_memory_bytes,
    haskind_excitation,
    plan_wave_meshes,
    radiation_condition_operator,
    solve_wave_problems,
    solve_waves,
    wave_elevation,
)
from solver.panel.radiation import finite_depth_wavenumber

G = 9.80665
RHO = 1000.0
VOLUME = 2.0 / 3.0 * math.pi   # hemisphere of unit radius

# Hulme (1982), heave: ka -> (mu, lambda) (LHEEA/Hulme_Heaving_Sphere HulmeResult.dat)
HULME_HEAVE = {0.1: (0.8627, 0.1816), 0.5: (0.5861, 0.3391), 1.0: (0.4284, 0.2484),
               2.0: (0.3884, 0.1031), 3.0: (0.4111, 0.0452)}
# Hulme (1982) Table 2, surge: ka -> (mu, lambda); lambda at ka >= 2 from Capytaine below
HULME_SURGE = {0.1: (0.5223, 0.0010), 0.5: (0.6439, 0.0987), 1.0: (0.5740, 0.3535),
               2.0: (0.2493, None), 3.0: (0.1720, None)}


def _hemisphere_coefficients(solution):
    c = solution.coefficients
    w = c.omega
    a, b = c.added_mass, c.damping
    return {"heave": (a[:, 2, 2] / (RHO * VOLUME), b[:, 2, 2] / (RHO * VOLUME * w)),
            "surge": (a[:, 0, 0] / (RHO * VOLUME), b[:, 0, 0] / (RHO * VOLUME * w))}


@pytest.fixture(scope="module")
def hemisphere_low():
    """12 x 48 hemisphere at ka = 0.1, 0.5, 1 (one mesh per frequency band)."""
    ka = np.array([0.1, 0.5, 1.0])
    return ka, solve_wave_problems(hemisphere_mesh(1.0, 12, 48), np.sqrt(ka * G),
                                   [0.0, 0.5 * math.pi], None, rho=RHO)


@pytest.fixture(scope="module")
def hemisphere_high():
    """16 x 64 hemisphere at ka = 2, 3, 20 free-surface panels per wavelength.

    At these short waves (wavelength 2-3 radii) the free surface needs 20 panels per wavelength
    for the surge damping: at ka = 3 it comes out 3.8 %, 2.2 %, 1.6 %, 1.2 % low with 15, 20,
    25, 30 panels per wavelength (Capytaine converged: 0.2239; with a lid 0.2235).
    """
    ka = np.array([2.0, 3.0])
    return ka, solve_wave_problems(hemisphere_mesh(1.0, 16, 64), np.sqrt(ka * G), [0.0], None,
                                   free_surface=FreeSurfaceOptions(panels_per_wavelength=20.0),
                                   rho=RHO)


@pytest.fixture(scope="module")
def capytaine_surge_damping():
    """Surge damping lambda of the hemisphere at ka = 2, 3 by Capytaine (direct method)."""
    cpt = pytest.importorskip("capytaine")
    mesh = cpt.mesh_sphere(radius=1.0, center=(0.0, 0.0, 0.0), resolution=(30, 60))
    body = cpt.FloatingBody(mesh=mesh.immersed_part(),
                            dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)))
    solver = cpt.BEMSolver(method="direct")
    out = {}
    for ka in (2.0, 3.0):
        w = math.sqrt(ka * G)
        result = solver.solve(cpt.RadiationProblem(body=body, radiating_dof="Surge", omega=w,
                                                   rho=RHO, g=G, water_depth=np.inf))
        out[ka] = (result.added_masses["Surge"] / (RHO * VOLUME),
                   result.radiation_dampings["Surge"] / (RHO * VOLUME * w))
    return out


# ====================================================================== Hulme
def test_hemisphere_heave_and_surge_against_hulme_low_frequencies(hemisphere_low):
    ka, solution = hemisphere_low
    got = _hemisphere_coefficients(solution)
    for i, kai in enumerate(ka):
        for mode, table in (("heave", HULME_HEAVE), ("surge", HULME_SURGE)):
            mu_ref, lam_ref = table[kai]
            mu, lam = got[mode][0][i], got[mode][1][i]
            assert mu == pytest.approx(mu_ref, rel=0.03), (mode, kai)
            # surge damping at ka = 0.1 (0.001) is compared against a scale: the peak 0.4
            scale = max(lam_ref, 0.1)
            assert abs(lam - lam_ref) <= 0.03 * scale, (mode, kai, lam, lam_ref)
    # signs of the convention: positive added mass and damping
    assert (solution.coefficients.damping[:, 2, 2] > 0).all()
    assert (solution.coefficients.added_mass[:, 2, 2] > 0).all()


def test_hemisphere_heave_and_surge_against_hulme_high_frequencies(hemisphere_high,
                                                                   capytaine_surge_damping):
    ka, solution = hemisphere_high
    got = _hemisphere_coefficients(solution)
    for i, kai in enumerate(ka):
        mu, lam = got["heave"][0][i], got["heave"][1][i]
        assert mu == pytest.approx(HULME_HEAVE[kai][0], rel=0.03)
        assert lam == pytest.approx(HULME_HEAVE[kai][1], rel=0.03)
        mu_cpt, lam_cpt = capytaine_surge_damping[kai]
        assert mu_cpt == pytest.approx(HULME_SURGE[kai][0], rel=0.01)   # the oracle agrees
        assert got["surge"][0][i] == pytest.approx(HULME_SURGE[kai][0], rel=0.03)
        assert got["surge"][1][i] == pytest.approx(lam_cpt, rel=0.03)


def test_hemisphere_invariants_and_haskind(hemisphere_low):
    _, solution = hemisphere_low
    c = solution.coefficients
    scale = np.abs(c.added_mass).max()
    assert np.abs(c.added_mass - c.added_mass.transpose(0, 2, 1)).max() < 2e-3 * scale
    assert np.abs(c.damping - c.damping.transpose(0, 2, 1)).max() < 5e-3 * \
        np.abs(c.damping).max()
    for b in c.damping:
        assert np.linalg.eigvalsh(0.5 * (b + b.T)).min() > -1e-6 * np.abs(b).max()
    haskind = haskind_excitation(solution)
    x = c.excitation
    for i in range(c.omega.size):
        assert np.abs(haskind[i] - x[i]).max() < 0.02 * np.abs(x[i]).max()
    # beam seas on an axisymmetric body: the sway force equals the head-seas surge force
    assert x[:, 1, 1] == pytest.approx(x[:, 0, 0], rel=1e-6)
    # energy: for surge of an axisymmetric body B11 = k |X1|^2 / (8 rho g c_g), deep water
    w, k = c.omega, c.wavenumber[:, 0]
    c_g = 0.5 * G / w
    b11 = k * np.abs(x[:, 0, 0]) ** 2 / (8.0 * RHO * G * c_g)
    np.testing.assert_allclose(c.damping[1:, 0, 0], b11[1:], rtol=0.03)


def test_convergence_with_body_panels():
    """The largest error against Hulme at ka = 1 falls as the body mesh is refined."""
    w = [math.sqrt(G)]
    errors = []
    for n_theta, n_phi in ((6, 24), (12, 48)):
        sol = solve_wave_problems(hemisphere_mesh(1.0, n_theta, n_phi), w, [0.0], None, rho=RHO)
        got = _hemisphere_coefficients(sol)
        ref = (*HULME_HEAVE[1.0], *HULME_SURGE[1.0])
        val = (got["heave"][0][0], got["heave"][1][0], got["surge"][0][0], got["surge"][1][0])
        errors.append(max(abs(v / r - 1.0) for v, r in zip(val, ref, strict=True)))
    assert errors[1] < 0.6 * errors[0]
    assert errors[1] < 0.02


def test_source_formulation_of_the_seed():
    """Yuan, Incecik & Day's (2014) raised-source formulation: first-order body error, within 5 %
    here."""
    ka = 1.0
    sol = solve_wave_problems(hemisphere_mesh(1.0, 12, 48), [math.sqrt(ka * G)], [0.0], None,
                              rho=RHO, formulation="source")
    got = _hemisphere_coefficients(sol)
    assert got["heave"][0][0] == pytest.approx(HULME_HEAVE[ka][0], rel=0.05)
    assert got["heave"][1][0] == pytest.approx(HULME_HEAVE[ka][1], rel=0.05)
    assert got["surge"][0][0] == pytest.approx(HULME_SURGE[ka][0], rel=0.05)
    assert got["surge"][1][0] == pytest.approx(HULME_SURGE[ka][1], rel=0.05)
    assert "source formulation" in sol.coefficients.method


# ====================================================================== McCamy & Fuchs
@pytest.fixture(scope="module")
def cylinder():
    """Bottom-mounted cylinder a = 1 m in h = 2 m, ka = 1, head and beam seas."""
    a, h, k = 1.0, 2.0, 1.0
    w = math.sqrt(G * k * math.tanh(k * h))
    sol = solve_wave_problems(bottom_mounted_cylinder_mesh(a, h, 32, 16), [w],
                              [0.0, 0.5 * math.pi], h, rho=1025.0)
    return sol, a, h, k


def test_mccamy_fuchs_force_on_a_bottom_mounted_cylinder(cylinder):
    sol, a, h, k = cylinder
    exact = 4.0 * 1025.0 * G * math.tanh(k * h) / (k * k * h1vp(1, k * a))
    x = sol.coefficients.excitation[0]
    assert abs(x[0, 0] / exact - 1.0) < 0.03          # magnitude and phase
    assert abs(x[1, 1] / exact - 1.0) < 0.03          # the same in beam seas along y
    assert abs(x[0, 1]) < 1e-3 * abs(exact)           # no transverse force in head seas


@pytest.mark.parametrize("condition", ["sommerfeld", "cylindrical"])
def test_mccamy_fuchs_with_the_local_radiation_conditions(condition):
    """Yuan, Incecik & Day 2014 eq 27 (and its cylindrical form) a wavelength away:
    the same force."""
    a, h, k = 1.0, 2.0, 1.0
    w = math.sqrt(G * k * math.tanh(k * h))
    x = solve_waves(bottom_mounted_cylinder_mesh(a, h, 24, 12), [w], [0.0], h, rho=1025.0,
                    radiation_condition=condition).excitation[0, 0, 0]
    exact = 4.0 * 1025.0 * G * math.tanh(k * h) / (k * k * h1vp(1, k * a))
    assert abs(x / exact - 1.0) < 0.03


def test_wave_elevation_around_the_cylinder(cylinder):
    sol, a, h, k = cylinder
    theta = np.linspace(0.0, 2.0 * math.pi, 13)[:-1]
    m = np.arange(40)
    eps = np.where(m == 0, 1.0, 2.0)
    for r in (1.25, 1.8):
        points = np.stack([r * np.cos(theta), r * np.sin(theta)], axis=1)
        zeta = wave_elevation(sol, points)[0, 0]
        series = (eps * 1j ** m)[:, None] * (jv(m, k * r) - jvp(m, k * a) / h1vp(m, k * a)
                                             * hankel1(m, k * r))[:, None]
        exact = (series * np.cos(np.outer(m, theta))).sum(axis=0)
        assert np.abs(zeta - exact).max() < 0.04 * np.abs(exact).max()
    # inside the waterplane and beyond the control surface: no free surface there
    outside = wave_elevation(sol, [[0.2, 0.1], [50.0, 0.0]])
    assert np.isnan(outside).all()
    # the incident wave alone is exp(i k x)
    pts = np.array([[1.5, 0.3, 0.0]])
    zi = wave_elevation(sol, pts, diffracted=False)[0, 0, 0]
    assert zi == pytest.approx(np.exp(1j * k * 1.5))


def test_radiated_waves_of_a_heaving_hemisphere_are_axisymmetric(hemisphere_low):
    _, sol = hemisphere_low
    c = sol.coefficients
    motions = np.zeros((c.omega.size, c.headings.size, 6), dtype=complex)
    motions[..., 2] = 1.0
    theta = np.linspace(0.0, 2.0 * math.pi, 9)[:-1] + 0.1
    pts = 1.5 * np.stack([np.cos(theta), np.sin(theta)], axis=1)
    zeta = wave_elevation(sol, pts, motions, incident=False, diffracted=False)
    ring = zeta[2, 0]
    assert np.abs(ring - ring.mean()).max() < 0.02 * np.abs(ring).mean()
    assert np.abs(ring).mean() > 0.1                   # a heaving body makes waves


# ====================================================================== radiation conditions
def test_eigenfunction_condition_on_outgoing_modes():
    """On the control surface, C maps H_m(kR) Z_0(z) e^(i m theta) and K_m(k_1 R) Z_1 to d/dn.

    Exact in the continuum; on the panels' row averages the Galerkin projection leaves about
    2 % (propagating modes) and 10 % (the first evanescent mode, a small d/dn).
    """
    mesh = hemisphere_mesh(1.0, 8, 32)
    h, w = 6.0, 3.0
    big_k = w * w / G
    k = finite_depth_wavenumber(w, h)
    domain = free_surface_mesh(mesh, 2 * math.pi / k, 2 * math.pi / k, h)
    op = radiation_condition_operator(domain, w, k, h, "eigenfunction")
    assert isinstance(op, EigenfunctionCondition)
    cs = domain.control_surface
    c = cs.centroids
    theta = np.arctan2(c[:, 1], c[:, 0])
    radius = np.hypot(*(0.5 * (domain.outer_m + np.roll(domain.outer_m, -1, axis=0))).T).mean()
    levels = domain.levels_m
    row = np.arange(cs.n_panels) % (levels.size - 1)
    top, bottom = levels[row], levels[row + 1]
    z0 = (np.sinh(k * (top + h)) - np.sinh(k * (bottom + h))) / (k * np.cosh(k * h)) \
        / (top - bottom)

    def error(phi, dn):
        got = op.right_multiply(phi[:, None])[:, 0]
        return np.linalg.norm(got - dn) / np.linalg.norm(dn)
    for m in (0, 1, 3):
        mode = np.exp(1j * m * theta) * z0
        assert error(hankel1(m, k * radius) * mode, -k * h1vp(m, k * radius) * mode) < 0.03
    k1 = float(evanescent_wavenumbers(big_k, h, 1)[0])
    assert k1 * math.tan(k1 * h) == pytest.approx(-big_k, rel=1e-9)
    mode = np.cos(2 * theta) * (np.sin(k1 * (top + h)) - np.sin(k1 * (bottom + h))) / k1 \
        / (top - bottom)
    assert error(kv(2, k1 * radius) * mode, -k1 * kvp(2, k1 * radius) * mode) < 0.12
    # the factored products agree with the dense matrix
    dense = op.dense()
    a = np.random.default_rng(1).normal(size=(3, cs.n_panels))
    np.testing.assert_allclose(op.left_multiply(a), a @ dense, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(op.right_multiply(a.T), dense @ a.T, rtol=1e-12, atol=1e-12)


# ====================================================================== two bodies
@pytest.fixture(scope="module")
def two_hemispheres():
    """Two hemispheres a = 1 m, 1.2 m apart (centres at y = -+1.6 m), ka = 1."""
    mesh = hemisphere_mesh(1.0, 10, 40)
    a = mesh.with_name("a").translated((0.0, -1.6, 0.0))
    b = mesh.with_name("b").translated((0.0, 1.6, 0.0))
    sol = solve_wave_problems([a, b], [math.sqrt(G)], [0.5 * math.pi, 0.0], None, rho=RHO,
                              reference_points=[(0.0, -1.6, 0.0), (0.0, 1.6, 0.0)],
                              free_surface=FreeSurfaceOptions(margin_lengths=0.25))
    return sol


def test_two_bodies_symmetry_and_invariants(two_hemispheres):
    c = two_hemispheres.coefficients
    assert c.dofs[:3] == ("a__surge", "a__sway", "a__heave") and c.dofs[8] == "b__heave"
    a, b = c.added_mass[0], c.damping[0]
    assert a.shape == (12, 12)
    assert np.abs(a - a.T).max() < 2e-3 * np.abs(a).max()
    assert np.abs(b - b.T).max() < 5e-3 * np.abs(b).max()
    assert np.linalg.eigvalsh(0.5 * (b + b.T)).min() > -1e-6 * np.abs(b).max()
    # mirror y -> -y swaps the bodies; sway, roll and yaw change sign
    s = np.diag([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
    p = np.block([[np.zeros((6, 6)), s], [s, np.zeros((6, 6))]])
    assert np.abs(p @ a @ p - a).max() < 1e-9 * np.abs(a).max()
    assert np.abs(p @ b @ p - b).max() < 1e-9 * np.abs(b).max()
    haskind = haskind_excitation(two_hemispheres)[0]
    assert np.abs(haskind - c.excitation[0]).max() < 0.02 * np.abs(c.excitation[0]).max()


def test_two_bodies_against_capytaine(two_hemispheres):
    cpt = pytest.importorskip("capytaine")

    def body(name, y):
        mesh = cpt.mesh_sphere(radius=1.0, center=(0.0, y, 0.0), resolution=(24, 48),
                               name=name).immersed_part()
        return cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0, y, 0)),
                                name=name)
    both = body("a", -1.6) + body("b", 1.6)
    solver = cpt.BEMSolver(method="direct")
    w = math.sqrt(G)
    c = two_hemispheres.coefficients
    index = {d: i for i, d in enumerate(c.dofs)}
    scale_a = np.abs(np.diag(c.added_mass[0])[[0, 1, 2]]).max()
    scale_b = np.abs(np.diag(c.damping[0])[[0, 1, 2]]).max()
    # measured: within 1.3 % of the scales, but the sway damping (the largest) 2.8 % low with
    # these 10 x 40 panels (4.1 % with 8 x 32, 2.0 % with 12 x 48)
    for dof in ("a__Heave", "a__Sway"):
        res = solver.solve(cpt.RadiationProblem(body=both, radiating_dof=dof, omega=w, rho=RHO,
                                                g=G, water_depth=np.inf))
        j = index[dof.lower()]
        for other in ("a__Heave", "b__Heave", "a__Sway", "b__Sway"):
            i = index[other.lower()]
            assert abs(c.added_mass[0, i, j] - res.added_masses[other]) < 0.02 * scale_a, \
                (dof, other)
            assert abs(c.damping[0, i, j] - res.radiation_dampings[other]) < 0.035 * scale_b, \
                (dof, other)
    diff = solver.solve(cpt.DiffractionProblem(body=both, wave_direction=0.5 * math.pi,
                                               omega=w, rho=RHO, g=G, water_depth=np.inf))
    fk = cpt.bem.airy_waves.froude_krylov_force(diff.problem)
    x = c.excitation[0, 0]
    scale = np.abs(x).max()
    for dof in ("a__Heave", "b__Heave", "a__Sway", "b__Sway"):
        ref = diff.forces[dof] + fk[dof]
        assert abs(x[index[dof.lower()]] - ref) < 0.03 * scale, dof


# ====================================================================== meshes
def test_free_surface_mesh_of_a_hemisphere():
    mesh = hemisphere_mesh(1.0, 8, 32)
    loop = waterline(mesh)
    assert loop.shape == (32, 2)
    assert 0.5 * np.sum(loop[:, 0] * np.roll(loop[:, 1], -1)
                        - np.roll(loop[:, 0], -1) * loop[:, 1]) > 0      # counter-clockwise
    domain = free_surface_mesh(mesh, 3.0, 6.0, 5.0, FreeSurfaceOptions(margin_wavelengths=1.0))
    fs, cs = domain.free_surface, domain.control_surface
    np.testing.assert_allclose(fs.normals, np.tile([0.0, 0.0, -1.0], (fs.n_panels, 1)))
    assert np.abs(fs.vertices[:, 2]).max() == 0.0
    assert fs.sizes.max() <= 1.6 * 3.0 / 15.0 * math.sqrt(2.0)   # <= lambda_min / ppw-ish
    radius = domain.extent_m[0]
    assert radius == pytest.approx(1.0 + 6.0)                   # one longest wavelength out
    outer_area = 0.5 * np.sum(domain.outer_m[:, 0] * np.roll(domain.outer_m[:, 1], -1)
                              - np.roll(domain.outer_m[:, 0], -1) * domain.outer_m[:, 1])
    hole = 0.5 * np.sum(loop[:, 0] * np.roll(loop[:, 1], -1) - np.roll(loop[:, 0], -1)
                        * loop[:, 1])
    assert fs.areas.sum() == pytest.approx(outer_area - hole, rel=1e-10)
    assert not Path(loop).contains_points(fs.centroids[:, :2]).any()
    # control surface: vertical, normals horizontal and pointing inwards, down to the seabed
    assert np.abs(cs.normals[:, 2]).max() < 1e-12
    assert (np.einsum("ij,ij->i", cs.normals[:, :2], -cs.centroids[:, :2]) > 0).all()
    assert cs.vertices[:, 2].min() == pytest.approx(-5.0)
    # raised sources sqrt(area) above their collocation points (Yuan, Incecik & Day 2014 s. 4)
    raised = domain.raised_panels()
    np.testing.assert_allclose(raised.centroids[:, 2], np.sqrt(fs.areas))


def test_closed_boundary_solid_angles_add_up_to_two_pi():
    """Body + free surface + control surface + seabed image close the fluid domain."""
    mesh = hemisphere_mesh(1.0, 6, 24)
    domain = free_surface_mesh(mesh, 4.0, 4.0, 4.0)
    panels = _combine(mesh, domain.free_surface, domain.control_surface)
    inf = influence_matrices(panels, panels.centroids, images=ImageSystem(None, depth_m=4.0),
                             self_panel=np.arange(panels.n_panels), velocity=False,
                             dipole=True)
    np.testing.assert_allclose(inf.dipole.sum(axis=1), 2.0 * math.pi, atol=2e-3)


@pytest.mark.parametrize("name", library_names())
def test_free_surface_around_library_hulls_one_and_two(name):
    hull = hull_mesh(library_hull(name), 24, 5)
    length = float(np.ptp(hull.vertices[:, 0]))
    beam = float(np.ptp(hull.vertices[:, 1]))
    opts = FreeSurfaceOptions(shape="rectangle", panels_per_wavelength=6.0,
                              margin_lengths=0.3)
    two = hull.with_name("a").merged(hull.with_name("b").translated((0.05 * length,
                                                                     1.6 * beam, 0.0)))
    for bodies in (hull, two):
        domain = free_surface_mesh(bodies, 0.6 * length, 0.6 * length, 0.5 * length, opts)
        fs = domain.free_surface
        loops = domain.waterlines
        assert len(loops) == bodies.n_bodies
        inside = np.zeros(fs.n_panels, dtype=bool)
        for loop in loops:
            inside |= Path(loop).contains_points(fs.centroids[:, :2])
        assert not inside.any()
        x0, x1, y0, y1 = domain.extent_m
        expected = (x1 - x0) * (y1 - y0)
        outer = domain.outer_m
        outer_area = 0.5 * np.sum(outer[:, 0] * np.roll(outer[:, 1], -1)
                                  - np.roll(outer[:, 0], -1) * outer[:, 1])
        assert outer_area <= expected * (1 + 1e-9)
        assert outer_area > 0.9 * expected                      # corners cut by one cell
        assert (fs.areas > 1e-6 * fs.areas.max()).all()


def test_wigley_pair_in_a_rectangle_solves():
    """Two Wigley hulls side by side, Yuan, Incecik & Day 2014 eq 27 on a rectangle: a coarse
    run."""
    hull = hull_mesh(library_hull("wigley"), 16, 4)
    pair = [hull.with_name("a").translated((0.0, -10.0, 0.0)),
            hull.with_name("b").translated((0.0, 10.0, 0.0))]
    c = solve_waves(pair, [0.9], [math.pi], 30.0, rho=1025.0,
                    free_surface=FreeSurfaceOptions(shape="rectangle", panels_per_wavelength=6.0,
                                                    margin_lengths=0.25, margin_wavelengths=0.5),
                    reference_points=[(50.0, -10.0, 0.0), (50.0, 10.0, 0.0)])
    a, b = c.added_mass[0], c.damping[0]
    assert np.isfinite(a).all() and np.isfinite(c.excitation).all()
    assert a[2, 2] > 0 and b[2, 2] > 0 and a[8, 8] > 0
    assert a[2, 2] == pytest.approx(a[8, 8], rel=1e-9)  # the pair and its mesh are symmetric
    assert "Sommerfeld condition eq 27" in c.method


# ====================================================================== input checks
def test_memory_guard_and_input_errors():
    mesh = hemisphere_mesh(1.0, 6, 24)
    with pytest.raises(InputError) as info:
        solve_waves(mesh, [3.0], [0.0], None, memory_limit_bytes=1e6)
    assert info.value.field == "free_surface" and "memory_limit_bytes" in info.value.reason
    assert estimate_memory_bytes(1000) == 40 * 10 ** 6
    plans = plan_wave_meshes(mesh, [2.0, 2.4, 6.0], None)          # no matrices built
    assert [p.index.tolist() for p in plans] == [[0, 1], [2]]       # wavelengths 15.4, 10.7, 1.7
    assert all(p.n_panels == mesh.n_panels + p.domain.n_panels for p in plans)
    with pytest.raises(InputError) as info:
        plan_wave_meshes(mesh, [6.0], None, memory_limit_bytes=1e6, field="mesh")
    assert info.value.field == "mesh" and "GiB" in info.value.reason
    with pytest.raises(InputError, match="eigenfunction"):
        solve_waves(mesh, [3.0], [0.0], None, radiation_condition="eigenfunction",
                    free_surface=FreeSurfaceOptions(shape="rectangle"))
    with pytest.raises(InputError) as info:
        solve_waves(sphere_mesh(1.0, (0.0, 0.0, -3.0), 6, 12), [2.0])
    assert "waterline" in info.value.reason
    with pytest.raises(InputError) as info:
        solve_waves(mesh, [0.0])
    assert info.value.field == "omegas"
    with pytest.raises(InputError) as info:
        solve_waves(mesh, [2.0], depth_m=0.5)
    assert info.value.field == "depth_m"
    overlap = mesh.with_name("a").merged(mesh.with_name("b").translated((0.5, 0.0, 0.0)))
    with pytest.raises(InputError):
        free_surface_mesh(overlap, 3.0, 3.0, 4.0)
    with pytest.raises(InputError):
        FreeSurfaceOptions(panels_per_wavelength=2.0)
    progress = []
    solve_waves(mesh, [2.0, 2.5], [0.0], None, progress=lambda d, t: progress.append((d, t)))
    assert progress == [(1, 2), (2, 2)]
