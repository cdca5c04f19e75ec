"""The wave allowance of the UKC check: spectra, closed-form RAOs, keel-point statistics.

Checked against closed forms and independent computations (quadrature, Monte Carlo, the
project's strip theory, the public dvk calculator's test cases), never against numbers this
code produced once.  Measured agreement is recorded beside each comparison and in
``docs/seakeeping.md``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, optimize

from solver.constants import GRAVITY_M_S2 as G
from solver.dispersion import wavelength, wavenumber
from solver.errors import InputError, PhysicsError
from solver.panel.radiation import finite_depth_wavenumber
from solver.seakeeping import (
    MotionOptions,
    MotionShip,
    RaoTable,
    SeaState,
    WaveComponent,
    closed_form_raos,
    encounter_spectrum,
    exceedance_probability,
    heading_to_beta_deg,
    jonswap,
    keel_motion,
    kitaigorodskii_factor,
    most_probable_maximum,
    pierson_moskowitz,
    tma,
)
from solver.seakeeping.spectra import goda_normalisation, jonswap_normalisation
from solver.strip import strip_theory_motions, wigley_strip_hull

SHIP = MotionShip(lpp_m=200.0, beam_m=32.0, draft_m=12.0, block_coefficient=0.7, gm_m=2.0)
POINTS_X = [0.0, 200.0, 100.0, 100.0]          # stern, bow, bilges (x from the AP)
POINTS_Y = [0.0, 0.0, 16.0, -16.0]             # port bilge, starboard bilge


def _unit_table(x_ref=100.0):
    w = np.linspace(0.02, 8.0, 800)
    b = np.array([0.0, 90.0, 180.0])
    one = np.ones((w.size, b.size), dtype=complex)
    zero = np.zeros((w.size, b.size))
    return RaoTable(w, b, one, zero, zero, x_ref, source="unit heave")


def _quad(f, a=1e-3, b=math.inf):
    """int_a^b f by adaptive quadrature, split where spectra peak."""
    total = 0.0
    edges = [a, 0.3, 0.5, 0.7, 1.0, 1.5, 3.0, 8.0, b]
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        total += integrate.quad(f, lo, hi, limit=400, epsabs=0.0, epsrel=1e-11)[0]
    return total


# ====================================================================== dispersion
def test_wavenumber_matches_the_panel_solver_and_dvk_wavelengths():
    w = np.array([0.05, 0.3, 0.8, 2.0, 5.0])
    k = wavenumber(w, 15.0)
    ref = np.array([finite_depth_wavenumber(x, 15.0) for x in w])
    np.testing.assert_allclose(k, ref, rtol=1e-12)
    np.testing.assert_allclose(w * w, G * k * np.tanh(k * 15.0), rtol=1e-12)
    # finnishtransportagency/dvk squat/src/utils/calculations.test.tsx, "calculates correct
    # wave length properties": T = 30 s, 18 m -> 393.13 m (Hunt's approximation of the
    # dispersion relation, ~0.1 %) and 1404.7 m deep.  Measured: 393.23 m (+0.024 %).
    assert wavelength(30.0, 18.0) == pytest.approx(393.13, rel=1e-3)
    assert wavelength(30.0, None) == pytest.approx(1404.7, rel=1e-4)


# ====================================================================== spectra
@pytest.mark.parametrize("hs, tp", [(1.0, 6.0), (2.5, 10.0), (6.0, 15.0)])
def test_pierson_moskowitz_m0_and_peak(hs, tp):
    m0 = _quad(lambda w: float(pierson_moskowitz(np.array([w]), hs, tp)[0]))
    assert m0 == pytest.approx(hs * hs / 16.0, rel=1e-8)
    w = np.linspace(0.2, 3.0, 20001)
    assert w[np.argmax(pierson_moskowitz(w, hs, tp))] == pytest.approx(2 * math.pi / tp,
                                                                       abs=2e-4)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 7.0, 20.0, 50.0])
def test_jonswap_m0_is_hs2_over_16(gamma):
    hs, tp = 2.0, 9.0
    m0 = _quad(lambda w: float(jonswap(np.array([w]), hs, tp, gamma)[0]))
    assert m0 == pytest.approx(hs * hs / 16.0, rel=1e-8)
    w = np.linspace(0.3, 2.0, 40001)
    assert w[np.argmax(jonswap(w, hs, tp, gamma))] == pytest.approx(2 * math.pi / tp, abs=1e-3)


def test_jonswap_gamma_one_is_pierson_moskowitz_and_goda_is_close():
    w = np.linspace(0.3, 4.0, 500)
    np.testing.assert_allclose(jonswap(w, 2.0, 9.0, 1.0), pierson_moskowitz(w, 2.0, 9.0),
                               rtol=1e-9)
    # Goda's 1 - 0.287 ln(gamma) against the exact normalisation: measured +0.3 % at 3.3
    assert goda_normalisation(3.3) == pytest.approx(jonswap_normalisation(3.3), rel=0.01)
    np.testing.assert_allclose(jonswap(w, 2.0, 9.0, 3.3, "goda") / jonswap(w, 2.0, 9.0, 3.3),
                               goda_normalisation(3.3) / jonswap_normalisation(3.3))


def test_kitaigorodskii_factor_against_its_definition():
    """phi_K = [k^-3 dk/dw]_h / [k^-3 dk/dw]_deep, by central differences of k(omega)."""
    h = 12.0
    w = np.linspace(0.1, 3.0, 60)
    dw = 1e-5 * w
    kh = wavenumber(w, h)
    dk = (wavenumber(w + dw, h) - wavenumber(w - dw, h)) / (2 * dw)
    k0, dk0 = w * w / G, 2 * w / G
    ref = (dk / kh ** 3) / (dk0 / k0 ** 3)
    np.testing.assert_allclose(kitaigorodskii_factor(w, h), ref, rtol=1e-6)
    # shallow-water limit: tanh^2(kh) / 2 -> (kh)^2 / 2 = omega^2 h / (2 g)
    small = np.array([1e-3])
    assert kitaigorodskii_factor(small, h)[0] == pytest.approx(small[0] ** 2 * h / (2 * G),
                                                               rel=1e-3)
    np.testing.assert_allclose(kitaigorodskii_factor(w, 1e5), 1.0, atol=1e-12)


def test_tma_deep_is_jonswap_and_local_hs_is_kept():
    w = np.linspace(0.2, 3.0, 400)
    np.testing.assert_allclose(tma(w, 2.0, 10.0, 2000.0), jonswap(w, 2.0, 10.0), rtol=1e-5)
    hs, tp, h = 2.0, 10.0, 14.0
    local = _quad(lambda x: float(tma(np.array([x]), hs, tp, h)[0]))
    assert local == pytest.approx(hs * hs / 16.0, rel=1e-6)
    deep = _quad(lambda x: float(tma(np.array([x]), hs, tp, h, hs_is_local=False)[0]))
    direct = _quad(lambda x: float(jonswap(np.array([x]), hs, tp)[0]
                                   * kitaigorodskii_factor(np.array([x]), h)[0]))
    assert deep == pytest.approx(direct, rel=1e-9)
    assert deep < 0.9 * hs * hs / 16.0           # energy lost to the depth (Tp 10 s, 14 m)


@pytest.mark.parametrize("component, depth, error, field", [
    (dict(significant_height_m=-1.0), 20.0, InputError, "waves.significant_height_m"),
    (dict(peak_period_s=0.0), 20.0, InputError, "waves.peak_period_s"),
    (dict(peak_period_s=-3.0), 20.0, InputError, "waves.peak_period_s"),
    (dict(gamma=0.5), 20.0, InputError, "waves.gamma"),
    (dict(direction_deg=float("nan")), 20.0, InputError, "waves.direction_deg"),
    (dict(spectrum="bretschneider"), 20.0, InputError, "waves.spectrum"),
    # 5 m in 4 s: L_p = 25 m in deep water, Hs/L = 1/5 > 1/7
    (dict(significant_height_m=5.0, peak_period_s=4.0), None, PhysicsError,
     "waves.peak_period_s"),
    # 3 m in 3.5 m of water: above 0.78 h
    (dict(significant_height_m=3.0), 3.5, PhysicsError, "waves.significant_height_m"),
])
def test_impossible_sea_states_are_refused(component, depth, error, field):
    values = dict(significant_height_m=1.5, peak_period_s=9.0, direction_deg=250.0)
    values.update(component)
    with pytest.raises(error) as info:
        SeaState((WaveComponent(**values),), depth_m=depth)
    assert info.value.field == field
    assert info.value.reason


def test_second_component_errors_name_the_component():
    with pytest.raises(PhysicsError) as info:
        SeaState((WaveComponent(1.0, 12.0, 250.0), WaveComponent(4.0, 3.0, 200.0)))
    assert info.value.field == "waves.components[1].peak_period_s"


def test_steepness_uses_the_finite_depth_wavelength():
    # Tp 6 s: L = 56.2 m deep (L/7 = 8.03 m), 48.4 m in 10 m of water (L/7 = 6.91 m, while
    # 0.78 h = 7.8 m): Hs 7.3 m is too steep only in the shallow water
    SeaState((WaveComponent(7.3, 6.0, 0.0),), depth_m=None)
    with pytest.raises(PhysicsError) as info:
        SeaState((WaveComponent(7.3, 6.0, 0.0),), depth_m=10.0)
    assert info.value.field == "waves.peak_period_s"


# ====================================================================== unit RAO moments
@pytest.mark.parametrize("spectrum, gamma, depth", [
    ("jonswap", 3.3, None), ("pierson_moskowitz", 1.0, None), ("jonswap", 20.0, None),
    ("jonswap", 3.3, 15.0), ("pierson_moskowitz", 1.0, 13.0),
])
def test_unit_rao_gives_hs2_over_16(spectrum, gamma, depth):
    sea = SeaState((WaveComponent(2.0, 10.0, 250.0, spectrum, gamma),), depth_m=depth)
    out = keel_motion(SHIP, sea, 0.0, 250.0, [100.0], [0.0], 3600.0, raos=_unit_table())
    assert out.m0_m2[0] == pytest.approx(2.0 ** 2 / 16.0, rel=1e-3)   # measured <= 4e-4
    assert out.method == "table"


def test_short_crested_unit_rao_keeps_m0():
    sea = SeaState((WaveComponent(2.0, 10.0, 250.0, spreading_s=2.0),), depth_m=20.0)
    out = keel_motion(SHIP, sea, 0.0, 250.0, [100.0], [0.0], 3600.0, raos=_unit_table())
    assert out.m0_m2[0] == pytest.approx(0.25, rel=1e-3)


def test_two_components_add_their_variances():
    swell = WaveComponent(1.0, 14.0, 200.0)
    wind = WaveComponent(1.5, 6.0, 270.0)
    both = keel_motion(SHIP, SeaState((swell, wind), 18.0), 3.0, 250.0, POINTS_X, POINTS_Y,
                       3600.0)
    a = keel_motion(SHIP, SeaState((swell,), 18.0), 3.0, 250.0, POINTS_X, POINTS_Y, 3600.0)
    b = keel_motion(SHIP, SeaState((wind,), 18.0), 3.0, 250.0, POINTS_X, POINTS_Y, 3600.0)
    np.testing.assert_allclose(both.m0_m2, a.m0_m2 + b.m0_m2, rtol=1e-12)
    np.testing.assert_allclose(both.m2_m2_s2, a.m2_m2_s2 + b.m2_m2_s2, rtol=1e-12)


@pytest.mark.parametrize("tp", [12.0, 14.0, 18.0])
def test_narrow_band_sigma_is_rao_at_peak_times_hs_over_4(tp):
    """gamma = 50: sigma ~ |H(omega_p)| Hs/4 (measured within 2-4 % where H is smooth)."""
    ship = MotionShip(100.0, 16.0, 5.0, 0.7, 1.0)
    sea = SeaState((WaveComponent(1.0, tp, 0.0, gamma=50.0),))
    out = keel_motion(ship, sea, 0.0, 0.0, [50.0], [0.0], 3600.0)
    h = closed_form_raos(ship, 2 * math.pi / tp, math.pi, 0.0, None).heave
    assert out.sigma_m[0] == pytest.approx(abs(h) * 1.0 / 4.0, rel=0.05)


# ====================================================================== statistics
@pytest.mark.parametrize("n", [200.0, 1000.0, 1e4, 1e5])
def test_mpm_is_the_mode_of_the_largest_of_n_rayleigh_amplitudes(n):
    """Direct: the mode of N F^(N-1) f, F = 1 - exp(-x^2/2m0) (independent maxima)."""
    m0 = 0.7

    def minus_log_density(x):
        u = x * x / (2 * m0)
        return -((n - 1) * np.log1p(-np.exp(-u)) + np.log(x / m0) - u)

    mode = optimize.minimize_scalar(minus_log_density, bounds=(0.1, 10.0),
                                    method="bounded", options={"xatol": 1e-10}).x
    mpm = float(most_probable_maximum(m0, n))
    # asymptotic formula: measured 0.90 % low at N = 200, 0.53 % at 1e3, 0.30 % at 1e4,
    # 0.19 % at 1e5
    assert mpm == pytest.approx(mode, rel=0.012)
    assert mpm < mode


def test_exceedance_probability_against_monte_carlo_and_independent_maxima():
    rng = np.random.default_rng(20261221)
    m0, n = 0.3, 400
    amplitudes = np.sqrt(-2.0 * m0 * np.log(rng.random((20000, n))))   # Rayleigh(m0)
    largest = amplitudes.max(axis=1)
    for c in (1.5, 1.8, 2.1, 2.4):              # p = 0.9999, 0.836, 0.227, 0.027
        p = float(exceedance_probability(m0, n, c))
        exact = 1.0 - (1.0 - math.exp(-c * c / (2 * m0))) ** n
        mc = float(np.mean(largest > c))
        se = math.sqrt(max(p * (1 - p), 1e-4) / largest.size)
        assert p == pytest.approx(exact, rel=0.02, abs=1e-4)
        assert abs(mc - p) < 5 * se + 1e-3
    assert float(exceedance_probability(m0, n, 0.0)) == pytest.approx(1.0)


def test_zero_crossing_period_against_a_simulated_record_in_following_seas():
    """Tz = 2 pi sqrt(m0/m2) with |omega_e| (the ship outruns part of the spectrum) against
    zero up-crossings counted in a random-phase time series synthesised in the ship's frame
    (4000 components, 20000 s).  Measured: Tz +0.003 %, sigma -0.6 %."""
    ship = MotionShip(150.0, 25.0, 9.0, 0.75, 1.5)
    sea = SeaState((WaveComponent(2.0, 9.0, 0.0, "pierson_moskowitz"),))
    # 4 m/s following: omega_e folds at omega = g / 2U = 1.23 rad/s and changes sign at 2.45
    # (a fold at the spectral peak, as at 8 m/s, makes the record's variance converge too
    # slowly for a test: components met at one omega_e beat over hours)
    speed = 4.0
    out = keel_motion(ship, sea, speed, 180.0, [150.0], [0.0], 3600.0)
    rng = np.random.default_rng(7)
    w = np.sort(rng.uniform(0.3, 3.0, 4000))
    dw = (3.0 - 0.3) / w.size
    beta = math.radians(heading_to_beta_deg(180.0, 0.0))
    r = closed_form_raos(ship, w, beta, speed, None)
    z = r.heave - (150.0 - r.x_ref_m) * r.pitch
    amp = np.abs(z) * np.sqrt(2 * sea.spectrum(0, w) * dw)
    phase = np.angle(z) + rng.uniform(0, 2 * math.pi, w.size)
    t = np.arange(0.0, 20000.0, 0.5)
    record = np.zeros_like(t)
    for i in range(0, w.size, 500):
        record += (amp[i:i + 500, None] * np.cos(r.omega_e[i:i + 500, None] * t[None, :]
                                                   - phase[i:i + 500, None])).sum(axis=0)
    ups = np.count_nonzero((record[:-1] < 0.0) & (record[1:] >= 0.0))
    assert t[-1] / ups == pytest.approx(out.tz_s[0], rel=0.03)
    assert record.std() == pytest.approx(out.sigma_m[0], rel=0.03)


def test_encounter_spectrum_holds_the_moments_in_head_and_following_seas():
    w = np.linspace(0.2, 3.0, 20001)
    s = jonswap(w, 2.0, 9.0)
    for beta, speed in ((math.pi, 6.0), (0.0, 6.0), (0.0, 12.0)):
        k = wavenumber(w, None)
        we = w - k * speed * math.cos(beta)
        grid = np.linspace(0.0, 1.01 * np.abs(we).max(), 400001)
        se = encounter_spectrum(w, s, we, grid)
        m0 = np.trapezoid(s, w)
        m2 = np.trapezoid(we * we * s, w)
        # the fold (c_g = U) makes S_e singular (1/sqrt), bin-averaged on the grid: measured
        # within 1e-13 (m0) and 3e-8 (m2)
        assert np.trapezoid(se, grid) == pytest.approx(m0, rel=1e-4)
        assert np.trapezoid(grid * grid * se, grid) == pytest.approx(m2, rel=1e-3)
    # head seas (monotone): S_e = S / (d omega_e / d omega), 1 + 2 omega U / g in deep water
    w0 = np.array([0.5, 0.7, 1.0])
    grid = np.linspace(0.0, 3.0, 30001)
    se = encounter_spectrum(w, s, w + w * w * 6.0 / G, grid)
    expected = jonswap(w0, 2.0, 9.0) / (1 + 2 * w0 * 6.0 / G)
    np.testing.assert_allclose(np.interp(w0 + w0 * w0 * 6.0 / G, grid, se), expected,
                               rtol=2e-3)


# ====================================================================== closed-form RAOs
@pytest.mark.parametrize("depth", [None, 40.0, 18.0])
def test_heave_and_pitch_follow_long_waves_and_vanish_in_short_ones(depth):
    w = np.array([0.005, 0.01])
    r = closed_form_raos(SHIP, w, math.pi, 0.0, depth)
    k = wavenumber(w, depth)
    np.testing.assert_allclose(np.abs(r.heave), 1.0, atol=0.01)
    np.testing.assert_allclose(np.abs(r.pitch) / k, 1.0, atol=0.02)
    # quasi-static phases: heave with the crest; pitch -i k cos(beta) = +i k in head seas
    # (the hull follows zeta = exp(i k x cos beta): bow down a quarter period before the
    # crest reaches midships)
    np.testing.assert_allclose(np.angle(r.heave), 0.0, atol=0.02)
    np.testing.assert_allclose(r.pitch / (1j * k), 1.0, atol=0.02)
    short = closed_form_raos(SHIP, np.array([2.0, 3.0]), math.pi, 0.0, depth)
    assert np.all(np.abs(short.heave) < 1e-3)
    assert np.all(np.abs(short.pitch) < 1e-4)


def test_beam_seas_pitch_vanishes_and_head_seas_roll_vanishes():
    w = np.linspace(0.2, 1.5, 30)
    beam = closed_form_raos(SHIP, w, math.pi / 2, 0.0, 20.0)
    head = closed_form_raos(SHIP, w, math.pi, 0.0, 20.0)
    np.testing.assert_allclose(np.abs(beam.pitch), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(head.roll), 0.0, atol=1e-12)


def test_roll_peaks_at_the_natural_frequency():
    ship = MotionShip(200.0, 32.0, 12.0, 0.7, 2.0, roll_radius_m=12.8,
                      roll_damping_fraction=0.02)
    wn = math.sqrt(G * 2.0) / 12.8
    w = np.linspace(0.5 * wn, 2.0 * wn, 20001)
    r = closed_form_raos(ship, w, math.pi / 2, 0.0, None)
    assert w[np.argmax(np.abs(r.roll))] == pytest.approx(wn, rel=0.01)
    assert ship.roll_natural_frequency == pytest.approx(wn, rel=1e-12)


def test_port_and_starboard_bilges_swap_under_mirrored_waves():
    sea_a = SeaState((WaveComponent(2.0, 9.0, 250.0 + 60.0),), 20.0)
    sea_b = SeaState((WaveComponent(2.0, 9.0, 250.0 - 60.0),), 20.0)
    a = keel_motion(SHIP, sea_a, 4.0, 250.0, POINTS_X, POINTS_Y, 3600.0)
    b = keel_motion(SHIP, sea_b, 4.0, 250.0, POINTS_X, POINTS_Y, 3600.0)
    np.testing.assert_allclose(a.sigma_m[[0, 1, 2, 3]], b.sigma_m[[0, 1, 3, 2]], rtol=1e-10)
    assert a.sigma_m[2] != pytest.approx(a.sigma_m[3], rel=1e-3)   # the bilges do differ


def test_head_and_following_seas_mirror_bow_and_stern_at_zero_speed():
    head = keel_motion(SHIP, SeaState((WaveComponent(2.0, 9.0, 0.0),), 20.0), 0.0, 0.0,
                       POINTS_X, POINTS_Y, 3600.0)
    follow = keel_motion(SHIP, SeaState((WaveComponent(2.0, 9.0, 180.0),), 20.0), 0.0, 0.0,
                         POINTS_X, POINTS_Y, 3600.0)
    np.testing.assert_allclose(head.sigma_m[[0, 1]], follow.sigma_m[[1, 0]], rtol=1e-10)
    np.testing.assert_allclose(head.tz_s, follow.tz_s, rtol=1e-10)


def test_direction_convention():
    assert heading_to_beta_deg(250.0, 250.0) == pytest.approx(180.0)   # head seas
    assert heading_to_beta_deg(0.0, 90.0) == pytest.approx(90.0)       # from starboard
    assert heading_to_beta_deg(0.0, 270.0) == pytest.approx(270.0)     # from port
    assert heading_to_beta_deg(10.0, 190.0) == pytest.approx(0.0)      # following


def test_waves_from_starboard_lift_the_port_bilge_in_long_waves():
    """Quasi-static roll follows the wave slope: beam waves from starboard (beta = 90 deg)
    raise the port side as the crest arrives (roll phase +90 deg, like the slope i k)."""
    r = closed_form_raos(SHIP, np.array([0.05]), math.pi / 2, 0.0, None)
    # phase lead of the slope, less the damping's lag 2 zeta r / (1 - r^2) = 0.05 rad
    assert np.angle(r.roll[0]) == pytest.approx(math.pi / 2, abs=0.08)


# ====================================================================== strip theory
def test_heave_and_pitch_against_strip_theory_in_deep_water():
    """JMO against the project's STF strip theory (Wigley I, zero speed, head seas).

    Measured closed-form / strip theory, lambda/L = 2, 2.5, 3, 4: heave 0.88, 0.92, 0.95,
    0.97; pitch 0.86, 0.89, 0.91, 0.94.  Shorter waves are further off: at lambda/L = 1.5
    0.77 (heave), 0.80 (pitch), and the box's heave vanishes at lambda = L where the strip
    theory gives 0.26 (docs/seakeeping.md).
    """
    hull = wigley_strip_hull("I")
    length, beam = hull.length_m, float(hull.beam_m.max())
    draft = -float(hull.contour_z.min())
    cb = hull.volume_m3 / (length * beam * draft)
    ship = MotionShip(length, beam, draft, cb, 0.05 * beam, pitch_radius_m=0.25 * length)
    ratio = np.array([2.0, 2.5, 3.0, 4.0])
    k = 2 * math.pi / (ratio * length)
    w = np.sqrt(G * k)
    strip = strip_theory_motions(hull, 0.0, w, math.pi)
    cf = closed_form_raos(ship, w, math.pi, 0.0, None)
    np.testing.assert_allclose(np.abs(cf.heave) / strip.heave_rao, 1.0, atol=0.14)
    np.testing.assert_allclose(np.abs(cf.pitch) / strip.pitch_rao, 1.0, atol=0.16)


# ====================================================================== dvk wave allowance
@pytest.mark.parametrize("wavelength_m, dvk_m", [(400.0, 0.79), (500.0, 0.63)])
def test_pitch_bow_excursion_in_long_waves_against_dvk(wavelength_m, dvk_m):
    """finnishtransportagency/dvk squat/src/utils/calculations.test.tsx, "calculates correct
    wave amplitude properties", second case: L = 100 m, H = 2 m, lambda = 400 and 500 m
    (lambda/L > 2.6, where dvk's pitch RAO is 1): bow excursion k H L / 4 = 0.79 and 0.63 m.
    Ours: the pitch part of the bow's motion, |eta5| (L/2) (H/2), of a 100 m ship at rest in
    head seas.  Measured 0.747 m (-5.4 %) and 0.609 m (-3.4 %): JMO's pitch is 0.95 and 0.97
    of the wave slope at lambda/L = 4 and 5 (dvk's fit reaches 1 at lambda/L = 2.6).
    """
    ship = MotionShip(100.0, 16.0, 6.0, 0.7, 1.0)
    k = 2 * math.pi / wavelength_m
    r = closed_form_raos(ship, math.sqrt(G * k), math.pi, 0.0, None)
    bow = abs(r.pitch) * 50.0 * 1.0
    assert bow == pytest.approx(dvk_m, rel=0.07)


# ====================================================================== keel_motion
def test_keel_motion_result_and_warnings():
    sea = SeaState((WaveComponent(2.0, 10.0, 250.0), WaveComponent(1.0, 14.0, 200.0,
                                                                   spreading_s=4.0)), 15.0)
    out = keel_motion(SHIP, sea, 5.0, 250.0, POINTS_X, POINTS_Y, 1800.0,
                      clearance_m=[1.0, 1.0, 1.0, 1.0])
    assert out.method == "closed_form" and "Jensen, Mansour & Olsen 2004" in out.source
    assert np.all(out.mpm_m > out.sigma_m) and np.all(out.tz_s > 0)
    np.testing.assert_allclose(out.mpm_m, np.sqrt(2 * out.m0_m2 * np.log(1800.0 / out.tz_s)))
    assert out.exceedance_probability.shape == (4,)
    assert any("h/T" in w for w in out.warnings)
    assert out.heave_significant_m > 0 and out.roll_significant_rad > 0


def test_resonant_roll_is_warned():
    ship = MotionShip(200.0, 32.0, 12.0, 0.7, 2.0, roll_radius_m=12.0)
    period = 2 * math.pi * 12.0 / math.sqrt(G * 2.0)
    sea = SeaState((WaveComponent(1.0, period, 90.0),))
    out = keel_motion(ship, sea, 0.0, 0.0, POINTS_X, POINTS_Y, 3600.0)
    assert any("natural roll period" in w for w in out.warnings)


def test_keel_motion_refusals():
    sea = SeaState((WaveComponent(1.0, 9.0, 0.0),), 11.0)
    with pytest.raises(PhysicsError) as info:
        keel_motion(SHIP, sea, 0.0, 0.0, [0.0], [0.0], 600.0)
    assert info.value.field == "water.depth_m"
    sea = SeaState((WaveComponent(1.0, 9.0, 0.0),), 20.0)
    with pytest.raises(InputError):
        keel_motion(SHIP, sea, 0.0, 0.0, [0.0, 1.0], [0.0], 600.0)
    with pytest.raises(InputError):
        keel_motion(SHIP, sea, 0.0, 0.0, [0.0], [0.0], 0.0)
    with pytest.raises(PhysicsError):
        MotionShip(200.0, 32.0, 12.0, 0.7, -0.5)


def test_short_crested_is_the_weighted_sum_of_long_crested_seas():
    """cos^2s(theta/2) spreading: m0 equals the explicitly weighted long-crested sum."""
    s, n = 3.0, 24
    opts = MotionOptions(n_directions=n)
    short = keel_motion(SHIP, SeaState((WaveComponent(2.0, 9.0, 300.0, spreading_s=s),), 25.0),
                        3.0, 250.0, POINTS_X, POINTS_Y, 3600.0, options=opts)
    theta = np.linspace(-180.0, 180.0, n, endpoint=False) + 180.0 / n
    weights = np.cos(np.radians(theta) / 2) ** (2 * s)
    weights[weights <= 1e-3 * weights.max()] = 0.0     # as keel_motion: no energy there
    weights /= weights.sum()
    total = np.zeros(4)
    for th, wt in zip(theta, weights, strict=True):
        # the direction the waves come from turns opposite to beta (compass vs. ship axes)
        one = keel_motion(SHIP, SeaState((WaveComponent(2.0, 9.0, 300.0 - th),), 25.0), 3.0,
                          250.0, POINTS_X, POINTS_Y, 3600.0, options=opts)
        total += wt * one.m0_m2
    np.testing.assert_allclose(short.m0_m2, total, rtol=1e-10)
    head = keel_motion(SHIP, SeaState((WaveComponent(2.0, 9.0, 250.0, spreading_s=s),), 25.0),
                       0.0, 250.0, POINTS_X, POINTS_Y, 3600.0)
    assert head.roll_significant_rad > 0.0       # spread head seas roll the ship


# ====================================================================== properties
_ship = st.builds(MotionShip, lpp_m=st.floats(60.0, 350.0), beam_m=st.floats(10.0, 50.0),
                  draft_m=st.floats(3.0, 15.0), block_coefficient=st.floats(0.5, 0.9),
                  gm_m=st.floats(0.3, 5.0))


@settings(max_examples=40, deadline=None)
@given(ship=_ship, hs=st.floats(0.1, 3.0), factor=st.floats(1.0, 2.0),
       tp=st.floats(6.0, 16.0), direction=st.floats(0.0, 360.0), speed=st.floats(0.0, 8.0))
def test_higher_waves_never_give_a_smaller_mpm(ship, hs, factor, tp, direction, speed):
    depth = ship.draft_m * 1.3 + 4.0
    comps = []
    for h in (hs, hs * factor):
        try:
            comps.append(SeaState((WaveComponent(h, tp, direction),), depth))
        except PhysicsError:
            return
    a, b = (keel_motion(ship, sea, speed, 0.0, [0.0, ship.lpp_m], [0.0, 0.0], 3600.0)
            for sea in comps)
    assert np.all(b.mpm_m >= a.mpm_m * (1 - 1e-12))


@settings(max_examples=40, deadline=None)
@given(ship=_ship, exposure=st.floats(30.0, 1e5), factor=st.floats(1.0, 10.0),
       direction=st.floats(0.0, 360.0), speed=st.floats(0.0, 8.0))
def test_longer_exposure_never_gives_a_smaller_mpm(ship, exposure, factor, direction, speed):
    sea = SeaState((WaveComponent(1.5, 9.0, direction),), ship.draft_m * 1.3 + 4.0)
    a = keel_motion(ship, sea, speed, 0.0, [0.0, ship.lpp_m], [0.0, 0.0], exposure)
    b = keel_motion(ship, sea, speed, 0.0, [0.0, ship.lpp_m], [0.0, 0.0], exposure * factor)
    assert np.all(b.mpm_m >= a.mpm_m * (1 - 1e-12))


def test_wave_slope_roll_excitation_follows_the_effective_slope_in_long_waves():
    """roll_excitation="wave_slope": in long beam waves roll -> r k (IMO's effective wave slope
    r = 0.73 + 0.6 OG/T, here KG = 14 m, OG = 2 m: r = 0.83), phase +90 deg; JMO's -> 0."""
    ship = MotionShip(200.0, 32.0, 12.0, 0.7, 2.0, roll_excitation="wave_slope", kg_m=14.0)
    assert ship.effective_wave_slope == pytest.approx(0.73 + 0.6 * 2.0 / 12.0)
    w = np.array([0.002, 0.004])                 # damping lag 2 zeta omega/omega_4 < 0.005
    k = wavenumber(w, None)
    r = closed_form_raos(ship, w, math.pi / 2, 0.0, None)
    np.testing.assert_allclose(r.roll / (1j * k), ship.effective_wave_slope, rtol=5e-3)
    jmo = closed_form_raos(SHIP, w, math.pi / 2, 0.0, None)
    assert np.all(np.abs(jmo.roll) < 1e-6 * k)
    with pytest.raises(InputError) as info:
        MotionShip(200.0, 32.0, 12.0, 0.7, 2.0, roll_excitation="ikeda")
    assert info.value.field == "ship.roll_excitation"


def test_rao_table_of_the_closed_form_reproduces_it_on_both_sides():
    """A table of the closed form on 0-180 deg (mirrored to port: roll reversed) against the
    closed form itself, waves from starboard and from port: the table's bilinear
    interpolation (0.01 rad/s, 5 deg) within 0.5 % (measured <= 0.1 %)."""
    w = np.arange(0.05, 3.0, 0.01)
    b = np.arange(0.0, 180.1, 5.0)
    r = closed_form_raos(SHIP, w[:, None], np.radians(b)[None, :], 3.0, 20.0)
    table = RaoTable(w, b, r.heave, r.pitch, r.roll, SHIP.x_ref_m, speed_m_s=3.0)
    assert table.mirrored
    full = RaoTable(w, np.arange(0.0, 359.0, 5.0),
                    *(closed_form_raos(SHIP, w[:, None], np.radians(np.arange(0.0, 359.0, 5.0))
                                       [None, :], 3.0, 20.0).__dict__[n]
                      for n in ("heave", "pitch", "roll")), SHIP.x_ref_m, speed_m_s=3.0)
    assert not full.mirrored
    for direction in (310.0, 190.0):             # from starboard, from port (heading 250)
        sea = SeaState((WaveComponent(2.0, 9.0, direction),), 20.0)
        ref = keel_motion(SHIP, sea, 3.0, 250.0, POINTS_X, POINTS_Y, 3600.0)
        for t in (table, full):
            out = keel_motion(SHIP, sea, 3.0, 250.0, POINTS_X, POINTS_Y, 3600.0, raos=t)
            np.testing.assert_allclose(out.sigma_m, ref.sigma_m, rtol=5e-3)
            np.testing.assert_allclose(out.tz_s, ref.tz_s, rtol=5e-3)
            assert out.method == "table"
