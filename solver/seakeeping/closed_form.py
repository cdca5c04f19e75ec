"""Heave, pitch and roll RAOs of any ship from its particulars, in finite depth.

The closed-form expressions of Jensen, Mansour & Olsen (2004, "Estimation of ship motions
using closed-form expressions", Ocean Engineering 31, 61-85; "JMO") with the finite-depth
incident wave.  Equation numbers below are JMO's as cited by public implementations (the
paper's text itself was not available here; the number given to each individual equation is
our reading of those citations, to be checked against the paper): sec. 2 (eqs 2.5-2.13) for
heave and pitch, sec. 3 for roll.

Axes, signs and phases
----------------------
``x`` forward from the AP, ``y`` to port, ``z`` up; the ship advances at ``U`` along ``+x``.
The incident wave ``zeta = zeta_a Re[exp(i (k (x' cos beta + y sin beta) - omega t))]``
travels in direction ``beta`` (``pi`` head seas, ``0`` following, ``pi/2`` beam seas from
starboard, as :mod:`solver.panel.coefficients`), ``x' = x - x_ref``, and is met at the
encounter frequency ``omega_e = omega - k U cos(beta)`` (time factor ``exp(-i omega_e t)``).
Heave ``eta3`` up, pitch ``eta5`` bow down (about ``+y``), roll ``eta4`` port side up (about
``+x``), all about the reference point ``x_ref = L/2`` (the centre of JMO's box), per unit
wave amplitude, phases to the wave crest at the reference point.  A point ``(x, y)`` of the
hull moves up by ``eta3 - (x - x_ref) eta5 + y eta4``.

Heave and pitch (JMO sec. 2)
----------------------------
A homogeneously loaded box of length ``L``, draft ``T`` and breadth ``B = C_b B_0`` (JMO's
breadth correction, so the box displaces the ship's volume), sectional added mass equal to
the sectional mass ``rho B T``, sectional damping from the two-dimensional wave amplitude
ratio ``A = 2 sin(omega_e^2 B / 2g) exp(-omega_e^2 T / g)`` (eq 2.5), ``b = rho g^2 A^2 /
omega_e^3``; uncoupled heave and pitch.  Per unit wave amplitude, with ``s = k L cos(beta)
/ 2`` and ``b^ = g A^2 / (B |omega_e|^3)`` (s)::

    eta3 = F^ sin(s)/s / D3,                       D3 = 1 - 2 T omega_e^2 / g - i omega_e b^
    eta5 = -i (6/L) (sin s - s cos s)/s^2 F^ / D5,  D5 = 1 - (1 + 12 r55^2/L^2) T omega_e^2/g
                                                          - i omega_e b^
    F^   = kappa_p - (omega^2 T / g) kappa_v - i omega b^ kappa_v

In deep water ``kappa_p = kappa_v = exp(-kT)``, ``|F^| = kappa f`` with JMO's ``f = sqrt((1 -
kT)^2 + (A^2 / (k B alpha^3))^2)`` (eq 2.8), ``|eta3| = eta F`` and ``|eta5| = eta G`` with
JMO's ``eta = [(1 - 2 k T alpha^2)^2 + (A^2 / (k B alpha^2))^2]^-1/2`` (eq 2.12), ``F`` and
``G`` (eqs 2.9, 2.13), ``alpha = omega_e / omega``; ``r55 = L / sqrt(12)`` (the box's own
radius, the default) gives JMO's pitch exactly.  A given pitch radius of gyration ``r55`` (of
the ship's mass) replaces the box's in the pitch inertia (the added inertia stays the box's).

**Depth correction** (ours): ``k`` solves ``omega^2 = g k tanh(kh)`` (finite depth) in
``s``, ``omega_e`` and the decay factors; the Smith correction ``kappa = exp(-k T)`` (eq 2.10,
where JMO print ``k_e``; we use ``k``, which keeps the keel pressure right in beam seas) is
replaced by the finite-depth decay of the incident pressure, ``kappa_p = cosh k(h - T) /
cosh kh``, for the Froude-Krylov term and of the vertical fluid velocity and acceleration,
``kappa_v = sinh k(h - T) / sinh kh``, for the diffraction (added-mass and damping) terms, whose
frequency factor ``kT`` becomes ``omega^2 T / g``.  The added mass and damping stay JMO's
deep-water ones: the closed form does not see the growth of the heave added mass as the keel
nears the seabed (see ``docs/seakeeping.md`` for how far that takes it from 3-D results).

Roll (JMO sec. 3)
-----------------
One prismatic section of breadth ``B_1 = C_WP B_0`` and area ``C_b B_0 T`` over the length
(JMO's two-section model with their split parameter equal to ``C_WP``); the sectional roll
radiation damping of JMO's fit (sec. 3, valid for ``1 <= B_1/T <= 6``)::

    b44 = rho A_1 B_1^2 sqrt(2g / B_1) a exp(b w^-1.3) w^d,   w = |omega_e| sqrt(B_1 / 2g)

``a, b, d`` linear in ``B_1/T`` (two ranges); the excitation from the Haskind relation
``M = sin(beta) sqrt(rho g^2 b44 / |omega_e|) L sin(s)/s``, given the phase of the wave slope
(``i``, so that the port side rises under a crest approaching from starboard); the equation
``[C44 - omega_e^2 I44 - i omega_e B44] eta4 = i M`` with ``C44 = rho g V GM``, ``I44 = rho V
r44^2`` (``r44`` the roll radius of gyration *including* the added inertia: natural frequency
``omega_4 = sqrt(g GM) / r44``) and ``B44 = max(L b44, 2 zeta sqrt(I44 C44))`` (``zeta`` the
total roll damping as a fraction of critical, the ``kappa`` of Yuan, Incecik & Day 2014, eq 42;
JMO add a viscous fraction to the wave damping instead).

JMO's moment vanishes in long waves (the fitted ``b44`` falls off as ``exp(b w^-1.3)``), where a
free-floating ship's roll follows the wave slope: ``roll_excitation="wave_slope"`` replaces it
by the effective wave slope moment of the IMO weather criterion, ``M = r C44 k sin(beta) sin(s)/s
* 3 (sin x - x cos x) / x^3`` with ``x = k B sin(beta) / 2`` (the transverse distribution of
the waterplane moment of a rectangle) and ``r = 0.73 + 0.6 OG / T`` (IMO 2008, IS Code Part A
2.3; ``OG`` the height of G above the waterline, ``0 <= r <= 1``), keeping JMO's damping.

Defaults: ``r44`` from the roll period of the IMO weather criterion ``T_4 = 2 C B / sqrt(GM)``,
``C = 0.373 + 0.023 B/T - 0.043 L/100`` (IMO 2008, IS Code Part A 2.3), i.e. ``r44 = C B
sqrt(g) / pi``; ``C_WP = (1 + 2 C_b) / 3`` (Schneekluth & Bertram 1998); ``zeta = 0.2``
(Yuan, Incecik & Day 2014, sec. 5.1, eq 42: 0.2 matched the experiments of their
supply ship; also the default of Fossen's MSS ``waveresponse345``) -- large for a lightly
damped ship: give the ship's own value where known.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.constants import GRAVITY_M_S2, SEAWATER_DENSITY_KG_M3
from solver.dispersion import wavenumber
from solver.errors import InputError, PhysicsError
from solver.validation import coefficient, finite_number, non_negative, positive

ROLL_EXCITATIONS = ("jmo", "wave_slope")
DEFAULT_ROLL_DAMPING_FRACTION = 0.2
"""Total roll damping as a fraction of critical when none is given (see the module notes)."""

SOURCE = ("Jensen, Mansour & Olsen 2004 closed-form heave, pitch (sec. 2, eqs 2.5-2.13) and "
          "roll (sec. 3), finite-depth incident wave (cosh/sinh decay of pressure and velocity)")


def imo_roll_radius_m(lpp_m: float, beam_m: float, draft_m: float) -> float:
    """Roll radius of gyration with the added inertia from the IMO weather criterion's roll
    period ``T = 2 C B / sqrt(GM)``, ``C = 0.373 + 0.023 B/d - 0.043 L/100`` (IMO 2008, IS
    Code Part A 2.3): ``r44 = C B sqrt(g) / pi``, m."""
    c = 0.373 + 0.023 * beam_m / draft_m - 0.043 * lpp_m / 100.0
    return c * beam_m * math.sqrt(GRAVITY_M_S2) / math.pi


@dataclass(frozen=True)
class MotionShip:
    """Particulars of a ship for the closed-form motions.

    Parameters
    ----------
    lpp_m, beam_m, draft_m : float
        Length between perpendiculars, moulded beam and (mean) draft, m.
    block_coefficient : float
        ``C_b`` in (0, 1].
    gm_m : float
        Transverse metacentric height (corrected for free surfaces), m (> 0).
    roll_radius_m : float, optional
        Roll radius of gyration including the added inertia, m; default from the IMO weather
        criterion's roll period (module notes).
    pitch_radius_m : float, optional
        Pitch radius of gyration of the ship's mass about the reference point, m; default
        ``L / sqrt(12)`` (JMO's homogeneous box).
    roll_damping_fraction : float
        Total roll damping as a fraction of critical, in [0, 1); default 0.2 (module notes).
    waterplane_coefficient : float, optional
        ``C_WP``; default ``(1 + 2 C_b) / 3``.
    roll_excitation : {"jmo", "wave_slope"}
        The roll moment: JMO's Haskind relation (default), or the effective wave slope of the
        IMO weather criterion (module notes).
    kg_m : float, optional
        Height of the centre of gravity above the keel, m, for ``"wave_slope"`` (default: at
        the waterline).
    """

    lpp_m: float
    beam_m: float
    draft_m: float
    block_coefficient: float
    gm_m: float
    roll_radius_m: float | None = None
    pitch_radius_m: float | None = None
    roll_damping_fraction: float = DEFAULT_ROLL_DAMPING_FRACTION
    waterplane_coefficient: float | None = None
    roll_excitation: str = "jmo"
    kg_m: float | None = None

    def __post_init__(self):
        for name in ("lpp_m", "beam_m", "draft_m"):
            object.__setattr__(self, name, positive(getattr(self, name), f"ship.{name}"))
        object.__setattr__(self, "block_coefficient",
                           coefficient(self.block_coefficient, "ship.block_coefficient"))
        gm = finite_number(self.gm_m, "ship.gm_m")
        if gm <= 0.0:
            raise PhysicsError("ship.gm_m", f"must be positive (got {gm:g} m): the ship is not "
                               "stable upright and has no roll natural period")
        object.__setattr__(self, "gm_m", gm)
        for name in ("roll_radius_m", "pitch_radius_m"):
            object.__setattr__(self, name, positive(getattr(self, name), f"ship.{name}",
                                                    optional=True))
        zeta = non_negative(self.roll_damping_fraction, "ship.roll_damping_fraction")
        if zeta >= 1.0:
            raise InputError("ship.roll_damping_fraction",
                             f"must be below 1 (critical damping; got {zeta:g})")
        object.__setattr__(self, "roll_damping_fraction", zeta)
        if self.roll_excitation not in ROLL_EXCITATIONS:
            raise InputError("ship.roll_excitation", f"must be one of "
                             f"{', '.join(ROLL_EXCITATIONS)} (got {self.roll_excitation!r})")
        object.__setattr__(self, "kg_m", positive(self.kg_m, "ship.kg_m", optional=True))
        if self.waterplane_coefficient is not None:
            cw = coefficient(self.waterplane_coefficient, "ship.waterplane_coefficient")
            if cw < self.block_coefficient:
                raise InputError("ship.waterplane_coefficient",
                                 f"must not be below the block coefficient ({cw:g} < "
                                 f"{self.block_coefficient:g})")
            object.__setattr__(self, "waterplane_coefficient", cw)

    @property
    def x_ref_m(self) -> float:
        """Reference point of the closed-form motions (midships of the box), m from the AP."""
        return 0.5 * self.lpp_m

    @property
    def waterplane(self) -> float:
        """``C_WP`` given or ``(1 + 2 C_b) / 3``."""
        if self.waterplane_coefficient is not None:
            return self.waterplane_coefficient
        return (1.0 + 2.0 * self.block_coefficient) / 3.0

    @property
    def roll_radius(self) -> float:
        """Roll radius of gyration with the added inertia, m (given or the IMO default)."""
        if self.roll_radius_m is not None:
            return self.roll_radius_m
        return imo_roll_radius_m(self.lpp_m, self.beam_m, self.draft_m)

    @property
    def pitch_radius(self) -> float:
        """Pitch radius of gyration of the mass, m (given or ``L / sqrt(12)``)."""
        return self.pitch_radius_m if self.pitch_radius_m is not None else (
            self.lpp_m / math.sqrt(12.0))

    @property
    def effective_wave_slope(self) -> float:
        """IMO's ``r = 0.73 + 0.6 OG / T`` (``OG = KG - T``), in [0, 1]."""
        og = 0.0 if self.kg_m is None else self.kg_m - self.draft_m
        return min(max(0.73 + 0.6 * og / self.draft_m, 0.0), 1.0)

    @property
    def roll_natural_frequency(self) -> float:
        """``omega_4 = sqrt(g GM) / r44``, rad/s."""
        return math.sqrt(GRAVITY_M_S2 * self.gm_m) / self.roll_radius

    @property
    def heave_natural_frequency(self) -> float:
        """JMO's ``omega_3 = sqrt(g / 2T)`` (added mass equal to the mass), rad/s."""
        return math.sqrt(GRAVITY_M_S2 / (2.0 * self.draft_m))

    @property
    def pitch_natural_frequency(self) -> float:
        """``sqrt(g / ((1 + 12 r55^2 / L^2) T))``, rad/s."""
        ratio = 12.0 * self.pitch_radius ** 2 / self.lpp_m ** 2
        return math.sqrt(GRAVITY_M_S2 / ((1.0 + ratio) * self.draft_m))


@dataclass(frozen=True, eq=False)
class Raos:
    """Heave, pitch and roll per unit wave amplitude on a grid of frequencies and directions.

    Attributes
    ----------
    omega : ndarray
        Wave frequency (earth frame), rad/s.
    beta : ndarray
        Wave direction relative to the ship (``pi`` head seas, ``pi/2`` from starboard), rad;
        broadcast with ``omega``.
    omega_e : ndarray
        Encounter frequency ``omega - k U cos(beta)``, rad/s (signed: negative where the
        ship outruns following waves, ``U cos(beta)`` above their phase speed).
    heave, pitch, roll : ndarray of complex
        m/m (up), rad/m (bow down), rad/m (port up); phases to the crest at ``x_ref_m``.
    x_ref_m : float
        Reference point, m from the AP.
    """

    omega: np.ndarray
    beta: np.ndarray
    omega_e: np.ndarray
    heave: np.ndarray
    pitch: np.ndarray
    roll: np.ndarray
    x_ref_m: float


def _decay(k, draft, depth):
    """``cosh k(h-T)/cosh kh`` and ``sinh k(h-T)/sinh kh`` (both ``exp(-kT)`` in deep water)."""
    e = np.exp(-k * draft)
    if depth is None or not np.isfinite(depth):
        return e, e
    a = np.exp(-2.0 * k * (depth - draft))
    b = np.exp(-2.0 * k * depth)
    return e * (1.0 + a) / (1.0 + b), e * (1.0 - a) / (1.0 - b)


def _shapes(s):
    """``sin(s)/s`` and ``(sin s - s cos s) / s^2`` (series ``1 - s^2/6``, ``s/3 - s^3/30``
    near 0)."""
    s = np.asarray(s, dtype=float)
    small = np.abs(s) < 1e-3
    safe = np.where(small, 1.0, s)
    sin, cos = np.sin(safe), np.cos(safe)
    sinc = np.where(small, 1.0 - s * s / 6.0, sin / safe)
    moment = np.where(small, s / 3.0 - s * s * s / 30.0, (sin - safe * cos) / (safe * safe))
    return sinc, moment


def roll_damping_coefficients(breadth_over_draft):
    """JMO's (sec. 3) ``a, b, d`` of the sectional roll damping fit at ``B_1/T`` (1-6)."""
    r = np.clip(breadth_over_draft, 1.0, 6.0)
    low = r < 3.0
    a = np.where(low, -3.94 * r + 13.69, 0.256 * r - 0.286)
    b = np.where(low, -2.12 * r - 1.89, -0.11 * r - 2.55)
    d = np.where(low, 1.16 * r - 7.97, 0.033 * r - 1.419)
    return a, b, d


def closed_form_raos(ship: MotionShip, omega, beta_rad, speed_m_s: float,
                     depth_m: float | None, gravity: float = GRAVITY_M_S2, *,
                     wavenumber_rad_m=None) -> Raos:
    """Heave, pitch and roll RAOs of JMO 2004 with the finite-depth incident wave.

    See the module notes for the equations, signs and the depth correction.

    Parameters
    ----------
    ship : MotionShip
    omega : array_like
        Wave frequencies in the earth frame, rad/s (> 0).
    beta_rad : array_like
        Wave directions relative to the ship, rad (broadcast with ``omega``).
    speed_m_s : float
        Forward speed ``U``, m/s (>= 0).
    depth_m : float or None
        Water depth, m (> draft); None for deep water.
    gravity : float
        m/s^2.
    wavenumber_rad_m : array_like, optional
        ``k(omega)`` of the finite-depth dispersion relation when the caller has it already
        (broadcast with ``omega``).

    Returns
    -------
    Raos
    """
    if not isinstance(ship, MotionShip):
        raise InputError("ship", "must be a MotionShip")
    w = np.asarray(omega, dtype=float)          # frequency-only factors on omega's shape,
    beta = np.asarray(beta_rad, dtype=float)    # the rest broadcast with beta's
    U = float(speed_m_s)
    L, T = ship.lpp_m, ship.draft_m
    g = gravity
    k = wavenumber(w, depth_m, g) if wavenumber_rad_m is None else np.asarray(
        wavenumber_rad_m, dtype=float)
    cos_b, sin_b = np.cos(beta), np.sin(beta)
    we = w - k * U * cos_b
    awe = np.maximum(np.abs(we), 1e-9)
    s = 0.5 * k * L * cos_b
    kp, kv = _decay(k, T, depth_m)

    # ---- heave and pitch: JMO sec. 2 with the finite-depth decay
    breadth = ship.block_coefficient * ship.beam_m
    amp = 2.0 * np.sin(awe * awe * breadth / (2.0 * g)) * np.exp(-awe * awe * T / g)
    bhat = g * amp * amp / (breadth * awe ** 3)
    force = kp - (w * w * T / g) * kv - 1j * w * bhat * kv
    d3 = 1.0 - 2.0 * T * we * we / g - 1j * we * bhat
    ratio = 12.0 * ship.pitch_radius ** 2 / (L * L)
    d5 = 1.0 - (1.0 + ratio) * T * we * we / g - 1j * we * bhat
    sinc, moment_shape = _shapes(s)
    heave = force * sinc / d3
    pitch = -1j * (6.0 / L) * moment_shape * force / d5

    # ---- roll: JMO sec. 3, one prismatic section of breadth C_WP B
    rho = SEAWATER_DENSITY_KG_M3
    b1 = ship.waterplane * ship.beam_m
    area = ship.block_coefficient * ship.beam_m * T
    a, b, d = roll_damping_coefficients(b1 / T)
    what = awe * math.sqrt(b1 / (2.0 * g))
    b44 = rho * area * b1 * b1 * math.sqrt(2.0 * g / b1) * a * np.exp(b * what ** -1.3) * what ** d
    volume = ship.block_coefficient * L * ship.beam_m * T
    c44 = rho * g * volume * ship.gm_m
    i44 = rho * volume * ship.roll_radius ** 2
    critical = 2.0 * math.sqrt(i44 * c44)
    damping = np.maximum(L * b44, ship.roll_damping_fraction * critical)
    if ship.roll_excitation == "jmo":
        moment = 1j * sin_b * np.sqrt(rho * g * g * b44 / awe) * L * sinc
    else:
        across = 0.5 * k * sin_b * ship.beam_m
        _, shape = _shapes(across)
        transverse = np.where(np.abs(across) < 1e-3, 1.0 - across * across / 10.0,
                              3.0 * shape / np.where(np.abs(across) < 1e-3, 1.0, across))
        moment = 1j * ship.effective_wave_slope * c44 * k * sin_b * sinc * transverse
    roll = moment / (c44 - we * we * i44 - 1j * we * damping)
    w, beta = np.broadcast_arrays(w, beta)
    return Raos(omega=w, beta=beta, omega_e=we, heave=heave, pitch=pitch, roll=roll,
                x_ref_m=ship.x_ref_m)


def validity_warnings(ship: MotionShip, speed_m_s: float, depth_m: float | None,
                      gravity: float = GRAVITY_M_S2) -> list[str]:
    """Where the closed form leaves the range it was built for (plain-words warnings)."""
    out = []
    fn = speed_m_s / math.sqrt(gravity * ship.lpp_m)
    if fn > 0.3:
        out.append(f"closed-form motions: Froude number {fn:.2f} above 0.3, beyond the "
                   "speeds JMO 2004 compared against strip theory")
    ratio = ship.waterplane * ship.beam_m / ship.draft_m
    if not 1.0 <= ratio <= 6.0:
        out.append(f"closed-form roll: C_WP B/T = {ratio:.2f} outside the 1-6 range of JMO "
                   "2004's roll damping fit (clamped)")
    if ship.lpp_m / ship.beam_m < 4.0:
        out.append(f"closed-form motions: L/B = {ship.lpp_m / ship.beam_m:.2f} below 4: the "
                   "slender-box idealisation is rough")
    if depth_m is not None and np.isfinite(depth_m) and depth_m / ship.draft_m < 2.0:
        out.append(f"closed-form motions: h/T = {depth_m / ship.draft_m:.2f}; the incident "
                   "wave is finite-depth but the added mass and damping are JMO's deep-water "
                   "ones (heave and pitch near resonance are uncertain; docs/seakeeping.md)")
    return out
