"""Rigid-body mass and restoring matrices, the coupled motion equations (Yuan, Incecik & Day 2014
eq 35-36, 42), RAOs and the labelled wave dataset.

Oracles: closed forms (boxes, prisms and polygons; a single-DOF oscillator; the kinetic energy
of a rigid body), and Capytaine 3.0 (its hydrostatics on the same mesh, and its RAO
post-processing of coefficients it computed itself; /work/shared/oracles.md).
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest
import xarray as xr

from solver.errors import InputError, PhysicsError
from solver.panel.bodies import box_mesh, hemisphere_mesh, vertical_cylinder_mesh
from solver.panel.coefficients import WaveCoefficients
from solver.panel.dataset import load_netcdf, save_netcdf, summary_json, wave_dataset
from solver.panel.mesh import RIGID_BODY_DOFS
from solver.panel.motions import (
    RigidBody,
    hydrostatic_stiffness,
    solve_motions,
    waterplane_moments,
)

RHO, G = 1025.0, 9.81


# ====================================================================== helpers
def _polygon_moments(radius: float, n: int) -> tuple[float, float]:
    """Area and second moment about a diameter of a regular n-gon of circumradius R.

    n isosceles triangles (apex angle a = 2 pi / n): area ``n R^2 sin(a) / 2``; polar moment of
    each about the apex ``(A_t / 6)(|P|^2 + |Q|^2 + P.Q) = (R^4 sin a / 12)(2 + cos a)``; for
    n >= 3 the moment about any diameter is half the polar moment.
    """
    a = 2.0 * math.pi / n
    area = 0.5 * n * radius ** 2 * math.sin(a)
    return area, n * radius ** 4 * math.sin(a) * (2 + math.cos(a)) / 24


def _synthetic(omega, added, damping, excitation, n_bodies=1, headings=(math.pi,),
               refs=None, names=None):
    """WaveCoefficients from arrays (``excitation`` split equally between FK and diffraction)."""
    omega = np.asarray(omega, dtype=float)
    nw, nh = omega.size, len(headings)
    names = names or (("body",) if n_bodies == 1 else tuple(f"b{i}" for i in range(n_bodies)))
    dofs = RIGID_BODY_DOFS if n_bodies == 1 else tuple(
        f"{b}__{d}" for b in names for d in RIGID_BODY_DOFS)
    excitation = np.asarray(excitation, dtype=complex)
    return WaveCoefficients(
        omega=omega, wave_omega=np.broadcast_to(omega[:, None], (nw, nh)).copy(),
        headings=np.asarray(headings, dtype=float), dofs=dofs, body_names=names,
        added_mass=np.asarray(added, dtype=float), damping=np.asarray(damping, dtype=float),
        froude_krylov=0.5 * excitation, diffraction=0.5 * excitation,
        reference_points=np.zeros((n_bodies, 3)) if refs is None else np.asarray(refs),
        rho=RHO, gravity=G, depth_m=None, speed_m_s=0.0,
        wavenumber=np.broadcast_to((omega ** 2 / G)[:, None], (nw, nh)).copy(),
        method="synthetic")


def _heave_only(omega, mass, added, damping, stiffness, force):
    """A body free in heave only, with constant coefficients."""
    nw = len(omega)
    a = np.zeros((nw, 6, 6))
    b = np.zeros((nw, 6, 6))
    a[:, 2, 2], b[:, 2, 2] = added, damping
    f = np.zeros((nw, 1, 6), dtype=complex)
    f[:, 0, 2] = force
    co = _synthetic(omega, a, b, f)
    body = RigidBody(mass, (0, 0, 0), (1, 1, 1))
    c = np.zeros((6, 6))
    c[2, 2] = stiffness
    held = [d for d in RIGID_BODY_DOFS if d != "heave"]
    return co, body, c, held


# ====================================================================== mass properties
def test_mass_matrix_gives_the_rigid_body_kinetic_energy():
    """``(1/2) v^T M v = (1/2) m |u + w x r|^2 + (1/2) w^T I_G w`` for any motion of ``c``."""
    rng = np.random.default_rng(1)
    body = RigidBody(2.0e6, (3.0, -0.4, 1.2), (6.0, 20.0, 21.0), reference_point_m=(1.0, 0.3, -0.5),
                     products_of_inertia_kg_m2=(1.0e6, -2.0e6, 5.0e5))
    m = body.mass_matrix()
    r = body.center_of_gravity_m - body.reference_point_m
    np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-9 * np.abs(m).max())
    for _ in range(5):
        u, w = rng.normal(size=3), rng.normal(size=3)
        v = np.concatenate([u, w])
        exact = body.mass_kg * np.sum((u + np.cross(w, r)) ** 2) + w @ body.inertia_tensor_kg_m2 @ w
        assert v @ m @ v == pytest.approx(exact, rel=1e-12)
    # a homogeneous box L x B x H about its centre: I_xx = m (B^2 + H^2) / 12 ...
    box = RigidBody(1200.0, (0, 0, 0), np.sqrt(np.array([2 ** 2 + 1, 4 ** 2 + 1, 4 ** 2 + 2 ** 2])
                                               / 12.0))
    np.testing.assert_allclose(np.diag(box.mass_matrix()),
                               [1200.0] * 3 + [500.0, 1700.0, 2000.0], rtol=1e-14)
    assert np.all(box.mass_matrix()[:3, 3:] == 0.0)
    with pytest.raises(PhysicsError):
        RigidBody(1.0, (0, 0, 0), (1.0, 1.0, 0.0), products_of_inertia_kg_m2=(2.0, 0, 0))
    with pytest.raises(InputError):
        RigidBody(-1.0, (0, 0, 0), (1.0, 1.0, 1.0))


def test_rigid_body_from_displacement_and_mesh():
    mesh = box_mesh(4.0, 2.0, 1.0, 4, 2, 1)
    body = RigidBody.floating(mesh, (0, 0, -0.2), (0.7, 1.1, 1.2), rho_kg_m3=RHO)
    assert body.mass_kg == pytest.approx(RHO * 8.0, rel=1e-13)
    assert body.name == "box"
    given = RigidBody.from_displacement(8.0, (0, 0, 0), (1, 1, 1), mass_kg=5000.0)
    assert given.mass_kg == 5000.0


# ====================================================================== hydrostatics
@pytest.mark.parametrize("panels", [(1, 1, 1), (10, 6, 3)])
def test_box_restoring_matches_closed_form(panels):
    """Box L x B x T centred on the origin: C33 = rho g L B, C44 = rho g (L B^3/12 + V z_B)
    - m g z_G, C55 = rho g (B L^3/12 + V z_B) - m g z_G, couplings zero by symmetry."""
    length, beam, draft = 6.0, 2.5, 0.8
    mesh = box_mesh(length, beam, draft, *panels)
    volume = length * beam * draft
    zg = 0.4
    body = RigidBody.from_displacement(volume, (0, 0, zg), (1, 2, 2), rho_kg_m3=RHO)
    c = hydrostatic_stiffness(mesh, body, rho_kg_m3=RHO, gravity_m_s2=G)
    m = RHO * volume
    expected = np.zeros((6, 6))
    expected[2, 2] = RHO * G * length * beam
    expected[3, 3] = RHO * G * (length * beam ** 3 / 12 - volume * draft / 2) - m * G * zg
    expected[4, 4] = RHO * G * (beam * length ** 3 / 12 - volume * draft / 2) - m * G * zg
    np.testing.assert_allclose(c, expected, rtol=0, atol=1e-11 * np.abs(expected).max())


def test_box_restoring_about_an_offset_point():
    """The same box moved to (x0, y0), a heavier body, reference point c and CoG off centre:
    the couplings of the module notes in closed form."""
    length, beam, draft, x0, y0 = 6.0, 2.5, 0.8, 1.5, -0.7
    mesh = box_mesh(length, beam, draft, 6, 3, 2, center_m=(x0, y0))
    c_ref = np.array([0.4, 0.2, -0.3])
    cog = np.array([1.2, -0.5, 0.6])
    volume, area = length * beam * draft, length * beam
    m = 1.1 * RHO * volume
    body = RigidBody(m, cog, (1, 2, 2), reference_point_m=c_ref)
    c = hydrostatic_stiffness(mesh, body, rho_kg_m3=RHO, gravity_m_s2=G)
    dx, dy = x0 - c_ref[0], y0 - c_ref[1]
    zb = -draft / 2 - c_ref[2]
    gx, gy, gz = cog - c_ref
    rg = RHO * G
    expected = np.zeros((6, 6))
    expected[2, 2] = rg * area
    expected[2, 3] = expected[3, 2] = rg * area * dy
    expected[2, 4] = expected[4, 2] = -rg * area * dx
    expected[3, 3] = rg * (length * beam ** 3 / 12 + area * dy ** 2 + volume * zb) - m * G * gz
    expected[4, 4] = rg * (beam * length ** 3 / 12 + area * dx ** 2 + volume * zb) - m * G * gz
    expected[3, 4] = expected[4, 3] = -rg * area * dx * dy
    expected[3, 5] = -rg * volume * dx + m * G * gx
    expected[4, 5] = -rg * volume * dy + m * G * gy
    np.testing.assert_allclose(c, expected, rtol=0, atol=1e-11 * np.abs(expected).max())
    wp = waterplane_moments(mesh, c_ref)
    assert wp["area_m2"] == pytest.approx(area, rel=1e-13)
    assert wp["xy_m4"] == pytest.approx(area * dx * dy, rel=1e-12)


def test_cylinder_and_hemisphere_restoring():
    """Vertical cylinder (an n-gon prism: exact closed form) and hemisphere (the polygon's
    waterplane exactly; the sphere's values as the mesh is refined)."""
    radius, draft, n = 1.5, 2.0, 24
    area, inertia = _polygon_moments(radius, n)
    mesh = vertical_cylinder_mesh(radius, draft, n_theta=n, n_z=3, n_radial=2)
    body = RigidBody.floating(mesh, (0, 0, -0.3), (1, 1, 1), rho_kg_m3=RHO)
    c = hydrostatic_stiffness(mesh, body, rho_kg_m3=RHO, gravity_m_s2=G)
    volume = area * draft
    assert c[2, 2] == pytest.approx(RHO * G * area, rel=1e-13)
    c44 = RHO * G * (inertia - volume * draft / 2) + RHO * volume * G * 0.3
    assert c[3, 3] == pytest.approx(c44, rel=1e-12)
    assert c[4, 4] == pytest.approx(c44, rel=1e-12)
    off = c.copy()
    off[[2, 3, 4], [2, 3, 4]] = 0.0
    assert np.abs(off).max() < 1e-10 * c[2, 2]

    # hemisphere: waterplane exactly the n-gon; sphere values to O(1/n^2)
    r = 2.0
    for n_theta, n_phi, tol in ((8, 32, None), (32, 128, 2e-3)):
        hemi = hemisphere_mesh(r, n_theta=n_theta, n_phi=n_phi)
        body = RigidBody.floating(hemi, (0, 0, -0.5 * r), (1, 1, 1), rho_kg_m3=RHO)
        c = hydrostatic_stiffness(hemi, body, rho_kg_m3=RHO, gravity_m_s2=G)
        area, inertia = _polygon_moments(r, n_phi)
        assert c[2, 2] == pytest.approx(RHO * G * area, rel=1e-13)
        exact_44 = RHO * G * (inertia + hemi.volume * hemi.center_of_buoyancy[2]) \
            + body.mass_kg * G * 0.5 * r
        assert c[3, 3] == pytest.approx(exact_44, rel=1e-12)
        if tol:  # pi R^4/4 - (2/3 pi R^3)(3R/8) = 0: C44 = m g R/2 for the sphere
            sphere = RHO * G * (2 / 3) * math.pi * r ** 3 * 0.5 * r
            assert c[3, 3] == pytest.approx(sphere, rel=tol)
            assert c[2, 2] == pytest.approx(RHO * G * math.pi * r ** 2, rel=tol)


def _capytaine_mesh(mesh):
    cpt = pytest.importorskip("capytaine")
    # Gauss-Legendre 2 points per panel: exact for the quadratic waterplane moments.
    return cpt.Mesh(mesh.vertices, mesh.faces, quadrature_method="Gauss-Legendre 2")


@pytest.mark.parametrize("make", [
    lambda: box_mesh(3.0, 1.2, 0.6, 6, 3, 2, center_m=(0.4, 0.1)),
    lambda: hemisphere_mesh(1.0, 6, 16, center_m=(-0.2, 0.3)),
    lambda: vertical_cylinder_mesh(1.0, 1.5, 16, 3, 2),
])
def test_restoring_matches_capytaine(make):
    cpt = pytest.importorskip("capytaine")
    mesh = make()
    ref, cog, mass = (0.1, -0.05, -0.1), (0.05, 0.02, -0.2), 1.3 * RHO * mesh.volume
    body = cpt.FloatingBody(_capytaine_mesh(mesh), dofs=cpt.rigid_body_dofs(rotation_center=ref),
                            center_of_mass=cog, mass=mass)
    theirs = body.compute_hydrostatic_stiffness(rho=RHO, g=G).values
    ours = hydrostatic_stiffness(mesh, RigidBody(mass, cog, (0.3, 0.3, 0.3), ref),
                                 rho_kg_m3=RHO, gravity_m_s2=G)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-6 * np.abs(theirs).max())


def test_restoring_refuses_a_mesh_that_is_not_a_wetted_surface():
    mesh = box_mesh(2.0, 1.0, 0.5, 2, 2, 1)
    body = RigidBody(1.0, (0, 0, 0), (1, 1, 1))
    with pytest.raises(InputError):
        hydrostatic_stiffness(mesh.translated((0, 0, 0.2)), body)
    with pytest.raises(InputError):
        hydrostatic_stiffness(mesh.flipped(), body)


# ====================================================================== motions, closed forms
def test_single_dof_heave_oscillator():
    """eta = F / (C - omega^2 (M + A) - i omega B); at omega_n = sqrt(C/(M+A)),
    |eta| = F/(omega B)."""
    mass, added, damping, stiffness, force = 1.0e5, 4.0e4, 2.0e4, 1.0e6, 3.0e5
    omega_n = math.sqrt(stiffness / (mass + added))
    omega = np.sort(np.concatenate([np.linspace(0.5, 5.0, 40), [omega_n]]))
    co, body, c, held = _heave_only(omega, mass, added, damping, stiffness, force)
    res = solve_motions(co, body, hydrostatic_stiffness_matrix=c, restrained=held)
    expected = force / (stiffness - omega ** 2 * (mass + added) - 1j * omega * damping)
    np.testing.assert_allclose(res.rao[:, 0, 2], expected, rtol=1e-13)
    at = int(np.argmin(np.abs(omega - omega_n)))
    assert abs(res.rao[at, 0, 2]) == pytest.approx(force / (omega_n * damping), rel=1e-12)
    assert res.phase_deg[at, 0, 2] == pytest.approx(90.0, abs=1e-9)  # velocity in phase with F
    assert np.all(res.rao[:, :, [0, 1, 3, 4, 5]] == 0.0)
    assert res.restrained == tuple(held)


def test_long_wave_limit_of_a_free_floating_box():
    """Six free modes, F = C (0, 0, 1, 0, 0, 0), A = B = 0: heave -> C33/(C33 - omega^2 m) -> 1,
    the other modes 0."""
    mesh = box_mesh(4.0, 2.0, 1.0, 4, 2, 1)
    body = RigidBody.floating(mesh, (0, 0, -0.1), (0.8, 1.2, 1.3), rho_kg_m3=RHO)
    c = hydrostatic_stiffness(mesh, body, rho_kg_m3=RHO, gravity_m_s2=G)
    omega = np.array([1e-3, 1e-2, 0.1, 0.5])
    f = np.zeros((4, 2, 6), dtype=complex)
    f[:, :, 2] = c[2, 2]
    co = _synthetic(omega, np.zeros((4, 6, 6)), np.zeros((4, 6, 6)), f, headings=(0.0, 1.0))
    res = solve_motions(co, body, mesh=mesh)
    heave = c[2, 2] / (c[2, 2] - omega ** 2 * body.mass_kg)
    np.testing.assert_allclose(res.rao[:, :, 2], heave[:, None] * np.ones((1, 2)), rtol=1e-12)
    assert abs(res.rao[0, 0, 2] - 1.0) < 1e-6
    others = res.rao[:, :, [0, 1, 3, 4, 5]]
    assert np.abs(others).max() < 1e-12


def test_restrained_modes_are_removed_from_the_equations():
    """Two coupled bodies: the restrained rows and columns dropped, the rest solved as is."""
    rng = np.random.default_rng(3)
    nw, n = 3, 12
    omega = np.array([0.4, 0.8, 1.2])
    a = rng.normal(size=(nw, n, n)) * 1e3
    a = a @ a.transpose(0, 2, 1) + 1e4 * np.eye(n)
    b = rng.normal(size=(nw, n, n)) * 1e2
    b = b @ b.transpose(0, 2, 1)
    f = rng.normal(size=(nw, 2, n)) + 1j * rng.normal(size=(nw, 2, n))
    co = _synthetic(omega, a, b, f * 1e4, n_bodies=2, headings=(math.pi, 0.5 * math.pi))
    bodies = [RigidBody(5e4, (0.1, 0, -0.2), (2, 5, 5)), RigidBody(2e4, (0, 0.1, 0.1), (1, 3, 3))]
    c = np.diag(rng.uniform(1e4, 1e5, size=n))
    held = ["b0__surge", "b0__sway", "b1__surge", "b1__sway", "b1__yaw"]
    res = solve_motions(co, bodies, hydrostatic_stiffness_matrix=c, restrained=held)
    keep = [i for i, d in enumerate(co.dofs) if d not in held]
    z = -omega[:, None, None] ** 2 * (res.mass_matrix + a) - 1j * omega[:, None, None] * b + c
    for w in range(nw):
        for h in range(2):
            zr = z[w][np.ix_(keep, keep)]
            np.testing.assert_allclose(res.rao[w, h, keep],
                                       np.linalg.solve(zr, co.excitation[w, h, keep]),
                                       rtol=1e-10)
    assert np.all(res.rao[:, :, [co.dofs.index(d) for d in held]] == 0.0)
    assert not res.free[[co.dofs.index(d) for d in held]].any()


def test_singular_modes_are_refused():
    # free yaw with no inertia, damping or restoring
    omega = np.array([0.5, 1.0])
    a = np.zeros((2, 6, 6))
    a[:, [0, 1, 2, 3, 4], [0, 1, 2, 3, 4]] = 100.0
    co = _synthetic(omega, a, np.zeros((2, 6, 6)), np.ones((2, 1, 6)))
    body = RigidBody(1e3, (0, 0, 0), (1.0, 1.0, 0.0))
    with pytest.raises(PhysicsError, match="yaw"):
        solve_motions(co, body, hydrostatic_stiffness_matrix=np.diag([0, 0, 1, 1, 1, 0]) * 1e3)
    # an undamped resonance exactly on a frequency
    mass, stiffness = 1.0e4, 4.0e4
    co, body, c, held = _heave_only([1.0, 2.0, 3.0], mass, 0.0, 0.0, stiffness, 1.0)
    with pytest.raises(PhysicsError, match="2 rad/s"):
        solve_motions(co, body, hydrostatic_stiffness_matrix=c, restrained=held)
    # surge of a free body with mass and no restoring is fine
    res = solve_motions(co, body, hydrostatic_stiffness_matrix=c, restrained=held[1:] + ["heave"])
    np.testing.assert_allclose(res.rao[:, 0, 0], 0.0)


def test_input_errors():
    co, body, c, held = _heave_only([1.0, 2.0], 1e4, 0.0, 1e3, 4e4, 1.0)
    with pytest.raises(InputError, match="restrained"):
        solve_motions(co, body, hydrostatic_stiffness_matrix=c, restrained=["heeve"])
    with pytest.raises(InputError, match="reference_point"):
        solve_motions(co, RigidBody(1e4, (0, 0, 0), (1, 1, 1), (1.0, 0, 0)),
                      hydrostatic_stiffness_matrix=c, restrained=held)
    with pytest.raises(InputError, match="roll"):
        solve_motions(co, body, hydrostatic_stiffness_matrix=c, restrained=held,
                      roll_damping_fraction=0.1)
    with pytest.raises(InputError, match="mesh"):
        solve_motions(co, body, restrained=held)
    with pytest.raises(InputError):
        solve_motions(co, body, hydrostatic_stiffness_matrix=c, restrained=held,
                      additional_mass={"other": np.eye(6)})
    with pytest.raises(InputError):
        solve_motions(co, [body, body], hydrostatic_stiffness_matrix=c, restrained=held)


# ====================================================================== against Capytaine
def _capytaine_body(cpt, mesh, name, ref, cog):
    return cpt.FloatingBody(_capytaine_mesh(mesh), dofs=cpt.rigid_body_dofs(rotation_center=ref),
                            center_of_mass=cog, name=name)


def _coefficients_from_capytaine(ds, dofs, cpt_dofs, names, refs):
    """Our WaveCoefficients from a Capytaine dataset (same conventions: exp(-i omega t),
    F = -int p n dS, zeta = exp(i k (x cos beta + y sin beta)))."""
    sel = {"influenced_dof": cpt_dofs}
    pair = ds.sel(radiating_dof=cpt_dofs, **sel)
    omega = ds.omega.values
    beta = ds.wave_direction.values
    nw, nh = omega.size, beta.size
    return WaveCoefficients(
        omega=omega, wave_omega=np.broadcast_to(omega[:, None], (nw, nh)).copy(),
        headings=beta, dofs=tuple(dofs), body_names=tuple(names),
        added_mass=pair.added_mass.transpose("omega", "influenced_dof", "radiating_dof").values,
        damping=pair.radiation_damping.transpose("omega", "influenced_dof",
                                                 "radiating_dof").values,
        froude_krylov=ds.Froude_Krylov_force.sel(**sel).transpose(
            "omega", "wave_direction", "influenced_dof").values,
        diffraction=ds.diffraction_force.sel(**sel).transpose(
            "omega", "wave_direction", "influenced_dof").values,
        reference_points=np.asarray(refs, dtype=float), rho=RHO, gravity=G, depth_m=None,
        speed_m_s=0.0,
        wavenumber=np.broadcast_to(ds.wavenumber.values[:, None], (nw, nh)).copy(),
        method="Capytaine 3.0, direct")


def _body_from_inertia(matrix, cog, ref, name):
    """A RigidBody with the mass, radii and products of a 6 x 6 inertia matrix about ``ref``."""
    m = matrix[0, 0]
    r = np.asarray(cog) - np.asarray(ref)
    i_g = matrix[3:, 3:] - m * (r @ r * np.eye(3) - np.outer(r, r))
    return RigidBody(m, cog, np.sqrt(np.diag(i_g) / m), ref, (-i_g[0, 1], -i_g[0, 2], -i_g[1, 2]),
                     name=name)


@pytest.fixture(scope="module")
def capytaine_box():
    """A box off the origin, free in six modes, solved by Capytaine in deep water."""
    cpt = pytest.importorskip("capytaine")
    mesh = box_mesh(2.0, 1.0, 0.5, 8, 4, 2, center_m=(0.3, 0.0))
    ref, cog = (0.4, -0.05, -0.1), (0.35, 0.02, -0.2)
    body = _capytaine_body(cpt, mesh, "box", ref, cog)
    solver = cpt.BEMSolver(method="direct")
    grid = xr.Dataset(coords={"omega": [0.5, 2.5, 4.0, 6.0],
                              "wave_direction": [0.0, math.pi / 3, math.pi],
                              "radiating_dof": list(body.dofs), "water_depth": [np.inf],
                              "rho": [RHO], "g": [G]})
    ds = solver.fill_dataset(grid, body, hydrostatics=True)
    co = _coefficients_from_capytaine(ds, RIGID_BODY_DOFS, list(body.dofs), ["box"], [ref])
    rigid = _body_from_inertia(ds.inertia_matrix.values, cog, ref, "box")
    return cpt, ds, co, rigid, mesh


def test_capytaine_conventions(capytaine_box):
    """Capytaine's excitation has our sign and phase: the Froude-Krylov heave force on the box
    is the incident pressure rho g exp(k z) exp(i k x cos beta) integrated on the bottom panels
    (``F = -int p n dS``, ``n_z = -1``), at the panel centres as Capytaine integrates."""
    cpt, ds, co, rigid, mesh = capytaine_box
    bottom = mesh.normals[:, 2] < -0.5
    x, y, z = mesh.centroids[bottom].T
    area = mesh.areas[bottom]
    k = ds.wavenumber.values[:, None, None]
    beta = ds.wave_direction.values[None, :, None]
    pressure = RHO * G * np.exp(k * z) * np.exp(1j * k * (x * np.cos(beta) + y * np.sin(beta)))
    expected = (pressure * area).sum(axis=-1)
    np.testing.assert_allclose(co.froude_krylov[:, :, 2], expected, rtol=1e-10)
    # the box is symmetric about its centre x0 = 0.3 m: the force is in phase (or opposition)
    # with the crest there, exp(i k x0 cos beta), and ~ rho g L B exp(-k T) in long waves
    shifted = co.froude_krylov[:, :, 2] * np.exp(-1j * co.wavenumber * 0.3 * np.cos(co.headings))
    assert np.abs(shifted.imag).max() < 1e-10 * np.abs(shifted).max()
    assert np.abs(np.angle(co.froude_krylov[-1, :, 2])).max() > 0.5  # the phase is not trivial
    long_wave = RHO * G * 2.0 * 1.0 * np.exp(-co.wavenumber[0] * 0.5)
    np.testing.assert_allclose(shifted[0].real, long_wave, rtol=1e-3)


def test_rao_matches_capytaine(capytaine_box):
    cpt, ds, co, rigid, mesh = capytaine_box
    np.testing.assert_allclose(rigid.mass_matrix(), ds.inertia_matrix.values, rtol=0,
                               atol=1e-12 * ds.inertia_matrix.values.max())
    theirs = cpt.post_pro.rao(ds).transpose("omega", "wave_direction", "radiating_dof").values
    ours = solve_motions(co, rigid, mesh=mesh)
    scale = np.abs(theirs).max()
    assert np.abs(ours.rao - theirs).max() < 1e-6 * scale
    assert abs(ours.rao[0, 0, 2]) == pytest.approx(1.0, abs=0.02)  # long waves: heave ~ 1


def test_roll_damping_fraction_is_reproduced(capytaine_box):
    """eq 42: (B44 + B44v) / (2 sqrt((I44 + A44) C44)) is the requested kappa at every
    frequency; the roll RAO equals Capytaine's with B44v as an extra dissipation."""
    cpt, ds, co, rigid, mesh = capytaine_box
    kappa = 0.15
    res = solve_motions(co, rigid, mesh=mesh, roll_damping_fraction={"box": kappa})
    b44v = res.roll_viscous_damping[:, 0]
    i44 = res.mass_matrix[3, 3] + co.added_mass[:, 3, 3]
    c44 = res.hydrostatic_stiffness[3, 3]
    np.testing.assert_allclose((co.damping[:, 3, 3] + b44v) / (2 * np.sqrt(i44 * c44)), kappa,
                               rtol=1e-12)
    assert np.all(b44v > 0.0)
    extra = xr.zeros_like(ds.radiation_damping)
    extra.loc[{"influenced_dof": "Roll", "radiating_dof": "Roll"}] = b44v
    theirs = cpt.post_pro.rao(ds, dissipation=extra).transpose(
        "omega", "wave_direction", "radiating_dof").values
    assert np.abs(res.rao - theirs).max() < 1e-6 * np.abs(theirs).max()
    # with a fraction below the radiation damping's own, nothing is added and a warning is given
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        low = solve_motions(co, rigid, mesh=mesh, roll_damping_fraction=0.0)
    assert any("exceeds" in str(w.message) for w in caught)
    assert np.all(low.roll_viscous_damping == 0.0)


@pytest.fixture(scope="module")
def capytaine_pair():
    """Two boxes side by side (Yuan, Incecik & Day 2014 section 5.2 kind), solved together by
    Capytaine."""
    cpt = pytest.importorskip("capytaine")
    mesh_a = box_mesh(2.0, 0.6, 0.3, 8, 3, 2, center_m=(0.0, 0.55), name="a")
    mesh_b = box_mesh(1.4, 0.4, 0.2, 6, 2, 1, center_m=(0.1, -0.45), name="b")
    refs = [(0.0, 0.55, -0.05), (0.1, -0.45, 0.02)]
    cogs = [(0.02, 0.55, -0.08), (0.09, -0.45, 0.01)]
    bodies = [_capytaine_body(cpt, m, m.name, r, g)
              for m, r, g in zip((mesh_a, mesh_b), refs, cogs, strict=True)]
    both = cpt.Multibody(bodies)
    solver = cpt.BEMSolver(method="direct")
    grid = xr.Dataset(coords={"omega": [1.5, 3.0, 4.5, 6.5],
                              "wave_direction": [math.pi, 0.75 * math.pi],
                              "radiating_dof": list(both.dofs), "water_depth": [np.inf],
                              "rho": [RHO], "g": [G]})
    ds = solver.fill_dataset(grid, both, hydrostatics=True)
    ours = tuple(f"{b}__{d}" for b in ("a", "b") for d in RIGID_BODY_DOFS)
    theirs = [f"{b}__{d.capitalize()}" for b in ("a", "b") for d in RIGID_BODY_DOFS]
    co = _coefficients_from_capytaine(ds, ours, theirs, ["a", "b"], refs)
    inertia = ds.inertia_matrix.sel(influenced_dof=theirs, radiating_dof=theirs).values
    rigid = [_body_from_inertia(inertia[6 * i:6 * i + 6, 6 * i:6 * i + 6], cogs[i], refs[i], n)
             for i, n in enumerate(("a", "b"))]
    return cpt, ds, co, rigid, mesh_a.merged(mesh_b), theirs


def test_two_bodies_with_restraints_and_setup_matrices_match_capytaine(capytaine_pair):
    """12 modes, interaction blocks, the paper's restraints (a: surge, sway; b: surge, sway,
    yaw) and Table-3-like additional inertia, damping and restoring on b (33, 55, 35/53)."""
    cpt, ds, co, rigid, mesh, names = capytaine_pair
    assert np.abs(co.added_mass[:, :6, 6:]).max() > 1e-3 * np.abs(co.added_mass).max()
    held = ["a__surge", "a__sway", "b__surge", "b__sway", "b__yaw"]
    mb = rigid[1].mass_kg
    scale = np.diag([mb, mb, mb, 0.05 * mb, 0.05 * mb, 0.05 * mb])

    def setup(d33, d55, d35):
        block = np.zeros((6, 6))
        block[2, 2], block[4, 4], block[2, 4], block[4, 2] = d33, d55, d35, d35
        return block

    m_add = setup(0.16, 0.055, -0.0072) * np.sqrt(np.outer(np.diag(scale), np.diag(scale)))
    b_add = setup(5.2, 1.6, -0.26) * np.sqrt(np.outer(np.diag(scale), np.diag(scale)))
    c_add = setup(480.0, 150.0, -2.1) * np.sqrt(np.outer(np.diag(scale), np.diag(scale)))
    res = solve_motions(co, rigid, mesh=mesh, restrained=held, additional_mass={"b": m_add},
                        additional_damping={"b": b_add}, additional_stiffness={"b": c_add})
    free = [n for n, d in zip(names, co.dofs, strict=True) if d not in held]

    def full(block):
        out = xr.zeros_like(ds.inertia_matrix.sel(influenced_dof=names, radiating_dof=names))
        out[6:, 6:] = block
        return out.sel(influenced_dof=free, radiating_dof=free)

    reduced = ds.sel(influenced_dof=free, radiating_dof=free)
    reduced["inertia_matrix"] = reduced.inertia_matrix + full(m_add)
    theirs = cpt.post_pro.rao(reduced, dissipation=full(b_add), stiffness=full(c_add))
    theirs = theirs.transpose("omega", "wave_direction", "radiating_dof").values
    keep = [co.dofs.index(d) for d in co.dofs if d not in held]
    assert np.abs(res.rao[:, :, keep] - theirs).max() < 1e-6 * np.abs(theirs).max()
    assert np.all(res.rao[:, :, [co.dofs.index(d) for d in held]] == 0.0)
    # the interaction makes b roll in head seas, which a single symmetric box would not
    assert np.abs(res.rao[:, 0, co.dofs.index("b__roll")]).max() > 1e-3


# ====================================================================== the dataset
def test_dataset_netcdf_round_trip_and_json_summary(capytaine_pair, tmp_path):
    cpt, ds_c, co, rigid, mesh, names = capytaine_pair
    res = solve_motions(co, rigid, mesh=mesh, restrained=["a__surge", "b__surge"],
                        roll_damping_fraction=[0.2, None])
    ds = wave_dataset(co, res, ship_length_m=2.0)
    assert set(ds.dims) >= {"omega", "heading", "radiating_dof", "influenced_dof", "body"}
    np.testing.assert_allclose(ds.wave_direction.values, np.degrees(co.headings))
    np.testing.assert_allclose(ds.excitation_force.values, co.excitation)
    np.testing.assert_array_equal(ds.RAO.values, res.rao)
    # our dataset reads like Capytaine's: same added mass under the same names
    np.testing.assert_allclose(
        ds.added_mass.sel(influenced_dof="b__heave", radiating_dof="a__heave").values,
        ds_c.added_mass.sel(influenced_dof="b__Heave", radiating_dof="a__Heave").values)
    for target in (tmp_path / "run.nc", None):
        written = save_netcdf(ds, target)
        back = load_netcdf(target if written is None else written)
        xr.testing.assert_identical(back, ds)
        assert np.iscomplexobj(back.RAO.values) and np.iscomplexobj(back.diffraction_force.values)
    summary = summary_json(back)
    text = json.dumps(summary, allow_nan=False)
    again = json.loads(text)
    assert again["omega_rad_s"] == pytest.approx(list(co.omega))
    roll = again["rao"]["b__roll"]
    assert roll["body"] == "b" and roll["free"] is True
    np.testing.assert_allclose(np.array(roll["amplitude_deg_per_m"]),
                               np.degrees(np.abs(res.rao[:, :, co.dofs.index("b__roll")])).T,
                               rtol=1e-7)
    heave = again["rao"]["a__heave"]
    np.testing.assert_allclose(np.array(heave["phase_deg"]),
                               np.degrees(np.angle(res.rao[:, :, 2])).T, atol=1e-5)
    assert again["rao"]["a__surge"]["free"] is False
    ratio = np.array(again["wavelength_over_length"])
    np.testing.assert_allclose(ratio, (2 * np.pi / co.wavenumber).T / 2.0, rtol=1e-7)
    assert again["water_depth_m"] is None
    assert "added_mass_kg_m2" in again["hydrodynamics"]["a__roll"]


def test_dataset_without_motions_and_deep_water_attrs():
    co, body, c, held = _heave_only([1.0, 2.0], 1e4, 1e3, 1e3, 4e4, 1.0)
    ds = wave_dataset(co)
    assert "RAO" not in ds and ds.attrs["water_depth_m"] == math.inf
    summary = summary_json(ds)
    assert summary["rao"] is None and summary["wavelength_over_length"] is None
    json.dumps(summary, allow_nan=False)
    other = _heave_only([1.0, 3.0], 1e4, 1e3, 1e3, 4e4, 1.0)[0]
    res = solve_motions(other, body, hydrostatic_stiffness_matrix=c, restrained=held)
    with pytest.raises(InputError):
        wave_dataset(co, res)
