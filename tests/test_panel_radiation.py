"""The Doppler-shifted radiation condition (Yuan, Incecik & Day 2014 s. 2.3): eq 10-24 checks."""

import math

import numpy as np
import pytest

from solver.panel.radiation import (
    axis_wavelengths,
    critical_angle,
    finite_depth_wavenumber,
    ring_wave,
)

G = 9.80665


def test_zero_speed_reduces_to_the_finite_depth_dispersion_relation():
    omega, depth = 0.8, 20.0
    wave = ring_wave(np.linspace(0, np.pi, 7), 0.0, omega, depth)
    k = wave.wavenumber[0]
    assert G * k * math.tanh(k * depth) == pytest.approx(omega ** 2, rel=1e-12)
    assert np.all(wave.rotation == 0.0) and np.all(wave.reached)
    # and the small-speed limit approaches it continuously (eq 25 -> eq 27)
    slow = ring_wave(np.linspace(0, np.pi, 7), 1e-4, omega, depth)
    np.testing.assert_allclose(slow.wavenumber, k, rtol=1e-3)
    assert np.max(np.abs(slow.rotation)) < 1e-3


@pytest.mark.parametrize("tau", [0.1, 0.2, 0.24, 0.3, 0.6])
def test_on_axis_wavelengths_are_eq_18_to_21(tau):
    speed = 5.0
    omega = tau * G / speed
    gammas = axis_wavelengths(tau)
    astern = ring_wave([np.pi], speed, omega)
    gamma3 = 2 * np.pi / (astern.wavenumber[0] * speed ** 2 / G)
    assert gamma3 == pytest.approx(gammas["gamma3"], rel=1e-9)
    ahead = ring_wave([0.0], speed, omega)
    if tau < 0.25:
        gamma1 = 2 * np.pi / (ahead.wavenumber[0] * speed ** 2 / G)
        assert gamma1 == pytest.approx(gammas["gamma1"], rel=1e-9)
        assert gammas["gamma1"] > gammas["gamma2"]  # the ring wave is the longer one
    else:
        assert not ahead.reached[0]  # no wave travels ahead for tau > 1/4


def test_eq_17_roots_solve_eq_16():
    for tau in (0.05, 0.2):
        for alpha in (0.0, np.pi):
            c = math.cos(alpha)
            for sign in (1, -1):
                kappa = (1 - 2 * tau * c + sign * math.sqrt(1 - 4 * tau * c)) / (2 * c * c)
                assert c * c * kappa ** 2 + (2 * tau * c - 1) * kappa + tau ** 2 == \
                    pytest.approx(0.0, abs=1e-12)


def test_tau_0_2_waves_reach_everywhere_and_are_shorter_upstream():
    # Yuan, Incecik & Day 2014 fig 6: at tau = 0.2 every point is reached; k_s larger upstream;
    # theta largest abeam and zero on the track.
    speed = 3.0
    omega = 0.2 * G / speed
    alpha = np.linspace(0.0, np.pi, 181)
    wave = ring_wave(alpha, speed, omega)
    assert np.all(wave.reached)
    assert np.all(np.diff(wave.wavenumber) < 0)  # decreasing from ahead to astern
    assert abs(wave.rotation[0]) < 1e-9 and abs(wave.rotation[-1]) < 1e-9
    assert 30 < np.argmax(np.abs(wave.rotation)) < 150


def test_tau_above_quarter_has_a_quiescent_sector_ahead_that_widens_with_tau():
    # Yuan, Incecik & Day 2014 fig 7 and s. 2.3: for tau > 1/4 no scattered wave reaches the sector
    # ahead of the critical point (eq 10-13 have no root there), and "the quiescent region expands
    # as tau increases".
    speed = 4.0
    alpha = np.linspace(0.0, np.pi, 3601)
    boundaries = []
    for tau in (0.3, 0.4, 0.6, 1.0):
        wave = ring_wave(alpha, speed, tau * G / speed)
        assert not wave.reached[0] and wave.reached[-1]
        first = int(np.argmax(wave.reached))
        assert np.all(wave.reached[first:])  # one quiescent sector, then reached astern
        assert np.all(wave.wavenumber[:first] == 0.0)
        boundaries.append(alpha[first])
    assert np.all(np.diff(boundaries) > 0)
    # eq 24's critical rotation angle grows with tau too, and is undefined below 1/4
    assert critical_angle(0.2) is None
    assert critical_angle(0.25) == pytest.approx(0.0)
    assert critical_angle(1.0) > critical_angle(0.4) > 0.0
    assert math.cos(critical_angle(0.6)) == pytest.approx(1 / 2.4)


def test_finite_depth_wavenumber_newton():
    for depth in (2.0, 20.0, 500.0):
        k = finite_depth_wavenumber(0.7, depth)
        assert G * k * math.tanh(k * depth) == pytest.approx(0.49, rel=1e-13)


@pytest.mark.parametrize(("tau", "edge"), [(0.3, 1.103), (0.4, 1.624), (0.6, 2.035),
                                           (1.0, 2.356)])
def test_paper_point_d_is_a_root_of_the_shorter_branch(tau, edge):
    """Eq 22-24: at alpha = 2 theta_c the system holds with kappa = 1/(4 cos^2 theta_c), the
    shorter branch; the ring wave (smallest root) reaches a little further ahead (edge)."""
    theta_c = critical_angle(tau)
    s = 1.0 / (2.0 * math.cos(theta_c))
    alpha_d = 2.0 * theta_c
    assert math.sin(theta_c) == pytest.approx(s * math.sin(alpha_d))            # eq 10
    assert tau + s * s * math.cos(alpha_d - theta_c) - s == pytest.approx(0.0, abs=1e-12)
    speed, g = 1.0, 9.80665
    alpha = np.linspace(0.0, math.pi, 4001)
    ring = ring_wave(alpha, speed, tau * g / speed)
    found = alpha[np.argmax(ring.reached)]
    assert found == pytest.approx(edge, abs=2e-3) and found < alpha_d
    at_d = ring_wave([alpha_d], speed, tau * g / speed)
    assert at_d.reached[0] and at_d.wavenumber[0] * speed ** 2 / g < s * s
