"""Forward speed in the Rankine panel method (Yuan, Incecik & Day 2014 eq 8-9, 25-28, 40; issue 8).

What is measured against what:

- encounter frequency: the deep-water closed form ``omega_e = omega_0 + omega_0^2 u0 / g`` in
  head seas, and the inverse;
- the m-terms of eq 8 against their definition;
- the hull's x-derivative operator against analytic gradients (second-order convergence on a
  sphere), the free-surface upwind operators against eq 40 on a square grid (column weights
  ``(1, -2, 1) / dx^2``, upstream only) and against a plane wave on the ring grid (``D_x``
  second order, ``D_xx`` first order, as eq 40 is);
- the Doppler-shifted radiation condition: eq 27 at ``u0 = 0``; the quiescent sector ahead only
  for ``tau > 1/4`` (eq 24's point D);
- ``u0 -> 0`` reproduces the zero-speed solution (issue 8's first "must show");
- symmetry of a body symmetric about ``y = 0`` in head seas;
- the Wigley III hull of Journée (1992, TU Delft report 0909) at Fn 0.2 in head seas: heave
  against the measured RAOs (Table 8-III as quoted by the open-source ``michell`` strip
  theory code, see tests/test_strip_theory.py) and against our own STF strip theory
  (:mod:`solver.strip`); at zero speed against Capytaine's added mass and damping (computed
  on the same mesh: 77.1 kg, 37.3 kg m^2, 314.8 kg/s, 63.5 kg m^2/s at lambda/L = 1.5) and
  strip theory's motions;
- two ships: the cross-body coefficients fall as the separation grows.
"""

import math

import numpy as np
import pytest
from scipy.sparse import csr_matrix

from solver.errors import InputError
from solver.panel.bodies import hemisphere_mesh, sphere_mesh, wigley_mesh
from solver.panel.forward import (
    doppler_condition,
    encounter_frequency,
    m_terms,
    surface_gradient_x,
    upwind_operators,
    wave_frequency,
)
from solver.panel.freesurface import FreeSurfaceOptions, free_surface_mesh
from solver.panel.mesh import PanelMesh
from solver.panel.motions import RigidBody, hydrostatic_stiffness, solve_motions
from solver.panel.problems import solve_wave_problems, wave_elevation
from solver.panel.radiation import finite_depth_wavenumber
from solver.strip import strip_theory_motions, wigley_strip_hull

G = 9.80665
RHO = 1000.0


# ====================================================================== frequencies
def test_encounter_frequency_closed_form_and_inverse():
    u = 2.0
    w0 = np.array([0.5, 1.0, 2.0])
    k0 = w0 ** 2 / G
    we = encounter_frequency(w0, k0, u, math.pi)
    np.testing.assert_allclose(we, w0 + w0 ** 2 * u / G, rtol=1e-14)
    back = [wave_frequency(w, u, math.pi, None, G) for w in we]
    np.testing.assert_allclose(back, w0, rtol=1e-12)
    # finite depth, bow quartering seas: round trip
    h, beta = 12.0, 0.75 * math.pi
    w = 0.9
    k = finite_depth_wavenumber(w, h, G)
    we = float(encounter_frequency(w, k, u, beta))
    assert wave_frequency(we, u, beta, h, G) == pytest.approx(w, rel=1e-12)
    assert wave_frequency(1.3, u, 0.5 * math.pi, h, G) == 1.3      # beam seas: no shift
    with pytest.raises(InputError) as err:
        wave_frequency(1.0, u, 0.0, None, G)
    assert err.value.field == "headings"


def test_m_terms_of_eq_8():
    mesh = hemisphere_mesh(1.0, 4, 12).merged(
        hemisphere_mesh(1.0, 4, 12, center_m=(0, 4), name="other"))
    m = m_terms(mesh)
    n = mesh.normals
    own = mesh.body_index == 0
    np.testing.assert_array_equal(m[:, [0, 1, 2, 3, 6, 7, 8, 9]], 0.0)
    np.testing.assert_array_equal(m[own, 4], n[own, 2])
    np.testing.assert_array_equal(m[own, 5], -n[own, 1])
    np.testing.assert_array_equal(m[~own, 4:6], 0.0)
    np.testing.assert_array_equal(m[~own, 10], n[~own, 2])


# ====================================================================== operators
def _x_derivative_error(mesh):
    c, n = mesh.centroids, mesh.normals
    phi = c[:, 0] ** 2 + c[:, 1] * c[:, 2] + np.sin(c[:, 0])
    grad = np.stack([2 * c[:, 0] + np.cos(c[:, 0]), c[:, 2], c[:, 1]], axis=1)
    q = np.einsum("ij,ij->i", grad, n)
    got = surface_gradient_x(mesh) @ phi + n[:, 0] * q
    return float(np.sqrt(np.mean((got - grad[:, 0]) ** 2)))


def test_hull_x_derivative_converges_at_second_order():
    errors = [_x_derivative_error(sphere_mesh(1.0, (0, 0, 0), n, 2 * n)) for n in (8, 16, 32)]
    assert errors[0] / errors[1] > 3.2 and errors[1] / errors[2] > 3.2, errors
    assert errors[2] < 5e-3
    # an elongated hull with flat panels of aspect ratio about 3
    assert _x_derivative_error(wigley_mesh("III", 3.0, 0.3, 0.1875, 60, 12)) < 5e-3


def _square_grid(n=20, h=0.1):
    xs = np.arange(n + 1) * h
    x, y = np.meshgrid(xs, xs, indexing="ij")
    vertices = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a = (i * (n + 1) + j).ravel()
    faces = np.stack([a, a + 1, a + n + 2, a + n + 1], axis=1)
    return PanelMesh(vertices, faces, "grid")


def _row(op, i, c, h):
    row = csr_matrix(op).getrow(i).toarray().ravel()
    used = np.flatnonzero(row)
    return (row, used, np.round((c[used, 0] - c[i, 0]) / h).astype(int),
            np.round((c[used, 1] - c[i, 1]) / h).astype(int))


def test_upwind_operators_are_eq_40_on_a_square_grid():
    h = 0.1
    grid = _square_grid(20, h)
    d_x, d_xx = upwind_operators(grid, 1.0)
    c = grid.centroids
    i = int(np.argmin(np.hypot(c[:, 0] - 0.55, c[:, 1] - 1.05)))     # an interior point
    # D_xx: eq 40, upstream only, (1, -2, 1) / dx^2 summed over each grid column
    row, used, offset, dy = _row(d_xx, i, c, h)
    assert offset.min() == 0
    for k, value in {0: 1.0, 1: -2.0, 2: 1.0}.items():
        assert row[used[offset == k]].sum() * h * h == pytest.approx(value, abs=1e-9)
    # D_x: central, antisymmetric in x, exact for linear and quadratic functions
    row_x, used_x, offset_x, dy_x = _row(d_x, i, c, h)
    assert offset_x.min() == -offset_x.max()
    assert row_x.sum() == pytest.approx(0.0, abs=1e-9)
    assert (row_x[used_x] * offset_x).sum() * h == pytest.approx(1.0, abs=1e-9)
    assert (row_x[used_x] * offset_x ** 2).sum() == pytest.approx(0.0, abs=1e-9)
    # both symmetric about the grid line through the point
    for r, u, ox, oy in ((row, used, offset, dy), (row_x, used_x, offset_x, dy_x)):
        for a, ox_a, oy_a in zip(u, ox, oy, strict=True):
            mirror = u[(ox == ox_a) & (oy == -oy_a)]
            assert r[mirror[0]] == pytest.approx(r[a], rel=1e-9)
    # with the stream reversed D_xx's stencil goes the other way
    _, d_xx_back = upwind_operators(grid, -1.0)
    row = csr_matrix(d_xx_back).getrow(i).toarray().ravel()
    assert (c[np.flatnonzero(row), 0] <= c[i, 0] + 1e-12).all()


def test_upwind_operators_converge_on_the_ring_grid():
    body = hemisphere_mesh(1.0, 12, 48)
    lam = 2.0
    k = 2 * math.pi / lam
    errors = []
    for ppw in (10, 20):
        domain = free_surface_mesh(body, lam, lam, 4.0, FreeSurfaceOptions(
            panels_per_wavelength=ppw, margin_lengths=1.5))
        fs = domain.free_surface
        x, y = fs.centroids[:, 0], fs.centroids[:, 1]
        phi = np.exp(1j * k * (0.8 * x + 0.6 * y))
        d_x, d_xx = upwind_operators(fs, 1.0)
        errors.append((np.sqrt(np.mean(np.abs(d_x @ phi - 0.8j * k * phi) ** 2)) / k,
                       np.sqrt(np.mean(np.abs(d_xx @ phi + (0.8 * k) ** 2 * phi) ** 2)) / k ** 2))
    (ex1, exx1), (ex2, exx2) = errors
    assert ex2 < 0.04 and ex1 / ex2 > 2.8            # second order (measured 0.103 -> 0.033)
    assert exx2 < 0.25 and exx1 / exx2 > 1.4         # first order, as eq 40 (0.37 -> 0.19)


# ====================================================================== radiation condition
def _circle(radius=5.0):
    body = hemisphere_mesh(1.0, 4, 16)
    return free_surface_mesh(body, 3.0, 3.0, 6.0, FreeSurfaceOptions(radius_m=radius))


def test_doppler_condition_reduces_to_eq_27_and_has_a_quiescent_sector():
    domain = _circle()
    control = domain.control_surface
    w = 2.0
    k = finite_depth_wavenumber(w, 6.0, G)
    at_rest = doppler_condition(control, w, 0.0, 6.0, domain.center_m, G)
    np.testing.assert_allclose(at_rest, -1j * k, rtol=1e-6)
    # tau = 0.2: the ring wave reaches every point, shorter upstream
    u = 0.2 * G / w
    c = doppler_condition(control, w, u, None, domain.center_m, G)
    x = control.centroids[:, 0]
    assert (np.abs(c) > 0).all()
    assert np.abs(c[x > 4.5]).min() > np.abs(c[x < -4.5]).max()
    # tau = 0.6: quiescent (eq 26, C = 0) ahead of the edge (alpha 2.04 rad, radiation.py),
    # eq 25 astern of it
    u = 0.6 * G / w
    c = doppler_condition(control, w, u, None, domain.center_m, G)
    alpha = np.abs(np.arctan2(control.centroids[:, 1], x))
    assert (c[alpha < 1.95] == 0).all() and (c[alpha > 2.15] != 0).all()
    assert (c.imag <= 0).all()                      # outgoing through the panels


# ====================================================================== solutions
def _hemisphere_problem(speed, depth=None, **kw):
    return solve_wave_problems(hemisphere_mesh(1.0, 6, 24), [math.sqrt(G)], [math.pi], depth,
                               rho=RHO, speed_m_s=speed, free_surface=FreeSurfaceOptions(
                                   panels_per_wavelength=8, margin_wavelengths=0.5), **kw)


@pytest.mark.parametrize("depth", [None, 3.0])
def test_small_speed_reproduces_the_zero_speed_solution(depth):
    still = _hemisphere_problem(0.0, depth, radiation_condition="sommerfeld").coefficients
    for pressure in ("direct", "tuck"):
        slow = _hemisphere_problem(1e-5, depth, speed_pressure=pressure).coefficients
        for name in ("added_mass", "damping"):
            a, b = getattr(slow, name), getattr(still, name)
            assert np.abs(a - b).max() < 1e-4 * np.abs(b).max(), name
        assert np.abs(slow.excitation - still.excitation).max() < \
            1e-4 * np.abs(still.excitation).max()
    assert slow.speed_m_s == 1e-5 and "forward speed" in slow.method


def test_hemisphere_at_tau_06_keeps_positive_damping_as_the_hull_is_refined():
    """A heaving/surging hemisphere at tau = 0.6 (ka = 1): with the central D_x also ahead of
    the bow and behind the stern, where the fit extrapolates, the 10 x 40 hull gave surge
    damping -912 kg/s (8 x 32: +1786); with the one-sided fit there (solver.panel.forward,
    CENTRAL_BALANCE) 1570 and 1269, heave 1261 and 1167.  A radiating body alone loses
    energy: B_jj > 0."""
    w = math.sqrt(G)
    u = 0.6 * G / w
    damping = []
    for n in (8, 10):
        c = solve_wave_problems(hemisphere_mesh(1.0, n, 4 * n), [w], [math.pi], None, rho=RHO,
                                speed_m_s=u, free_surface=FreeSurfaceOptions(
                                    panels_per_wavelength=10, margin_wavelengths=0.5)
                                ).coefficients
        damping.append(np.diag(c.damping[0]))
    coarse, fine = damping
    assert (coarse[[0, 2]] > 0).all() and (fine[[0, 2]] > 0).all(), damping
    assert fine[2] == pytest.approx(coarse[2], rel=0.10)
    assert fine[0] == pytest.approx(coarse[0], rel=0.25)


def test_forward_speed_symmetry_and_refusals():
    sol = _hemisphere_problem(0.3)
    c = sol.coefficients
    scale_a, scale_f = np.abs(c.added_mass).max(), np.abs(c.excitation).max()
    sym, anti = [0, 2, 4], [1, 3, 5]                 # modes even and odd in y
    assert np.abs(c.added_mass[0][np.ix_(sym, anti)]).max() < 1e-9 * scale_a
    assert np.abs(c.excitation[0, 0, anti]).max() < 1e-9 * scale_f
    assert c.wave_omega[0, 0] < c.omega[0]           # head seas: met faster
    assert c.damping[0, 2, 2] > 0 and c.damping[0, 0, 0] > 0
    with pytest.raises(InputError) as err:
        _hemisphere_problem(0.3, radiation_condition="eigenfunction")
    assert err.value.field == "radiation_condition"
    with pytest.raises(InputError) as err:           # raised sources: Kelvin waves resolved
        _hemisphere_problem(0.3, formulation="source")
    assert err.value.field == "free_surface.kelvin_panels"
    with pytest.raises(InputError):
        _hemisphere_problem(-1.0)


# ====================================================================== Wigley III
L, B, T = 3.0, 0.3, 0.1875
JOURNEE_III_HEAVE_FN02 = [(1.5, 0.81), (2.0, 0.90)]
"""Measured heave RAO at Fn 0.2 (lambda/L, |z|/zeta).  At lambda/L = 1.25 (0.71) the 3-D
result is 8 % high (30 x 6 panels; strip theory 9 %), and at Fn 0.3 the heave resonance is
overpredicted (2.30 against 1.28 measured at lambda/L = 1.25; 1.47 against 1.11 at 1.384;
+13 % at 1.5, +2 % at 2.0).  At lambda/L = 1.25 (tau 1.13) it is 2.31, 2.16, 1.95 with 4, 8,
12 panels per Kelvin wavelength, 1.98 with 20 and 14 per ring wave (12,718 panels), 2.25 with
40 x 8 hull panels, 2.30 in a domain twice as wide, 2.57 with the Nakos condition, 1.96 / 2.19
in Yuan, Incecik & Day's (2014) raised-source formulation: never below 1.95.  The heave coefficients
come close to the forced-heave measurement there (A33 36.1, B33 241 against about 33.5 and 245) but
the pitch damping B55 stays 51-59 kg m^2/s against strip theory's 110.  Without eq 9's speed terms
(encounter frequency, m-terms, Tuck pressure) the same mesh gives 1.37 (strip theory 1.34):
the overprediction comes with the uniform-stream free-surface condition of eq 9 (the steady
disturbance neglected, Yuan, Incecik & Day 2014 eq 1); the service warns above Fn 0.25
(app/services/panel_waves.py)."""


def _wigley_motions(fn, lam_over_l, n_length, n_girth, ppw, **kw):
    mesh = wigley_mesh("III", L, B, T, n_length, n_girth)
    cog = (L / 2, 0.0, float(np.asarray(mesh.center_of_buoyancy).reshape(-1)[2]))
    u = fn * math.sqrt(G * L)
    k0 = 2 * math.pi / (np.asarray(lam_over_l) * L)
    w0 = np.sqrt(G * k0)
    we = encounter_frequency(w0, k0, u, math.pi)
    sol = solve_wave_problems(mesh, we, [math.pi], None, rho=RHO, reference_points=[cog],
                              speed_m_s=u, free_surface=FreeSurfaceOptions(
                                  panels_per_wavelength=ppw), **kw)
    body = RigidBody.floating(mesh, cog, (0.35 * B, 0.25 * L, 0.25 * L), rho_kg_m3=RHO,
                              reference_point_m=cog)
    motions = solve_motions(sol.coefficients, body, mesh=mesh,
                            restrained=("surge", "sway", "roll", "yaw"))
    order = np.argsort(np.argsort(we))               # the solver sorts the frequencies
    strip = strip_theory_motions(wigley_strip_hull("III", L, B, T), u, w0, math.pi, rho=RHO,
                                 g=G, radius_of_gyration_m=0.25 * L)
    return sol, motions.rao[order, 0], strip, k0


def test_wigley_zero_speed_against_capytaine_and_strip_theory():
    sol, rao, strip, k0 = _wigley_motions(0.0, [1.5], 30, 6, 10)
    c = sol.coefficients
    # Capytaine 3.0 (direct method, infinite depth) on the 40 x 8 mesh of the same hull
    assert c.added_mass[0, 2, 2] == pytest.approx(77.09, rel=0.03)
    assert c.added_mass[0, 4, 4] == pytest.approx(37.32, rel=0.03)
    assert c.damping[0, 2, 2] == pytest.approx(314.84, rel=0.03)
    assert c.damping[0, 4, 4] == pytest.approx(63.54, rel=0.05)
    assert abs(rao[0, 2]) == pytest.approx(abs(strip.heave[0]), rel=0.05)
    assert abs(rao[0, 4]) == pytest.approx(abs(strip.pitch[0]), rel=0.05)


def test_wigley_at_fn_02_against_journee_and_strip_theory():
    lam, measured = np.array(JOURNEE_III_HEAVE_FN02).T
    sol, rao, strip, k0 = _wigley_motions(0.2, lam, 40, 8, 13)
    heave = np.abs(rao[:, 2])
    # measured 0.2 % and 2.9 % high at lambda/L 2 and 1.5 (30 x 6 panels, 10 per wavelength:
    # 1.7 % and 4.6 %)
    assert np.all(np.abs(heave / measured - 1.0) < 0.05), heave
    assert np.all(np.abs(heave / np.abs(strip.heave) - 1.0) < 0.05), (heave, strip.heave)
    tau = 0.2 * math.sqrt(G * L) * sol.coefficients.omega / G
    assert (tau > 0.25).all()
    # pitch within 25 % of strip theory (which is 10-15 % low at zero speed, test_strip_theory)
    pitch = np.abs(rao[:, 4])
    assert np.all(np.abs(pitch / np.abs(strip.pitch) - 1.0) < 0.25), (pitch, strip.pitch)


def test_wigley_at_fn_02_the_seeds_raised_sources_agree_with_the_direct_formulation():
    """Yuan, Incecik & Day's (2014) own scheme (s. 4) -- sources raised sqrt(area) above the free
    surface, phi_x analytic, phi_xx by eq 40 -- against the direct formulation on the same hull and
    free surface (Wigley III, Fn 0.2, lambda/L 1.5): heave 0.856 and 0.842 (measured 0.81), pitch
    1.182 and 1.175 k; at Fn 0.3 (tau 1.1, 12 panels per Kelvin wavelength) 1.96 and 1.95
    at lambda/L 1.25 (solver.panel.problems notes)."""
    results = {}
    for formulation in ("source", "direct"):
        mesh = wigley_mesh("III", L, B, T, 20, 4)
        cog = (L / 2, 0.0, float(np.asarray(mesh.center_of_buoyancy).reshape(-1)[2]))
        u = 0.2 * math.sqrt(G * L)
        k0 = 2 * math.pi / (1.5 * L)
        we = encounter_frequency(math.sqrt(G * k0), k0, u, math.pi)
        sol = solve_wave_problems(mesh, [we], [math.pi], None, rho=RHO, reference_points=[cog],
                                  speed_m_s=u, formulation=formulation,
                                  free_surface=FreeSurfaceOptions(
                                      panels_per_wavelength=8, kelvin_panels=12.0))
        body = RigidBody.floating(mesh, cog, (0.35 * B, 0.25 * L, 0.25 * L), rho_kg_m3=RHO,
                                  reference_point_m=cog)
        rao = solve_motions(sol.coefficients, body, mesh=mesh,
                            restrained=("surge", "sway", "roll", "yaw")).rao[0, 0]
        results[formulation] = (abs(rao[2]), abs(rao[4]) / k0)
    (heave_s, pitch_s), (heave_d, pitch_d) = results["source"], results["direct"]
    assert heave_s == pytest.approx(heave_d, rel=0.04)
    assert pitch_s == pytest.approx(pitch_d, rel=0.04)
    assert heave_s == pytest.approx(0.81, rel=0.08)           # Journée, Table 8-III


# ====================================================================== two ships
def test_cross_body_terms_fall_with_separation():
    """Two hemispheres side by side at tau = 0.1 (ka = 0.5): the magnitude of the cross-body
    radiation impedance ``|omega^2 A_ab + i omega B_ab|`` (the waves one ship's motion sends
    to the other) falls as the ring waves spread, like ``r^(-1/2)``: heave 0.338, 0.262,
    0.164 of the ship's own at 3, 6, 12 m between the centres; sway 0.212, 0.129, 0.094."""
    w = math.sqrt(0.5 * G)
    ratios = []
    for gap in (3.0, 6.0, 12.0):
        mesh = hemisphere_mesh(1.0, 5, 20, center_m=(0.0, -gap / 2)).merged(
            hemisphere_mesh(1.0, 5, 20, center_m=(0.0, gap / 2), name="other"))
        c = solve_wave_problems(mesh, [w], [math.pi], None, rho=RHO, speed_m_s=0.1 * G / w,
                                reference_points=[(0, -gap / 2, 0), (0, gap / 2, 0)],
                                free_surface=FreeSurfaceOptions(panels_per_wavelength=8,
                                                                margin_wavelengths=0.3)
                                ).coefficients
        z = w * w * c.added_mass[0] + 1j * w * c.damping[0]
        ratios.append((abs(z[2, 8]) / abs(z[2, 2]), abs(z[1, 7]) / abs(z[1, 1])))
    heave, sway = np.array(ratios).T
    for values in (heave, sway):
        assert values[0] > values[1] > values[2]
        assert values[2] / values[0] == pytest.approx(math.sqrt(3.0 / 12.0), rel=0.25)


# ====================================================================== radiation conditions
def _heave_hemisphere(tau, condition, margin=1.0, ppw=10, n=(8, 32)):
    w = math.sqrt(G)
    return solve_wave_problems(hemisphere_mesh(1.0, *n), [w], [math.pi], None, rho=RHO,
                               speed_m_s=tau * G / w, radiation_condition=condition,
                               free_surface=FreeSurfaceOptions(panels_per_wavelength=ppw,
                                                               margin_wavelengths=margin))


def test_nakos_upstream_condition_fails_below_tau_quarter_and_agrees_above():
    """Yuan, Incecik & Day 2014 s. 5.2.2 / figs 21-22: eq 43 diverges for tau < 0.25, and above
    about 0.35 the two conditions give nearly the same forces.  Heaving hemisphere, ka = 1: at tau =
    0.15 the heave damping with eq 43 falls from 1435 to 826 kg/s as the control surface moves from
    one to two wavelengths out (the Doppler condition: 1677, 1608); at tau = 0.6 the two agree
    within 6 % of the largest coefficient (at tau = 0.4: 1 % two wavelengths out, 21 % one
    out)."""
    low = {c: _heave_hemisphere(0.15, c).coefficients for c in ("doppler", "nakos")}
    assert low["nakos"].damping[0, 2, 2] < 0.9 * low["doppler"].damping[0, 2, 2]
    high = {c: _heave_hemisphere(0.6, c).coefficients for c in ("doppler", "nakos")}
    for name in ("added_mass", "damping"):
        a, b = getattr(high["nakos"], name)[0], getattr(high["doppler"], name)[0]
        assert np.abs(a - b).max() < 0.07 * np.abs(b).max(), name
    assert np.abs(high["nakos"].excitation - high["doppler"].excitation).max() < \
        0.02 * np.abs(high["doppler"].excitation).max()
    with pytest.raises(InputError) as err:
        _heave_hemisphere(0.0, "nakos")
    assert err.value.field == "radiation_condition"


def test_doppler_condition_reflects_less_than_sommerfeld_below_tau_quarter():
    """Yuan, Incecik & Day 2014 figs 15-16 (tau < 0.25): the radiated waves of a heaving hemisphere
    at tau = 0.15, computed with the control surface one and 1.6 wavelengths out; in the inner
    region both domains share, the Doppler-corrected condition changes the field by 9 % (rms), eq 27
    without the correction by 17 % (at tau = 0.2 with 8 panels per wavelength: 2.5 % and 8 %)."""
    change = {}
    for condition in ("doppler", "sommerfeld"):
        fields = []
        for margin in (1.0, 1.6):
            sol = _heave_hemisphere(0.15, condition, margin, ppw=7, n=(6, 24))
            if margin == 1.0:
                r_max = 0.85 * sol.bands[0].domain.extent_m[0]
            r = np.linspace(1.6, r_max, 25)
            theta = np.linspace(0.0, 2 * math.pi, 73)[:-1]
            points = np.stack([np.outer(r, np.cos(theta)).ravel(),
                               np.outer(r, np.sin(theta)).ravel()], axis=1)
            heave = np.zeros((1, 1, 6), dtype=complex)
            heave[0, 0, 2] = 1.0
            fields.append(wave_elevation(sol, points, heave, incident=False,
                                         diffracted=False)[0, 0])
        a, b = fields
        change[condition] = np.sqrt(np.mean(np.abs(a - b) ** 2) / np.mean(np.abs(b) ** 2))
    assert change["doppler"] < 0.12
    assert change["doppler"] < 0.65 * change["sommerfeld"], change


# ====================================================================== independent codes
def test_encounter_frequency_approximation_against_capytaine():
    """Without eq 9's speed terms the model is Capytaine's forward-speed one (encounter
    frequency, m-terms, u0 phi_x in the pressure): Wigley III, Fn 0.2, lambda/L 1.5."""
    cpt = pytest.importorskip("capytaine")
    mesh = wigley_mesh("III", L, B, T, 30, 6)
    cog = (L / 2, 0.0, float(np.asarray(mesh.center_of_buoyancy).reshape(-1)[2]))
    u = 0.2 * math.sqrt(G * L)
    k0 = 2 * math.pi / (1.5 * L)
    w0 = math.sqrt(G * k0)
    we = float(encounter_frequency(w0, k0, u, math.pi))
    ours = solve_wave_problems(mesh, [we], [math.pi], None, rho=RHO, reference_points=[cog],
                               speed_m_s=u, free_surface_speed=False).coefficients
    body = cpt.FloatingBody(mesh=cpt.Mesh(vertices=mesh.vertices, faces=mesh.faces),
                            dofs=cpt.rigid_body_dofs(rotation_center=cog))
    solver = cpt.BEMSolver(method="indirect")          # its direct method has no speed
    index = {"Heave": 2, "Pitch": 4}
    for dof in index:
        r = solver.solve(cpt.RadiationProblem(body=body, radiating_dof=dof, omega=w0,
                                              forward_speed=u, wave_direction=math.pi,
                                              rho=RHO, g=G, water_depth=np.inf))
        assert r.encounter_omega == pytest.approx(we, rel=1e-12)
        for force in index:
            a, b = r.added_masses[force], r.radiation_dampings[force]
            scale_a = max(abs(r.added_masses[f]) for f in index)
            scale_b = max(abs(r.radiation_dampings[f]) for f in index)
            # measured: within 3-5 % (A33 -5.3 %, A53 -4.9 %, B55 -4.3 %, B53 0.1 %)
            assert abs(ours.added_mass[0, index[force], index[dof]] - a) < 0.06 * scale_a
            assert abs(ours.damping[0, index[force], index[dof]] - b) < 0.06 * scale_b
    d = solver.solve(cpt.DiffractionProblem(body=body, omega=w0, forward_speed=u,
                                            wave_direction=math.pi, rho=RHO, g=G,
                                            water_depth=np.inf))
    fk = cpt.bem.airy_waves.froude_krylov_force(d)
    for dof, i in index.items():
        assert abs(ours.excitation[0, 0, i] - (d.forces[dof] + fk[dof])) < \
            0.03 * abs(d.forces[dof] + fk[dof])              # measured 1-2 %


JOURNEE_III_FN03_HEAVE = [(2.22, 0.707, 1.963), (2.78, 0.537, 1.994), (3.34, 0.465, 1.854),
                          (3.88, 0.425, 1.706), (4.45, 0.421, 1.518)]
"""Journée (1992) Table 2-III, Wigley III forced in heave at Fn 0.3: ``omega_e sqrt(L/g)``,
``A33 / (rho V)``, ``B33 / (rho V) sqrt(L/g)`` (as quoted by ``michell``'s validation)."""


JOURNEE_III_FN03_LOADS = [(2.0, 0.577, 0.658), (1.75, 0.515, 0.600), (1.5, 0.454, 0.546),
                          (1.25, 0.345, 0.444)]
"""Table 6-III, Wigley III held in head waves at Fn 0.3: ``lambda/L``, ``|X3| / (C33 zeta)``,
``|X5| / (k C55 zeta)``."""


def test_wigley_heave_coefficients_at_fn_03_against_journee():
    g = 9.81
    mesh = wigley_mesh("III", L, B, T, 30, 6)
    cog = (L / 2, 0.0, float(np.asarray(mesh.center_of_buoyancy).reshape(-1)[2]))
    wn, a_exp, b_exp = np.array(JOURNEE_III_FN03_HEAVE).T
    sol = solve_wave_problems(mesh, wn / math.sqrt(L / g), [math.pi], None, rho=RHO,
                              gravity=g, reference_points=[cog],
                              speed_m_s=0.3 * math.sqrt(g * L),
                              free_surface=FreeSurfaceOptions(panels_per_wavelength=10))
    c = sol.coefficients
    a = c.added_mass[:, 2, 2] / (RHO * mesh.volume)
    b = c.damping[:, 2, 2] / (RHO * mesh.volume) * math.sqrt(L / g)
    # measured: A33 -2, +11, +15, +18, +15 %; B33 -16, -15, -11, -9, -7 % (without eq 9's
    # speed terms, the encounter-frequency approximation: A33 +20 ... -5 %, B33 +20 ... -3 %)
    assert np.all(np.abs(a / a_exp - 1.0) < 0.20), a
    assert np.all(np.abs(b / b_exp - 1.0) < 0.18), b


def test_wigley_wave_loads_at_fn_03_against_journee():
    g = 9.81
    mesh = wigley_mesh("III", L, B, T, 30, 6)
    cog = (L / 2, 0.0, float(np.asarray(mesh.center_of_buoyancy).reshape(-1)[2]))
    lam, x3_exp, x5_exp = np.array(JOURNEE_III_FN03_LOADS).T
    u = 0.3 * math.sqrt(g * L)
    k0 = 2 * math.pi / (lam * L)
    we = encounter_frequency(np.sqrt(g * k0), k0, u, math.pi)
    c = solve_wave_problems(mesh, we, [math.pi], None, rho=RHO, gravity=g,
                            reference_points=[cog], speed_m_s=u,
                            free_surface=FreeSurfaceOptions(panels_per_wavelength=10)
                            ).coefficients
    body = RigidBody.floating(mesh, cog, (0.35 * B, 0.75, 0.75), rho_kg_m3=RHO,
                              reference_point_m=cog)
    stiffness = hydrostatic_stiffness(mesh, body, rho_kg_m3=RHO, gravity_m_s2=g)
    order = np.argsort(np.argsort(we))
    x3 = np.abs(c.excitation[order, 0, 2]) / stiffness[2, 2]
    x5 = np.abs(c.excitation[order, 0, 4]) / (k0 * stiffness[4, 4])
    # measured: X3 +2, +1, -5, -10 %; X5 +1, +1, -3, -5 % at lambda/L 2, 1.75, 1.5, 1.25
    assert np.all(np.abs(x3 / x3_exp - 1.0) < 0.12), x3
    assert np.all(np.abs(x5 / x5_exp - 1.0) < 0.07), x5


def _wigley_raos(depth, n_length, n_girth, ppw, margin):
    mesh = wigley_mesh("III", L, B, T, n_length, n_girth)
    cog = (L / 2, 0.0, float(np.asarray(mesh.center_of_buoyancy).reshape(-1)[2]))
    u = 0.2 * math.sqrt(G * L)
    k0 = 2 * math.pi / (np.array([1.5]) * L)
    w0 = np.sqrt(G * k0 * (1.0 if depth is None else np.tanh(k0 * depth)))
    we = encounter_frequency(w0, k0, u, math.pi)
    sol = solve_wave_problems(mesh, we, [math.pi], depth, rho=RHO, reference_points=[cog],
                              speed_m_s=u, free_surface=FreeSurfaceOptions(
                                  panels_per_wavelength=ppw, margin_wavelengths=margin))
    body = RigidBody.floating(mesh, cog, (0.35 * B, 0.75, 0.75), rho_kg_m3=RHO,
                              reference_point_m=cog)
    rao = solve_motions(sol.coefficients, body, mesh=mesh,
                        restrained=("surge", "sway", "roll", "yaw")).rao[:, 0]
    return np.abs(rao[:, 2]), np.abs(rao[:, 4]) / k0


def test_wigley_raos_converge_with_panels_and_domain_in_deep_and_finite_depth():
    """Wigley III at Fn 0.2, lambda/L 1.5, head seas (tau 0.58): heave 0.845 and pitch/k
    1.202 in deep water (30 x 6 panels, 10 per wavelength and 4 per Kelvin wavelength,
    control surface half a wavelength out); 0.847, 1.203 with 36 x 8 and 12; 0.846, 1.200 a
    wavelength out.  In 0.5 m of water (h/T = 2.7): 0.769, 1.016; 0.770, 1.013 a wavelength
    out; 0.770, 1.017 finer.  (Without the Kelvin-wave rule, deep water: 0.834, 1.206.)"""
    deep = _wigley_raos(None, 30, 6, 10, 0.5)
    finer = _wigley_raos(None, 36, 8, 12, 0.5)
    shallow = _wigley_raos(0.5, 30, 6, 10, 0.5)
    wider = _wigley_raos(0.5, 30, 6, 10, 1.0)
    for a, b in ((deep, finer), (shallow, wider)):
        for x, y in zip(a, b, strict=True):
            np.testing.assert_allclose(x, y, rtol=0.01)
    # the finite depth lowers both (shallower wave kinematics under the keel)
    assert (shallow[0] < 0.95 * deep[0]).all() and (shallow[1] < 0.9 * deep[1]).all()


def test_kelvin_wave_rule_makes_high_tau_results_independent_of_the_domain():
    """Heaving hemisphere at tau = 0.6 (ka = 1): with the free surface meshed for the ring
    waves alone (10 panels per wavelength, 1 per transverse Kelvin wavelength) the heave
    damping moved from 1167 to 1296 kg/s when the control surface went from one to two
    wavelengths out; with 4 panels per Kelvin wavelength (the default) 1325 and 1323 at half
    and one wavelength, with 6: 1329, 1326."""
    w = math.sqrt(G)
    damping = []
    for margin in (0.5, 1.0):
        c = solve_wave_problems(hemisphere_mesh(1.0, 8, 32), [w], [math.pi], None,
                                speed_m_s=0.6 * G / w, free_surface=FreeSurfaceOptions(
                                    panels_per_wavelength=10, margin_wavelengths=margin)
                                ).coefficients
        damping.append(c.damping[0, 2, 2])
    assert damping[1] == pytest.approx(damping[0], rel=0.01)
