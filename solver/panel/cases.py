r"""Bundled wave cases: the two side-by-side ship pairs of Yuan, Incecik & Day 2014 section 5.

Each :class:`WaveCase` holds, as plain data with the paper's table or section cited, what a
two-ship run of Yuan, Incecik & Day 2014 needs besides the panel solver: the bundled hull of each
ship (:mod:`solver.hull.library`), its mass properties and restraints, the roll damping and the
model set-up corrections, the relative position of the ships, the speed, heading, water, the
free-surface truncation and panel counts the paper used, and the wavelengths of its figures.

- ``yuan_model1_supply_frigate`` -- Model 1 (section 5.1, Table 1): a full-scale supply ship
  (Ship_a) and frigate (Ship_b), Li's (2001) experiments;
- ``yuan_model2_tanker_lng`` -- Model 2 (section 5.2, Tables 2-3): a model-scale tanker
  (Ship_a) and LNG carrier (Ship_b), Ronaess's (2002) experiments.

Readings of the tables (assumptions, with their reasons)
--------------------------------------------------------
- **Axes.**  Each ship's own axes: ``x`` forward from its AP, ``y`` to port, ``z`` up from the
  calm waterline (the project's axes; Yuan, Incecik & Day 2014 section 2.1 also has ``z`` up).
  ``X_G`` of Tables 1-2 is measured from midships, positive forward (the tanker's ``X_G = +0.086 m``
  with ``C_B = 0.83`` can only be forward), so ``x_G = Lpp/2 + X_G``.
- **Vertical centre of gravity.**  ``Z_G`` "rel. calm waterline" is the signed height of G in
  the paper's upward ``z`` (section 2.1): ``z_G = +Z_G``, above the waterline when positive.
  Table 2's tanker value is negative (-0.052 m), which only a signed coordinate can be.  The
  physics agrees.  Read as above the waterline, the supply ship has KG = 8.5 + 3.925 =
  12.43 m and the frigate KG = 4.5 + 2.049 = 6.55 m: with ship-like waterplanes (C_WP 0.75)
  the generated forms then have GM of about 1.5 m and 0.9 m and roll periods
  ``2 pi r44 / sqrt(g GM)`` of about 13 s and 10 s, and the frigate's roll resonance falls,
  at 6.18 m/s in head seas, near lambda/L_a = 1.5 -- in the long waves where the paper
  reports its roll "increases dramatically" (lambda/L > 1) and beyond 30 deg.  Read as below,
  they would have GM/B of about 0.25 and roll periods near 5 s (far stiffer than any ship,
  resonance near lambda/L_a = 0.55).  The tanker read as below the waterline (KG 0.18 m) has
  GM of about 0.08 m; read as above it would capsize.  (The bundled hulls' generated forms --
  Table 1 gives no C_WP, :mod:`solver.hull.library` -- give, measured on their panel meshes,
  GM of 0.39 m for the supply ship (roll period about 26 s) and 0.98 m for the frigate
  (10 s); the tanker 0.083 m, the LNG carrier 0.028 m.)
- **Mass** from the tables' displacements (t -> kg).  Model 1 is full scale in sea water
  (1025 kg/m^3): the displacements agree with ``rho C_B L B T`` within 0.1 %.  Model 2 is a
  towing-tank model in fresh water (1000 kg/m^3): the LNG carrier's 0.074 t is
  ``rho C_B L B T`` within 0.6 % (sea water would be 3 % off).  The tanker's 0.4355 t is not:
  ``C_B L B T = 0.4525 m^3`` (3.9 % more; its hull follows ``C_B``), so with ``mass_kg`` from
  the table the tanker's weight is 3.9 % below the buoyancy of its hull.
- **LCB = LCG**: the hulls are generated with their LCB at the table's ``x_G``.
- **Pair geometry.**  The paper's body axes have their origins on the calm water above each
  ship's G (section 2.1), and ``d_t``, ``d_l`` are the distances between them (Fig. 1): ``d_t``
  between the centre planes, ``d_l = x_G^a - x_G^b`` (Ship_a's G ahead of Ship_b's).  For
  Model 2 that puts Ship_a's midships at ``x = -0.086 m`` and Ship_b's at
  ``-0.09 + 0.01 = -0.080 m`` (:meth:`WaveCase.placements`): 6 mm apart, which is what the
  paper says the 0.09 m means ("the longitudinal centre of these two ships are approximately
  the same"); with Ship_b's G ahead they would be 0.19 m apart.  Model 1's ``d_l = 0`` puts
  the Gs abreast and the frigate's midships 4.97 m aft of the supply ship's.  Which side
  Ship_b is on is not in the text (Fig. 1 is not reproduced): it is put to port of Ship_a
  (``ship_b_side = +1``, ``y > 0``); the mirror image has the same heave and pitch, and roll,
  sway and yaw of opposite sign.
- **Earth axes** of a pair (:meth:`WaveCase.placements`): the paper's ``o-xyz``, which at rest
  coincides with Ship_a's body axes -- origin on the calm water above Ship_a's G.
- **Depth**: section 5 gives none and uses the deep-water ``tau = u omega_e / g``: deep water
  (``depth_m = None``).
- **Free-surface truncation** (Figs 8, 11): the distances are stored as the text gives them
  (multiples of ``L_a`` or ``L_b``, in m); the text does not say from where they are measured.
- **Wavelengths**: the figures' axes are not in the text; ``wavelength_ratio_range``
  (``lambda / L_a``) covers every wavelength the text names, with a margin.

The set-up corrections (Yuan, Incecik & Day 2014 Table 3, Ronaess 2002, Ship_b of Model 2) are
non-dimensional with ``rho``, ``V_b``, ``L_b``, ``g`` and ``A_wb`` in the usual way
(:class:`SetupCorrections`).  This module is plain data and numpy: it builds no meshes and
solves nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.constants import GRAVITY_M_S2, SEAWATER_DENSITY_KG_M3
from solver.errors import InputError
from solver.panel.mesh import RIGID_BODY_DOFS
from solver.validation import finite_number, non_negative, positive

FRESH_WATER_DENSITY_KG_M3 = 1000.0
"""Towing-tank (fresh) water density used for the model-scale case, kg/m^3."""

_HEAVE, _PITCH = RIGID_BODY_DOFS.index("heave"), RIGID_BODY_DOFS.index("pitch")


def _finite_tuple(values, name: str, size: int | None = None) -> tuple[float, ...]:
    out = tuple(finite_number(v, f"{name}[{i}]") for i, v in enumerate(values))
    if size is not None and len(out) != size:
        raise InputError(name, f"must be {size} numbers (got {len(out)})")
    return out


# ============================================================================ set-up
@dataclass(frozen=True)
class SetupCorrections:
    r"""Additional inertia, damping and restoring of a model's set-up, non-dimensional.

    Heave-pitch corrections (Yuan, Incecik & Day 2014 Table 3, after Ronaess 2002) made
    non-dimensional with the density ``rho``, the displaced volume ``V``, the length ``L``, ``g``
    and the waterplane area ``A_w`` in the usual way:

    - inertia:   ``I33 / (rho V)``,  ``I55 / (rho V L^2)``,  ``I35 / (rho V L)``;
    - damping:   ``B33 / (rho V sqrt(g/L))``,  ``B55 / (rho V L^2 sqrt(g/L))``,
      ``B35 / (rho V L sqrt(g/L))``;
    - restoring: ``C33 / (rho g A_w)``,  ``C55 / (rho g A_w L^2)``,  ``C35 / (rho g A_w L)``.

    The table gives one value for ``35`` and ``53``: the matrices are symmetric.  Only heave
    and pitch are coupled, so the matrices are the same about the centre of gravity and about
    the point on the waterline above it (a vertical shift of the reference point couples
    pitch to surge only, which has no correction).

    Parameters
    ----------
    inertia, damping, restoring : sequence of 3 floats
        ``(ij = 33, 55, 35)`` non-dimensional values.
    source : str
    """

    inertia: tuple[float, float, float]
    damping: tuple[float, float, float]
    restoring: tuple[float, float, float]
    source: str = ""

    def __post_init__(self):
        for name in ("inertia", "damping", "restoring"):
            object.__setattr__(self, name, _finite_tuple(getattr(self, name), name, 3))

    def dimensional(self, rho_kg_m3: float, gravity_m_s2: float, volume_m3: float,
                    length_m: float, waterplane_area_m2: float
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The dimensional 6 x 6 matrices (modes :data:`solver.panel.mesh.RIGID_BODY_DOFS`).

        Parameters
        ----------
        rho_kg_m3 : float
            Water density, kg/m^3.
        gravity_m_s2 : float
            Acceleration of gravity, m/s^2.
        volume_m3 : float
            Displaced volume ``V``, m^3.
        length_m : float
            Length ``L`` (Lpp), m.
        waterplane_area_m2 : float
            Waterplane area ``A_w``, m^2.

        Returns
        -------
        inertia, damping, restoring : ndarray, shape (6, 6)
            Additional mass (kg, kg m, kg m^2), damping (kg/s, kg m/s, kg m^2/s) and
            restoring (N/m, N, N m), non-zero in the heave and pitch rows and columns only.
        """
        rho = positive(rho_kg_m3, "rho_kg_m3")
        g = positive(gravity_m_s2, "gravity_m_s2")
        volume = positive(volume_m3, "volume_m3")
        length = positive(length_m, "length_m")
        area = positive(waterplane_area_m2, "waterplane_area_m2")
        rate = math.sqrt(g / length)
        powers = np.array([1.0, length ** 2, length])       # 33, 55, 35
        scales = (rho * volume * powers, rho * volume * rate * powers, rho * g * area * powers)
        out = []
        for values, scale in zip((self.inertia, self.damping, self.restoring), scales,
                                 strict=True):
            v = np.asarray(values) * scale
            matrix = np.zeros((6, 6))
            matrix[_HEAVE, _HEAVE], matrix[_PITCH, _PITCH] = v[0], v[1]
            matrix[_HEAVE, _PITCH] = matrix[_PITCH, _HEAVE] = v[2]
            out.append(matrix)
        return out[0], out[1], out[2]


# ============================================================================ ships
@dataclass(frozen=True)
class ShipCase:
    """One ship of a wave case: its bundled hull, mass properties, restraints and damping.

    Parameters
    ----------
    name : str
        Short body name (to give its mesh, and the key of the per-body mappings of
        :class:`WaveCase`).
    hull : str
        Name of its bundled hull (:func:`solver.hull.library.library_hull`).
    lpp_m : float
        Length between perpendiculars, m (the table's ``L``).
    mass_kg : float
        Mass, kg (the table's displacement in t, x 1000).
    lcg_from_midships_m : float
        The table's ``X_G``: centre of gravity forward of midships, m.
    vcg_m : float
        The table's ``Z_G``: height of the centre of gravity above the calm waterline, m
        (negative below; see the module notes).
    radii_of_gyration_m : sequence of 3 floats
        ``(r44, r55, r66)`` about axes through G, m.
    restrained : sequence of str
        Modes held in the experiments (names of :data:`solver.panel.mesh.RIGID_BODY_DOFS`).
    n_body_panels : int
        Panels on its wetted surface in the paper.
    roll_damping_fraction : float, optional
        ``kappa`` of Yuan, Incecik & Day 2014 eq 42 (fraction of critical roll damping), when the
        paper gives one.
    viscous_roll_damping_ratio, viscous_roll_damping_ratio_zero_speed : float, optional
        ``B44v / B44`` (viscous over radiation roll damping) at the case's forward speed and
        at zero speed, when the paper gives them instead (Yuan, Incecik & Day 2014 section 5.2.1).
    roll_centre_z_m : float, optional
        Height above the calm waterline of the axis the set-up forces the model to roll
        about, m (Yuan, Incecik & Day 2014 section 5.2), when there is one.
    setup_corrections : SetupCorrections, optional
        Additional inertia, damping and restoring of the set-up.
    source : str
    """

    name: str
    hull: str
    lpp_m: float
    mass_kg: float
    lcg_from_midships_m: float
    vcg_m: float
    radii_of_gyration_m: tuple[float, float, float]
    restrained: tuple[str, ...]
    n_body_panels: int
    roll_damping_fraction: float | None = None
    viscous_roll_damping_ratio: float | None = None
    viscous_roll_damping_ratio_zero_speed: float | None = None
    roll_centre_z_m: float | None = None
    setup_corrections: SetupCorrections | None = None
    source: str = ""

    def __post_init__(self):
        object.__setattr__(self, "lpp_m", positive(self.lpp_m, "lpp_m"))
        object.__setattr__(self, "mass_kg", positive(self.mass_kg, "mass_kg"))
        for name in ("lcg_from_midships_m", "vcg_m"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name))
        radii = _finite_tuple(self.radii_of_gyration_m, "radii_of_gyration_m", 3)
        for i, r in enumerate(radii):
            non_negative(r, f"radii_of_gyration_m[{i}]")
        object.__setattr__(self, "radii_of_gyration_m", radii)
        restrained = tuple(self.restrained)
        for dof in restrained:
            if dof not in RIGID_BODY_DOFS:
                raise InputError("restrained", f"unknown mode {dof!r}; modes: "
                                 + ", ".join(RIGID_BODY_DOFS))
        object.__setattr__(self, "restrained", restrained)
        for name in ("roll_damping_fraction", "viscous_roll_damping_ratio",
                     "viscous_roll_damping_ratio_zero_speed"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, non_negative(value, name))
        object.__setattr__(self, "roll_centre_z_m",
                           finite_number(self.roll_centre_z_m, "roll_centre_z_m", optional=True))
        if self.setup_corrections is not None and not isinstance(self.setup_corrections,
                                                                 SetupCorrections):
            raise InputError("setup_corrections", "must be a SetupCorrections")

    @property
    def center_of_gravity_m(self) -> np.ndarray:
        """G in the ship's own axes (x from the AP, y to port, z up from the waterline), m."""
        return np.array([0.5 * self.lpp_m + self.lcg_from_midships_m, 0.0, self.vcg_m])

    @property
    def free_dofs(self) -> tuple[str, ...]:
        """The modes left free (in the order of :data:`solver.panel.mesh.RIGID_BODY_DOFS`)."""
        return tuple(dof for dof in RIGID_BODY_DOFS if dof not in self.restrained)

    @property
    def inertia_kg_m2(self) -> np.ndarray:
        """Moments of inertia ``m r_ii^2`` about axes through G (roll, pitch, yaw), kg m^2."""
        return self.mass_kg * np.asarray(self.radii_of_gyration_m) ** 2


@dataclass(frozen=True, eq=False)
class ShipPlacement:
    """A ship placed in the earth axes (x forward, y to port, z up from the calm water).

    Attributes
    ----------
    ship : ShipCase
    midships_m : ndarray, shape (3,)
        Its midships point on the calm waterline, m.
    mesh_offset_m : ndarray, shape (3,)
        Translation taking its hull mesh (ship axes, x from the AP) to the earth axes
        (:meth:`solver.panel.mesh.PanelMesh.translated`), m.
    center_of_gravity_m : ndarray, shape (3,)
        G, m (the reference point of the paper's motions and forces, section 2.1).
    body_origin_m : ndarray, shape (3,)
        The origin of the paper's body axes: on the calm water above G, m.
    roll_centre_m : ndarray, shape (3,) or None
        A point of the axis the set-up forces the model to roll about (above or below G), m.
    """

    ship: ShipCase
    midships_m: np.ndarray
    mesh_offset_m: np.ndarray
    center_of_gravity_m: np.ndarray
    body_origin_m: np.ndarray
    roll_centre_m: np.ndarray | None


def place_ship(ship: ShipCase, midships_x_m: float, midships_y_m: float = 0.0) -> ShipPlacement:
    """Earth-axes points of a ship whose midships lies at ``(midships_x_m, midships_y_m)``.

    With ``X_G`` from midships and ``Z_G`` from the waterline (Tables 1-2),
    ``G = (x_mid + X_G, y_mid, Z_G)``; the hull mesh (x from the AP) moves by
    ``(x_mid - Lpp/2, y_mid, 0)``.

    Parameters
    ----------
    ship : ShipCase
    midships_x_m, midships_y_m : float
        Midships position in the earth axes, m.

    Returns
    -------
    ShipPlacement
    """
    if not isinstance(ship, ShipCase):
        raise InputError("ship", "must be a ShipCase")
    x_mid = finite_number(midships_x_m, "midships_x_m")
    y_mid = finite_number(midships_y_m, "midships_y_m")
    x_g = x_mid + ship.lcg_from_midships_m
    roll = None if ship.roll_centre_z_m is None else np.array([x_g, y_mid, ship.roll_centre_z_m])
    return ShipPlacement(
        ship=ship, midships_m=np.array([x_mid, y_mid, 0.0]),
        mesh_offset_m=np.array([x_mid - 0.5 * ship.lpp_m, y_mid, 0.0]),
        center_of_gravity_m=np.array([x_g, y_mid, ship.vcg_m]),
        body_origin_m=np.array([x_g, y_mid, 0.0]), roll_centre_m=roll)


def setup_matrices(ship: ShipCase, rho_kg_m3: float, gravity_m_s2: float = GRAVITY_M_S2, *,
                   waterplane_area_m2: float | None = None, volume_m3: float | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Dimensional set-up corrections of a ship
    (Yuan, Incecik & Day 2014 Table 3; :class:`SetupCorrections`).

    Parameters
    ----------
    ship : ShipCase
    rho_kg_m3 : float
        Water density, kg/m^3.
    gravity_m_s2 : float
        m/s^2.
    waterplane_area_m2 : float, optional
        ``A_w``, m^2; default the waterplane area of the ship's bundled hull.
    volume_m3 : float, optional
        ``V``, m^3; default the table's displacement, ``mass_kg / rho``.

    Returns
    -------
    inertia, damping, restoring : ndarray, shape (6, 6)
        Zero matrices for a ship without set-up corrections.
    """
    if not isinstance(ship, ShipCase):
        raise InputError("ship", "must be a ShipCase")
    if ship.setup_corrections is None:
        return np.zeros((6, 6)), np.zeros((6, 6)), np.zeros((6, 6))
    rho = positive(rho_kg_m3, "rho_kg_m3")
    if waterplane_area_m2 is None:
        from solver.hull.library import library_hull

        waterplane_area_m2 = library_hull(ship.hull).hydrostatics.waterplane_area_m2
    volume = ship.mass_kg / rho if volume_m3 is None else volume_m3
    return ship.setup_corrections.dimensional(rho, gravity_m_s2, volume, ship.lpp_m,
                                              waterplane_area_m2)


# ============================================================================ pairs
@dataclass(frozen=True)
class FreeSurfaceDomain:
    """Truncation of the free surface and panel counts of a run
    (Yuan, Incecik & Day 2014 Figs 8 and 11).

    Attributes
    ----------
    upstream_m, downstream_m : float
        Free surface ahead of and behind the ships, m.
    beside_a_m, beside_b_m : float
        Free surface sideways of Ship_a (away from Ship_b) and of Ship_b, m.
    n_free_surface_panels, n_control_surface_panels : int
        Panel counts of the paper.
    note : str
        The distances as the text gives them.
    """

    upstream_m: float
    downstream_m: float
    beside_a_m: float
    beside_b_m: float
    n_free_surface_panels: int
    n_control_surface_panels: int
    note: str = ""


@dataclass(frozen=True)
class WavePatternCase:
    """A wave-pattern figure of Yuan, Incecik & Day 2014: ``lambda / L_b``, ``F_n``
    (on ``L_a``) and ``tau``."""

    figures: str
    wavelength_ratio_b: float
    froude_number: float
    tau: float


@dataclass(frozen=True)
class WaveCase:
    """A bundled two-ship wave case (see the module notes for how the tables are read).

    Attributes
    ----------
    name, description, source : str
    ship_a, ship_b : ShipCase
        Ship_a (the larger ship, the origin of the earth axes) and Ship_b.
    transverse_distance_m : float
        ``d_t``: between the centre planes, m.
    longitudinal_distance_m : float
        ``d_l = x_G^a - x_G^b``: how far Ship_a's G is ahead of Ship_b's, m.
    forward_speed_m_s : float
        ``u_0`` of both ships, m/s.
    heading_deg : float
        ``beta`` (Yuan, Incecik & Day 2014 section 2.1: 180 deg head seas).
    rho_kg_m3, gravity_m_s2 : float
    depth_m : float or None
        None: deep water.
    free_surface : FreeSurfaceDomain
    wavelength_ratio_range : (float, float)
        ``lambda / L_a`` assumed to span the paper's motion figures (see the module notes).
    named_wavelength_ratios : tuple of float
        ``lambda / L_a`` values the text names.
    ship_b_side : int
        +1: Ship_b to port of Ship_a (``y > 0``), -1: to starboard.
    comparison_speeds_m_s : tuple of float
        Other speeds the paper also computed the pair at.
    single_ship_comparison : bool
        Whether the paper also computed each ship alone at the forward speed.
    wave_pattern_cases : tuple of WavePatternCase
    notes : str
    """

    name: str
    description: str
    source: str
    ship_a: ShipCase
    ship_b: ShipCase
    transverse_distance_m: float
    longitudinal_distance_m: float
    forward_speed_m_s: float
    heading_deg: float
    rho_kg_m3: float
    free_surface: FreeSurfaceDomain
    wavelength_ratio_range: tuple[float, float]
    named_wavelength_ratios: tuple[float, ...] = ()
    gravity_m_s2: float = GRAVITY_M_S2
    depth_m: float | None = None
    ship_b_side: int = 1
    comparison_speeds_m_s: tuple[float, ...] = (0.0,)
    single_ship_comparison: bool = False
    wave_pattern_cases: tuple[WavePatternCase, ...] = ()
    notes: str = ""

    def __post_init__(self):
        for name in ("ship_a", "ship_b"):
            if not isinstance(getattr(self, name), ShipCase):
                raise InputError(name, "must be a ShipCase")
        if self.ship_a.name == self.ship_b.name:
            raise InputError("ship_b.name", "the two ships need different names")
        object.__setattr__(self, "transverse_distance_m",
                           positive(self.transverse_distance_m, "transverse_distance_m"))
        for name in ("longitudinal_distance_m", "heading_deg"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name))
        object.__setattr__(self, "forward_speed_m_s",
                           non_negative(self.forward_speed_m_s, "forward_speed_m_s"))
        for name in ("rho_kg_m3", "gravity_m_s2"):
            object.__setattr__(self, name, positive(getattr(self, name), name))
        object.__setattr__(self, "depth_m", positive(self.depth_m, "depth_m", optional=True))
        if self.ship_b_side not in (1, -1):
            raise InputError("ship_b_side", f"must be +1 (port) or -1 (starboard) (got "
                                            f"{self.ship_b_side!r})")
        low, high = _finite_tuple(self.wavelength_ratio_range, "wavelength_ratio_range", 2)
        if not 0.0 < low < high:
            raise InputError("wavelength_ratio_range", "must be two increasing positive numbers")
        object.__setattr__(self, "wavelength_ratio_range", (low, high))

    # ------------------------------------------------------------------ derived
    @property
    def ships(self) -> tuple[ShipCase, ShipCase]:
        return self.ship_a, self.ship_b

    @property
    def heading_rad(self) -> float:
        return math.radians(self.heading_deg)

    @property
    def froude_number(self) -> float:
        """``F_n = u_0 / sqrt(g L_a)`` (Yuan, Incecik & Day 2014 section 5.2)."""
        return self.forward_speed_m_s / math.sqrt(self.gravity_m_s2 * self.ship_a.lpp_m)

    def wavelengths_m(self, n: int = 41) -> np.ndarray:
        """``n`` wavelengths evenly spaced in ``lambda / L_a`` over the figures' range, m."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
            raise InputError("n", f"must be an integer of at least 2 (got {n!r})")
        low, high = self.wavelength_ratio_range
        return np.linspace(low, high, int(n)) * self.ship_a.lpp_m

    def wave_frequencies(self, wavelengths_m) -> np.ndarray:
        """Wave frequencies of the given wavelengths, rad/s.

        Deep water ``omega^2 = g k``; in a finite depth ``omega^2 = g k tanh(k h)``, with
        ``k = 2 pi / lambda``.
        """
        k = 2.0 * np.pi / np.asarray(wavelengths_m, dtype=float)
        if not np.all(np.isfinite(k)) or np.any(k <= 0.0):
            raise InputError("wavelengths_m", "must be positive and finite")
        depth_factor = 1.0 if self.depth_m is None else np.tanh(k * self.depth_m)
        return np.sqrt(self.gravity_m_s2 * k * depth_factor)

    def encounter_frequencies(self, wavelengths_m) -> np.ndarray:
        """``omega_e = omega - k u_0 cos(beta)`` of the given wavelengths, rad/s."""
        k = 2.0 * np.pi / np.asarray(wavelengths_m, dtype=float)
        return (self.wave_frequencies(wavelengths_m)
                - k * self.forward_speed_m_s * math.cos(self.heading_rad))

    def tau(self, wavelengths_m) -> np.ndarray:
        """``tau = u_0 omega_e / g`` of the given wavelengths
        (Yuan, Incecik & Day 2014 section 2.3)."""
        return self.forward_speed_m_s * self.encounter_frequencies(wavelengths_m) \
            / self.gravity_m_s2

    def placements(self) -> tuple[ShipPlacement, ShipPlacement]:
        """Both ships in the paper's earth axes ``o-xyz`` (origin on the calm water above
        Ship_a's G; Yuan, Incecik & Day 2014 section 2.1): Ship_a's G at ``x = 0``, Ship_b's at
        ``x = -d_l``, ``y = ship_b_side d_t``."""
        a, b = self.ship_a, self.ship_b
        x_gb = -self.longitudinal_distance_m
        return (place_ship(a, -a.lcg_from_midships_m, 0.0),
                place_ship(b, x_gb - b.lcg_from_midships_m,
                           self.ship_b_side * self.transverse_distance_m))

    def restrained_dofs(self) -> tuple[str, ...]:
        """The held modes as labels ``"body__dof"`` of a two-body mesh named after the ships."""
        return tuple(f"{ship.name}__{dof}" for ship in self.ships for dof in ship.restrained)

    def roll_damping_fractions(self) -> dict[str, float]:
        """``{ship name: kappa}`` for the ships the paper gives a roll damping fraction."""
        return {s.name: s.roll_damping_fraction for s in self.ships
                if s.roll_damping_fraction is not None}

    def setup_matrices(self) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """``{ship name: (inertia, damping, restoring)}`` (6 x 6 each, :func:`setup_matrices`
        with the case's water) for the ships with set-up corrections."""
        return {s.name: setup_matrices(s, self.rho_kg_m3, self.gravity_m_s2)
                for s in self.ships if s.setup_corrections is not None}


# ============================================================================ the cases
_SEED = "Yuan, Incecik & Day (2014), 'Verification of a new radiation condition for two " \
        "ships advancing in waves'"
_TABLE1 = f"{_SEED}, Table 1 and section 5.1 (after Li 2001)"
_TABLE2 = f"{_SEED}, Table 2 and section 5.2 (after Ronaess 2002)"

_L_A1, _L_B1 = 180.0, 122.0
_L_A2, _L_B2 = 3.76, 2.28

_SUPPLY_SHIP = ShipCase(
    name="supply_ship", hull="yuan_supply_ship", lpp_m=_L_A1, mass_kg=28_223.3e3,
    lcg_from_midships_m=-1.688, vcg_m=3.925, radii_of_gyration_m=(8.047, 45.0, 45.0),
    restrained=("surge", "sway", "yaw"), n_body_panels=378, roll_damping_fraction=0.2,
    source=f"{_TABLE1}; kappa_a = 0.2 from section 5.1 (Fig. 10)")

_FRIGATE = ShipCase(
    name="frigate", hull="yuan_frigate", lpp_m=_L_B1, mass_kg=4_023.7e3,
    lcg_from_midships_m=3.284, vcg_m=2.049, radii_of_gyration_m=(4.921, 30.5, 30.5),
    restrained=("surge", "sway", "yaw"), n_body_panels=414, roll_damping_fraction=0.6,
    source=f"{_TABLE1}; kappa_b = 0.6 from section 5.1 (Fig. 10)")

_TANKER = ShipCase(
    name="tanker", hull="ronaess_tanker", lpp_m=_L_A2, mass_kg=435.5,
    lcg_from_midships_m=0.086, vcg_m=-0.052, radii_of_gyration_m=(0.175, 1.008, 1.008),
    restrained=("surge", "sway"), n_body_panels=420,
    viscous_roll_damping_ratio=2.0, viscous_roll_damping_ratio_zero_speed=1.0,
    roll_centre_z_m=-0.032,
    source=f"{_TABLE2}; roll centre section 5.2; B44v section 5.2.1")

_LNG_CARRIER = ShipCase(
    name="lng_carrier", hull="ronaess_lng_carrier", lpp_m=_L_B2, mass_kg=74.0,
    lcg_from_midships_m=-0.010, vcg_m=0.012, radii_of_gyration_m=(0.103, 0.604, 0.604),
    restrained=("surge", "sway", "yaw"), n_body_panels=420,
    viscous_roll_damping_ratio=1.0, viscous_roll_damping_ratio_zero_speed=4.0,
    roll_centre_z_m=0.104,
    setup_corrections=SetupCorrections(
        inertia=(1.6e-1, 5.5e-2, -7.2e-4), damping=(5.2e-3, 1.6e-3, -2.6e-3),
        restoring=(4.8e-4, 1.5e-4, -2.1e-6),
        source=f"{_SEED}, Table 3 (after Ronaess 2002)"),
    source=f"{_TABLE2}; Table 3; roll centre section 5.2; B44v section 5.2.1")

_MODEL1 = WaveCase(
    name="yuan_model1_supply_frigate",
    description="Model 1 of Yuan, Incecik & Day 2014: full-scale supply ship (Ship_a) and "
                "frigate (Ship_b) side by side, 52.702 m apart, Gs abreast, at 6.18 m/s (F_n "
                "0.147 on L_a, '0.15' in the paper) in head seas, heave, roll and pitch free; "
                "Li's (2001) experiments. Hulls generated from Table 1's particulars (lines not "
                "public).",
    source=f"{_TABLE1}; Fig. 8",
    ship_a=_SUPPLY_SHIP, ship_b=_FRIGATE,
    transverse_distance_m=52.702, longitudinal_distance_m=0.0,
    forward_speed_m_s=6.18, heading_deg=180.0, rho_kg_m3=SEAWATER_DENSITY_KG_M3,
    free_surface=FreeSurfaceDomain(
        upstream_m=1.0 * _L_A1, downstream_m=2.0 * _L_A1, beside_a_m=1.0 * _L_A1,
        beside_b_m=1.0 * _L_B1, n_free_surface_panels=5400, n_control_surface_panels=2432,
        note="section 5.1: L_a upstream, 2 L_a downstream, L_a beside the supply ship, L_b "
             "beside the frigate"),
    wavelength_ratio_range=(0.5, 2.5), named_wavelength_ratios=(1.0,),
    comparison_speeds_m_s=(0.0,), single_ship_comparison=False,
    notes="Fig. 9 axes are not in the text, which names lambda/L > 1 (Ship_b's roll grows "
          "with speed) and says the two longest test waves could not be run (roll of Ship_b "
          "above 30 deg); 0.5-2.5 L_a is assumed. The frigate's waterplane coefficient is not "
          "in Table 1: 0.75 is assumed (see the library entry).")

_MODEL2 = WaveCase(
    name="yuan_model2_tanker_lng",
    description="Model 2 of Yuan, Incecik & Day 2014: model-scale tanker (Ship_a) and LNG "
                "carrier (Ship_b) side by side, 1.25 m apart, midships abreast (Gs 0.09 m "
                "apart), at 0.912 m/s (F_n 0.15 on L_a) in head seas, in fresh tank water; "
                "Ronaess's (2002) experiments with her set-up corrections. Hulls generated from "
                "Table 2's particulars (lines not public).",
    source=f"{_TABLE2}; Table 3; Fig. 11",
    ship_a=_TANKER, ship_b=_LNG_CARRIER,
    transverse_distance_m=1.25, longitudinal_distance_m=0.09,
    forward_speed_m_s=0.912, heading_deg=180.0, rho_kg_m3=FRESH_WATER_DENSITY_KG_M3,
    free_surface=FreeSurfaceDomain(
        upstream_m=1.05 * _L_A2, downstream_m=1.84 * _L_A2, beside_a_m=1.05 * _L_A2,
        beside_b_m=1.3 * _L_B2, n_free_surface_panels=9020, n_control_surface_panels=2464,
        note="section 5.2: 1.05 L_a upstream, 1.84 L_a downstream, 1.05 L_a beside the "
             "tanker, 1.3 L_b beside the LNG carrier"),
    wavelength_ratio_range=(0.4, 2.0), named_wavelength_ratios=(1.0, 1.2, 1.3),
    comparison_speeds_m_s=(0.0,), single_ship_comparison=True,
    wave_pattern_cases=(
        WavePatternCase("Figs 13-14", 1.08, 0.25, 1.35),
        WavePatternCase("Figs 15-16", 1.08, 0.05, 0.2),
        WavePatternCase("Figs 17-18", 2.15, 0.10, 0.27),
        WavePatternCase("Figs 19-20", 0.75, 0.10, 0.51),
    ),
    notes="Fig. 12 axes are not in the text, which names the measured heave and pitch "
          "resonances of Ship_a at lambda/L_a 1.2 and 1.3 (computed: about 1); the "
          "wave-pattern figures use lambda/L_b 0.75-2.15 (lambda/L_a 0.45-1.30); 0.4-2.0 "
          "L_a is assumed. Roll viscous damping B44v = r B44 (Ronaess): r = 2 (tanker) and "
          "1 (LNG) at speed, 1 and 4 at zero speed. The tanker's table mass is 3.9 % below "
          "rho C_B L B T.")

WAVE_CASES: dict[str, WaveCase] = {case.name: case for case in (_MODEL1, _MODEL2)}
"""The bundled wave cases by name."""


def wave_case_names() -> list[str]:
    """Names of the bundled wave cases."""
    return list(WAVE_CASES)


def wave_case(name: str) -> WaveCase:
    """A bundled wave case by name.

    Raises
    ------
    InputError
        Unknown name (field ``case``).
    """
    if not isinstance(name, str) or name not in WAVE_CASES:
        raise InputError("case", f"unknown wave case {name!r}; bundled cases: "
                         + ", ".join(WAVE_CASES))
    return WAVE_CASES[name]
