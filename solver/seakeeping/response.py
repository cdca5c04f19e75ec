"""The wave-induced vertical motion of keel points in irregular seas: the UKC wave allowance.

Keel points and signs
---------------------
A keel point ``(x, y)`` (``x`` m forward of the AP, ``y`` m to port, at the keel) moves *up*
by ``z = eta3 - (x - x_ref) eta5 + y eta4`` per unit wave amplitude (heave up, pitch bow down,
roll port up; :mod:`solver.seakeeping.closed_form`), all three with their phases.  The UKC
check counts sinkage positive *down* and trim positive bow down; the allowance returned is the
downward excursion ``-z``, whose statistics are those of ``z`` (a zero-mean Gaussian process).

Spectra and the encounter frequency
-----------------------------------
Each sea-state component (:class:`WaveComponent`: JONSWAP or Pierson-Moskowitz, TMA in finite
depth; optionally short-crested with the ``cos^2s`` spreading of Longuet-Higgins, Cartwright &
Smith 1963, ``D(theta) ~ cos^{2s}(theta/2)``) is discretised on its own frequency grid
(geometric, ``0.3-8 omega_p``) and direction grid; the components are independent, so their
response variances add.  The moments are integrated **over the wave frequency** ``omega``::

    m_n = sum over components and directions of int |z(omega, beta)|^2 |omega_e(omega)|^n
          S(omega) D(beta) d omega,          omega_e = omega - k(omega) U cos(beta)

which equals ``int omega_e^n S_e(omega_e) d omega_e`` of the response spectrum in the
encounter-frequency domain, ``S_e(omega_e) = sum_branches |z|^2 S(omega_j) / |d omega_e /
d omega|_j``, by the change of variables on each branch where ``omega -> |omega_e|`` is
monotone.  In following seas that map folds (``d omega_e / d omega = 1 - U cos(beta) / c_g``
vanishes at ``c_g = U cos(beta)``, and ``omega_e`` changes sign where the ship outruns the
waves), so ``S_e`` has integrable singularities and several wave frequencies meet at one
``omega_e``; integrating over ``omega`` never divides by the Jacobian and needs no branch
bookkeeping.  :func:`encounter_spectrum` builds ``S_e`` itself (for plots and checks) by
summing the branches.

Statistics
----------
``sigma = sqrt(m0)``, mean zero up-crossing period ``Tz = 2 pi sqrt(m0 / m2)`` (Rice 1944),
``N = exposure / Tz`` cycles; with Rayleigh-distributed amplitudes (Longuet-Higgins 1952)
the most probable largest of ``N`` is ``sqrt(2 m0 ln N)`` (taken ``>= sigma``, i.e. ``ln N >=
1/2``, for very short exposures) and the probability that some downward excursion exceeds a
clearance ``c`` within the exposure is ``1 - exp(-N exp(-c^2 / (2 m0)))`` (Poisson
up-crossings of the level ``c``).  Significant amplitudes of heave, pitch and roll are
``2 sqrt(m0)`` (the mean of the highest third of the amplitudes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from solver.dispersion import wavenumber
from solver.errors import InputError, PhysicsError
from solver.seakeeping import spectra
from solver.seakeeping.closed_form import (
    SOURCE as CLOSED_FORM_SOURCE,
)
from solver.seakeeping.closed_form import (
    MotionShip,
    closed_form_raos,
    validity_warnings,
)
from solver.seakeeping.raos import heading_to_beta_deg
from solver.validation import finite_number, finite_vector, non_negative, positive


# ====================================================================== sea state
@dataclass(frozen=True)
class WaveComponent:
    """One component of a sea state (a swell or a wind sea).

    Parameters
    ----------
    significant_height_m : float
        ``Hs``, m (>= 0): the local height, or the deep-water one (``SeaState.hs_is_local``).
    peak_period_s : float
        ``Tp``, s.
    direction_deg : float
        Where the waves come from, true, deg (like the ship's heading: equal is head seas).
    spectrum : {"jonswap", "pierson_moskowitz"}
    gamma : float
        JONSWAP peak enhancement (ignored for Pierson-Moskowitz).
    spreading_s : float, optional
        ``s`` of the ``cos^2s(theta/2)`` spreading (short-crested); None: long-crested.
    """

    significant_height_m: float
    peak_period_s: float
    direction_deg: float
    spectrum: str = "jonswap"
    gamma: float = 3.3
    spreading_s: float | None = None


@dataclass(frozen=True)
class SeaState:
    """Independent wave components in water of one depth.

    Parameters
    ----------
    components : tuple of WaveComponent
        One or more (e.g. swell and wind sea, each with its own direction).
    depth_m : float or None
        Water depth, m (None: deep water, no TMA depth factor).
    hs_is_local : bool
        True (default): each ``Hs`` is the local height at this depth (the TMA spectrum is
        rescaled to it); False: deep-water heights, reduced by the depth factor.

    Raises
    ------
    InputError, PhysicsError
        With the API's field names: ``waves.significant_height_m`` etc. for one component,
        ``waves.components[i].significant_height_m`` for several (see
        :func:`solver.seakeeping.spectra.check_component`).
    """

    components: tuple[WaveComponent, ...]
    depth_m: float | None = None
    hs_is_local: bool = True

    def __post_init__(self):
        comps = self.components
        if isinstance(comps, WaveComponent):
            comps = (comps,)
        comps = tuple(comps)
        if not comps or not all(isinstance(c, WaveComponent) for c in comps):
            raise InputError("waves.components", "must be one or more wave components")
        object.__setattr__(self, "components", comps)
        depth = self.depth_m
        if depth is not None:
            depth = positive(depth, "water.depth_m")
            object.__setattr__(self, "depth_m", depth)
        for i, c in enumerate(comps):
            prefix = "waves" if len(comps) == 1 else f"waves.components[{i}]"
            spectra.check_component(c.significant_height_m, c.peak_period_s, c.direction_deg,
                                    c.spectrum, c.gamma, depth, prefix)
            if c.spreading_s is not None:
                s = finite_number(c.spreading_s, f"{prefix}.spreading_s")
                if s <= 0.0:
                    raise InputError(f"{prefix}.spreading_s", f"must be positive (got {s:g})")

    def spectrum(self, index: int, omega, *, wavenumber_rad_m=None) -> np.ndarray:
        """Point spectrum of component ``index`` at ``omega`` (TMA in finite depth), m^2 s
        (``wavenumber_rad_m``: ``k(omega)`` when the caller has it)."""
        c = self.components[index]
        gamma = c.gamma if c.spectrum == "jonswap" else 1.0
        if self.depth_m is None:
            return spectra.jonswap(omega, c.significant_height_m, c.peak_period_s, gamma)
        return spectra.tma(omega, c.significant_height_m, c.peak_period_s, self.depth_m, gamma,
                           self.hs_is_local, wavenumber_rad_m=wavenumber_rad_m)


# ====================================================================== options and result
@dataclass(frozen=True)
class MotionOptions:
    """Discretisation of :func:`keel_motion`.

    Parameters
    ----------
    n_frequencies : int
        Wave frequencies per component (geometric grid over ``0.3-8 omega_p``; 120 keep the
        moments within 1e-4 of a 1600-point grid for JONSWAP seas).
    n_directions : int
        Directions of a short-crested component (uniform over the circle; those with less
        than 1e-3 of the peak weight dropped and the rest renormalised, so ``m0`` is kept).
    """

    n_frequencies: int = 120
    n_directions: int = 24

    def __post_init__(self):
        if int(self.n_frequencies) < 20:
            raise InputError("options.n_frequencies", "must be at least 20")
        if int(self.n_directions) < 4:
            raise InputError("options.n_directions", "must be at least 4")


@dataclass(frozen=True, eq=False)
class KeelMotion:
    """Wave-induced vertical motion of keel points over an exposure.

    Attributes
    ----------
    points_x_m, points_y_m : ndarray, shape (p,)
        The keel points (m forward of the AP, m to port).
    sigma_m : ndarray, shape (p,)
        Standard deviation of the vertical motion, m.
    m0_m2, m2_m2_s2 : ndarray, shape (p,)
        Spectral moments of the motion in the encounter-frequency domain.
    tz_s : ndarray, shape (p,)
        Mean zero up-crossing period ``2 pi sqrt(m0/m2)``, s.
    n_cycles : ndarray, shape (p,)
        ``exposure / Tz``.
    mpm_m : ndarray, shape (p,)
        Most probable largest downward excursion in the exposure, m (>= 0).
    exceedance_probability : ndarray or None, shape (p,)
        Probability that the downward excursion exceeds the given clearance in the exposure.
    heave_significant_m, pitch_significant_rad, roll_significant_rad : float
        Significant amplitudes ``2 sqrt(m0)`` at the reference point.
    x_ref_m : float
        Reference point of the motions, m from the AP.
    exposure_s : float
    method : str
        ``"closed_form"`` or ``"table"``.
    source : str
    warnings : tuple of str
    """

    points_x_m: np.ndarray
    points_y_m: np.ndarray
    sigma_m: np.ndarray
    m0_m2: np.ndarray
    m2_m2_s2: np.ndarray
    tz_s: np.ndarray
    n_cycles: np.ndarray
    mpm_m: np.ndarray
    exceedance_probability: np.ndarray | None
    heave_significant_m: float
    pitch_significant_rad: float
    roll_significant_rad: float
    x_ref_m: float
    exposure_s: float
    method: str
    source: str
    warnings: tuple[str, ...] = field(default_factory=tuple)


# ====================================================================== statistics
def most_probable_maximum(m0, n_cycles) -> np.ndarray:
    """``sqrt(2 m0 ln N)`` (Longuet-Higgins 1952), with ``ln N >= 1/2`` (the Rayleigh mode
    ``sqrt(m0)`` for a single cycle or fewer), m."""
    m0 = np.asarray(m0, dtype=float)
    log_n = np.maximum(np.log(np.maximum(np.asarray(n_cycles, dtype=float), 1e-300)), 0.5)
    return np.sqrt(2.0 * m0 * log_n)


def exceedance_probability(m0, n_cycles, clearance_m) -> np.ndarray:
    """``1 - exp(-N exp(-c^2 / (2 m0)))``: probability that a Gaussian process of variance
    ``m0`` with ``N`` up-crossings of zero exceeds ``c`` at least once (Poisson crossings)."""
    m0 = np.asarray(m0, dtype=float)
    c = np.asarray(clearance_m, dtype=float)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        rate = np.where(m0 > 0.0, np.exp(-(c * c) / (2.0 * np.where(m0 > 0.0, m0, 1.0))), 0.0)
    rate = np.where(c <= 0.0, 1.0, rate)
    return -np.expm1(-np.asarray(n_cycles, dtype=float) * rate)


def encounter_spectrum(omega, response, omega_e, omega_e_grid) -> np.ndarray:
    """Response spectrum in the encounter-frequency domain, ``S_e(omega_e)``, m^2 s.

    ``S_e(W) = sum_j R(omega_j) / |d|omega_e|/d omega|(omega_j)`` over every wave frequency
    ``omega_j`` met at ``|omega_e| = W`` (module notes).  Computed without dividing by the
    Jacobian: the grid ``omega`` is cut where ``|omega_e(omega)|`` turns (the fold, and the
    sign change of ``omega_e``); on each monotone piece the cumulative ``int R d omega`` is a
    function of ``|omega_e|``; the pieces' cumulatives are summed on ``omega_e_grid`` and
    differentiated there.  So ``S_e`` is the average over each cell of the output grid, finite
    at the fold's integrable singularity, and its moments are those of ``R`` over ``omega``
    to the resolution of the grids.

    Parameters
    ----------
    omega : array_like, shape (n,)
        Increasing wave frequencies, rad/s.
    response : array_like, shape (n,)
        Response spectrum over the wave frequency, ``|z|^2 S(omega)``.
    omega_e : array_like, shape (n,)
        Encounter frequency at ``omega`` (signed).
    omega_e_grid : array_like
        Increasing encounter frequencies (>= 0) where ``S_e`` is wanted, rad/s.
    """
    w = np.asarray(omega, dtype=float)
    r = np.asarray(response, dtype=float)
    f = np.abs(np.asarray(omega_e, dtype=float))
    grid = np.asarray(omega_e_grid, dtype=float)
    df = np.diff(f)
    turns = np.flatnonzero(np.sign(df[1:]) != np.sign(df[:-1])) + 1
    edges = np.concatenate([[0], turns, [w.size - 1]])
    cumulative = np.zeros_like(grid)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        fs, ws, rs = f[a:b + 1], w[a:b + 1], r[a:b + 1]
        piece = np.concatenate([[0.0], np.cumsum(0.5 * (rs[1:] + rs[:-1]) * np.diff(ws))])
        if fs[-1] < fs[0]:                       # |omega_e| falling along this piece
            fs, piece = fs[::-1], piece[-1] - piece[::-1]
        cumulative += np.interp(grid, fs, piece, left=0.0, right=piece[-1])
    return np.gradient(cumulative, grid)


# ====================================================================== discretisation
def _component_grid(sea: SeaState, index: int, n: int):
    """Frequencies, wavenumbers and ``S(omega) d omega`` (trapezoidal) of a component."""
    c = sea.components[index]
    wp = 2.0 * math.pi / c.peak_period_s
    w = wp * np.geomspace(0.3, 8.0, n)
    k = wavenumber(w, sea.depth_m)
    weights = np.empty_like(w)
    dw = np.diff(w)
    weights[0], weights[-1] = dw[0] / 2.0, dw[-1] / 2.0
    weights[1:-1] = (dw[:-1] + dw[1:]) / 2.0
    return w, k, weights * sea.spectrum(index, w, wavenumber_rad_m=k)


def _spreading(s: float | None, n: int):
    """Direction offsets (rad) and discrete weights (sum 1) of ``cos^2s(theta/2)``."""
    if s is None:
        return np.zeros(1), np.ones(1)
    theta = np.linspace(-math.pi, math.pi, n, endpoint=False) + math.pi / n
    weights = np.cos(theta / 2.0) ** (2.0 * s)
    keep = weights > 1e-3 * weights.max()        # directions carrying ~no energy dropped
    return theta[keep], weights[keep] / weights[keep].sum()


def _check_points(points_x_m, points_y_m):
    x = finite_vector(points_x_m, "points_x_m")
    y = finite_vector(points_y_m, "points_y_m")
    if x.size == 0 or x.size != y.size:
        raise InputError("points_y_m", f"must give one y per x (got {x.size} x and {y.size} y)")
    return x, y


# ====================================================================== entry point
def keel_motion(ship: MotionShip, sea: SeaState, speed_m_s: float, heading_deg: float,
                points_x_m, points_y_m, exposure_s: float, *, raos=None,
                clearance_m=None, options: MotionOptions | None = None) -> KeelMotion:
    """Wave-induced vertical motion of keel points: sigma, Tz, MPM, exceedance probability.

    Parameters
    ----------
    ship : MotionShip
        Particulars (the closed-form RAOs, the natural periods for the warnings).
    sea : SeaState
    speed_m_s : float
        Speed through the water, m/s (>= 0).
    heading_deg : float
        Ship's heading, true, deg.
    points_x_m, points_y_m : array_like, shape (p,)
        Keel points: m forward of the AP, m to port.
    exposure_s : float
        Duration the ship is exposed to the sea state, s (> 0).
    raos : RaoTable or StripTheoryRaos, optional
        Tabulated RAOs (e.g. of a 3-D panel run) or strip theory in finite depth
        (:mod:`solver.seakeeping.strip_theory`) used instead of the closed form.
    clearance_m : float or array_like, optional
        Clearance under each point (m): gives :attr:`KeelMotion.exceedance_probability`.
    options : MotionOptions, optional

    Returns
    -------
    KeelMotion
    """
    if not isinstance(ship, MotionShip):
        raise InputError("ship", "must be a MotionShip")
    if not isinstance(sea, SeaState):
        raise InputError("waves", "must be a SeaState")
    if raos is not None and not callable(getattr(raos, "at", None)):
        raise InputError("raos", "must be a RaoTable or StripTheoryRaos")
    options = options or MotionOptions()
    U = non_negative(speed_m_s, "speed_m_s")
    heading = finite_number(heading_deg, "ship.heading_deg")
    exposure = positive(exposure_s, "exposure_s")
    px, py = _check_points(points_x_m, points_y_m)
    clearance = None
    if clearance_m is not None:
        clearance = np.broadcast_to(finite_vector(clearance_m, "clearance_m"), px.shape)
    if sea.depth_m is not None and sea.depth_m <= ship.draft_m:
        raise PhysicsError("water.depth_m", f"the ship's draft ({ship.draft_m:g} m) is not "
                           f"less than the water depth ({sea.depth_m:g} m)")

    # ---- each component on its own (frequency x direction) grid, evaluated 2-D (the
    # frequency-only factors once per frequency), then flattened into one list
    parts = []
    peak = []
    for i, c in enumerate(sea.components):
        w, k, sw = _component_grid(sea, i, int(options.n_frequencies))
        theta, dw = _spreading(c.spreading_s, int(options.n_directions))
        beta0 = math.radians(heading_to_beta_deg(heading, c.direction_deg))
        beta = (beta0 + theta)[None, :]
        we = w[:, None] - k[:, None] * U * np.cos(beta)
        if raos is None:
            r = closed_form_raos(ship, w[:, None], beta, U, sea.depth_m,
                                 wavenumber_rad_m=k[:, None])
        else:
            r = raos.at(w[:, None], beta, we)
        parts.append((np.broadcast_to(w[:, None], we.shape).ravel(), we.ravel(),
                      np.outer(sw, dw).ravel(), r.heave.ravel(), r.pitch.ravel(),
                      r.roll.ravel()))
        peak.append((2.0 * math.pi / c.peak_period_s, float(k[np.argmin(np.abs(
            w - 2.0 * math.pi / c.peak_period_s))]), beta0, c))
    omega, omega_e, weight, heave, pitch, roll = (np.concatenate(a) for a in zip(*parts,
                                                                                 strict=True))
    x_ref = ship.x_ref_m if raos is None else raos.x_ref_m
    warnings = []
    if raos is None:
        method, source = "closed_form", CLOSED_FORM_SOURCE
        warnings += validity_warnings(ship, U, sea.depth_m)
    else:
        method, source = getattr(raos, "method", "table"), raos.source
        if callable(getattr(raos, "validity_warnings", None)):
            warnings += raos.validity_warnings(U)
        if abs(raos.speed_m_s - U) > 0.05 * max(U, 1.0):
            warnings.append(f"RAO table computed at {raos.speed_m_s:.3g} m/s, used at "
                            f"{U:.3g} m/s")
        lo, hi = raos.covers()
        outside = weight[(omega < lo) | (omega > hi)].sum() / max(weight.sum(), 1e-300)
        if outside > 0.01:
            warnings.append(f"{100 * outside:.1f} % of the wave energy lies outside the RAO "
                            f"table's frequencies ({lo:.3g}-{hi:.3g} rad/s)")

    # ---- keel points: z = eta3 - (x - x_ref) eta5 + y eta4 = v . (eta3, eta5, eta4).  The
    # moments of every point follow from the 3 x 3 cross moments of the motions,
    # m_n(p) = v_p^T Re(M_n) v_p with M_n = sum w |omega_e|^n a a^H (v real), so the cost
    # does not grow with the number of points.
    motions = np.stack([heave, pitch, roll])
    weighted = motions * weight
    cross0 = (weighted @ motions.conj().T).real
    cross2 = ((weighted * (omega_e * omega_e)) @ motions.conj().T).real
    v = np.stack([np.ones_like(px), -(px - x_ref), py])          # (3, p)
    m0 = np.maximum(np.einsum("ip,ij,jp->p", v, cross0, v), 0.0)
    m2 = np.maximum(np.einsum("ip,ij,jp->p", v, cross2, v), 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        tz = np.where(m2 > 0.0, 2.0 * math.pi * np.sqrt(m0 / m2), np.inf)
    n_cycles = np.where(np.isfinite(tz), exposure / tz, 0.0)
    mpm = most_probable_maximum(m0, n_cycles)
    prob = None if clearance is None else exceedance_probability(m0, n_cycles, clearance)

    def significant(i):
        return float(2.0 * math.sqrt(max(cross0[i, i], 0.0)))

    warnings += _resonance_warnings(ship, peak, U)
    if np.any((n_cycles > 0.0) & (n_cycles < 10.0)):
        warnings.append(f"the exposure ({exposure:g} s) holds fewer than 10 motion cycles: "
                        "the most probable maximum is uncertain")
    return KeelMotion(
        points_x_m=px, points_y_m=py, sigma_m=np.sqrt(m0), m0_m2=m0, m2_m2_s2=m2, tz_s=tz,
        n_cycles=n_cycles, mpm_m=mpm, exceedance_probability=prob,
        heave_significant_m=significant(0), pitch_significant_rad=significant(1),
        roll_significant_rad=significant(2), x_ref_m=float(x_ref),
        exposure_s=exposure, method=method, source=source, warnings=tuple(warnings))


def _resonance_warnings(ship: MotionShip, peaks, U: float) -> list[str]:
    """Encounter period at a component's spectral peak near a natural period."""
    out = []
    for wp, kp, beta0, c in peaks:
        wep = abs(wp - kp * U * math.cos(beta0))
        if wep <= 0.0:
            continue
        te = 2.0 * math.pi / wep
        checks = [("heave", ship.heave_natural_frequency, True),
                  ("pitch", ship.pitch_natural_frequency, abs(math.cos(beta0)) > 0.25
                   or c.spreading_s is not None),
                  ("roll", ship.roll_natural_frequency, abs(math.sin(beta0)) > 0.25
                   or c.spreading_s is not None)]
        for name, wn, relevant in checks:
            if relevant and abs(wep / wn - 1.0) < 0.2:
                out.append(f"the encounter period at the spectral peak ({te:.3g} s, waves "
                           f"from {c.direction_deg:g} deg) is within 20 % of the natural "
                           f"{name} period ({2.0 * math.pi / wn:.3g} s): resonant {name}, "
                           "sensitive to the damping")
    return out

