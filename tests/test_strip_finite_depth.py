"""Heave of sections in finite depth (eigenfunction matching) and the strip theory built on it.

Independent references: Frank's close-fit source method in deep water
(:mod:`solver.strip.sections`, another method and Green function), the radiated-energy
damping (the far field alone), the squeeze-film limit of a small keel clearance
(``a33 -> rho B^3 / (12 (h - d))``, the lubrication limit of the flow under a flat
bottom), and the long-wave limits of heave and pitch.  The comparison with a 3-D panel
code (Capytaine) is in ``tests/test_seakeeping_capytaine.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver.dispersion import wavenumber
from solver.strip import strip_theory_motions, wigley_strip_hull
from solver.strip.finite_depth import (
    finite_depth_section_coefficients,
    rectangle_heave,
    section_table,
)
from solver.strip.sections import section_coefficients
from solver.strip.stf import strip_raos

RHO = 1025.0
G = 9.80665


def _rectangle_contour(half_beam, draft, n=40):
    y = np.concatenate([np.linspace(0.0, half_beam, n // 2 + 1), np.full(n // 2, half_beam)])
    z = np.concatenate([np.full(n // 2 + 1, -draft), np.linspace(-draft, 0.0, n // 2 + 1)[1:]])
    return y, z


@pytest.mark.parametrize("depth_over_draft", [1.05, 1.5, 3.0])
def test_pressure_damping_equals_radiated_energy(depth_over_draft):
    """``b33`` from the pressure on the bottom equals that from the energy of the waves at
    infinity (the two use different parts of the solution)."""
    a, d = np.array([8.7, 4.0, 1.0]), np.array([7.0, 6.0, 2.0])
    h = depth_over_draft * d.max()
    w = np.array([0.2, 0.5, 0.9, 1.4])
    out = rectangle_heave(a, d, h, w, n_modes=20)
    b_pressure = w[None, :] * out["force"].imag
    np.testing.assert_allclose(b_pressure, out["energy"], rtol=1e-8)
    assert np.all(b_pressure > 0.0)


def test_deep_water_limit_matches_franks_close_fit():
    """A rectangle ``B/T = 2`` in ``h = 20 a`` against Frank's deep-water method: a33 within
    1.5 %, b33 within 2 % over ``K a`` 0.2-1.5 (the remaining difference is the depth)."""
    a, d = 1.0, 1.0
    y, z = _rectangle_contour(a, d)
    w = np.sqrt(np.array([0.2, 0.5, 1.0, 1.5]) * G / a)
    frank = section_coefficients(y, z, w, RHO, G)
    out = rectangle_heave([a], [d], 20.0 * a, w, n_modes=80)
    a33 = RHO * out["force"].real[0]
    b33 = RHO * w * out["force"].imag[0]
    np.testing.assert_allclose(a33, frank.added_mass, rtol=0.015)
    np.testing.assert_allclose(b33, frank.damping, rtol=0.02)


def test_modes_converge_in_shallow_water():
    """Series 60 midship rectangle at h/T = 1.5: 10 modes within 0.5 % of 160."""
    w = np.array([0.3, 0.6, 1.0])
    coarse = rectangle_heave([8.7], [6.97], 10.45, w, n_modes=10)["force"]
    fine = rectangle_heave([8.7], [6.97], 10.45, w, n_modes=160)["force"]
    np.testing.assert_allclose(coarse, fine, rtol=5e-3)


def test_small_keel_clearance_gives_the_squeeze_film_added_mass():
    """As the gap ``h - d`` under a flat bottom closes, ``a33 -> rho B^3 / (12 (h - d))``
    (the flow squeezed out from under the keel, the lubrication limit): the excess over it is
    the flow round the bilges and outside, of relative order ``(h - d)/B``, so it halves
    (within 25 %) each time the gap halves, and is under 5 % at ``(h - d)/B = 1/400``."""
    a, d = 10.0, 10.0
    gaps = np.array([0.4, 0.2, 0.1, 0.05])
    excess = []
    for gap in gaps:
        out = rectangle_heave([a], [d], d + gap, np.array([0.05]), n_modes=60)
        excess.append(RHO * out["force"].real[0, 0] / (RHO * (2 * a) ** 3 / (12 * gap)) - 1)
    excess = np.array(excess)
    assert np.all(excess > 0.0) and excess[-1] < 0.05
    np.testing.assert_allclose(excess[:-1] / excess[1:], 2.0, rtol=0.25)


def test_added_mass_grows_as_the_water_shoals():
    """Less water under the keel, more heave added mass (the shallow-water effect)."""
    w = np.array([0.4, 0.8])
    values = [rectangle_heave([8.7], [7.0], 7.0 * r, w)["force"].real[0] for r in
              (3.0, 2.0, 1.5, 1.2, 1.1)]
    assert np.all(np.diff(np.array(values), axis=0) > 0.0)


def test_table_interpolation_matches_exact_frequencies():
    """The strip RAOs from a 48-frequency section table equal those from the sections solved
    at each encounter frequency (:func:`strip_theory_motions`) within 1 %."""
    hull = wigley_strip_hull("I", length_m=100.0, beam_m=10.0, draft_m=6.25)
    depth = 1.5 * 6.25
    scale = math.sqrt(G / 100.0)
    table = section_table(hull.contour_y, hull.contour_z, depth,
                          np.geomspace(0.05, 14.0, 48) * scale)
    w = np.linspace(1.2, 3.5, 9) * scale
    for speed in (0.0, 5.0):
        for beta in (math.pi, 0.75 * math.pi):
            exact = strip_theory_motions(hull, speed, w, beta, depth_m=depth)
            heave, pitch = strip_raos(hull, table, speed, w, [beta])
            np.testing.assert_allclose(heave[:, 0], exact.heave,
                                       atol=0.01 * np.abs(exact.heave).max())
            np.testing.assert_allclose(pitch[:, 0], exact.pitch,
                                       atol=0.01 * np.abs(exact.pitch).max())


def test_long_head_waves_heave_one_pitch_k():
    """lambda = 8 L in h/T = 1.5: heave -> 1 and pitch -> k (the ship follows the wave)."""
    hull = wigley_strip_hull("I", length_m=100.0, beam_m=10.0, draft_m=6.25)
    depth = 1.5 * 6.25
    k = 2 * math.pi / 800.0
    w = math.sqrt(G * k * math.tanh(k * depth))
    r = strip_theory_motions(hull, 0.0, [w], math.pi, depth_m=depth)
    assert abs(r.heave[0]) == pytest.approx(1.0, abs=0.02)
    assert abs(r.pitch[0]) / wavenumber(w, depth) == pytest.approx(1.0, abs=0.05)


def test_port_and_starboard_waves_give_the_same_heave_and_pitch():
    hull = wigley_strip_hull("I", length_m=100.0, beam_m=10.0, draft_m=6.25)
    table = section_table(hull.contour_y, hull.contour_z, 10.0,
                          np.geomspace(0.02, 4.4, 48))
    w = np.linspace(0.4, 1.5, 7)
    h1, p1 = strip_raos(hull, table, 4.0, w, [2.2, 1.0])
    h2, p2 = strip_raos(hull, table, 4.0, w, [-2.2, -1.0])
    np.testing.assert_allclose(h1, h2, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(p1, p2, rtol=1e-10, atol=1e-12)


def test_following_seas_outrunning_the_waves_are_finite():
    """Negative encounter frequencies (the ship faster than the waves' phase) give finite,
    bounded RAOs rather than a refusal."""
    hull = wigley_strip_hull("I", length_m=100.0, beam_m=10.0, draft_m=6.25)
    table = section_table(hull.contour_y, hull.contour_z, 10.0,
                          np.geomspace(0.02, 4.4, 48))
    heave, pitch = strip_raos(hull, table, 8.0, np.linspace(0.3, 3.0, 30), [0.0, 0.3])
    assert np.isfinite(heave).all() and np.isfinite(pitch).all()
    assert np.abs(heave).max() < 3.0


def test_section_coefficients_keep_the_deep_water_result_type():
    y, z = _rectangle_contour(1.0, 1.0)
    out = finite_depth_section_coefficients(y[None], z[None], [0.5, 1.0], 3.0,
                                            wavenumbers=wavenumber([0.5, 1.0], 3.0))
    assert out.added_mass.shape == (1, 2) and out.froude_krylov.shape == (1, 2)
    # the Froude-Krylov integral tends to -B in long waves
    long = finite_depth_section_coefficients(y[None], z[None], [0.01], 3.0,
                                             wavenumbers=wavenumber([0.01], 3.0))
    assert long.froude_krylov[0, 0].real == pytest.approx(-2.0, rel=1e-3)


def test_deep_water_is_taken_at_ten_drafts_close_to_franks_strip_theory():
    """1,000 m of water: the section table is built at 10 drafts (``strip_section_table``,
    to the 2 % grid), the waves keep their depth.  Against STF with Frank's deep-water
    sections, Wigley 100 m, head seas at rest: heave within 6 % for lambda/L 1-3, pitch
    0-12 % high (the capped depth's smaller added mass in long waves: the safe side)."""
    from solver.seakeeping.strip_theory import strip_section_table

    hull = wigley_strip_hull("I", length_m=100.0, beam_m=10.0, draft_m=6.25)
    table = strip_section_table(hull, 1000.0)
    assert table.depth_m == pytest.approx(62.5, rel=0.01)   # on the 2 % depth grid
    k = 2 * np.pi / (np.array([1.0, 1.25, 1.5, 2.0, 3.0]) * 100.0)
    w = np.sqrt(G * k)
    deep = strip_theory_motions(hull, 0.0, w, math.pi)
    heave, pitch = strip_raos(hull, table, 0.0, w, [math.pi], depth_m=1000.0)
    np.testing.assert_allclose(np.abs(heave[:, 0]) / np.abs(deep.heave), 1.0, atol=0.06)
    ratio = np.abs(pitch[:, 0]) / np.abs(deep.pitch)
    assert np.all((ratio > 0.99) & (ratio < 1.12)), ratio
