"""Physical constants and unit conversions (SI)."""

GRAVITY_M_S2 = 9.80665
"""Standard acceleration of gravity, m/s^2."""

SEAWATER_DENSITY_KG_M3 = 1025.0
"""Default sea-water density, kg/m^3."""

KNOT_M_S = 1852.0 / 3600.0
"""One knot in m/s (1 international nautical mile per hour)."""


def knots_to_m_s(speed_kn: float) -> float:
    """Convert a speed in knots to m/s."""
    return speed_kn * KNOT_M_S


def m_s_to_knots(speed_m_s: float) -> float:
    """Convert a speed in m/s to knots."""
    return speed_m_s / KNOT_M_S

# Limits of the solver's inputs.  Far wider than any real ship or water (the service's request
# schemas are tighter: app/schemas/units.py), they keep every formula clear of overflow and
# underflow; solver.validation.in_range checks them, naming the field.
MAX_LENGTH_M = 1.0e5
"""Largest length, position, width or depth, m (100 km)."""

MIN_LENGTH_M = 1.0e-6
"""Smallest positive length or depth, m."""

MAX_AREA_M2 = 1.0e8
"""Largest section or waterplane area, m^2."""

MAX_VOLUME_M3 = 1.0e12
"""Largest displaced volume, m^3."""

MAX_SPEED_M_S = 100.0
"""Fastest speed through the water, m/s (about 194 knots)."""

DENSITY_RANGE_KG_M3 = (100.0, 5000.0)
"""Water densities the solver accepts, kg/m^3."""

GRAVITY_RANGE_M_S2 = (0.1, 100.0)
"""Accelerations of gravity the solver accepts, m/s^2."""

FREQUENCY_RANGE_RAD_S = (1.0e-3, 1.0e3)
"""Wave frequencies the panel solver accepts, rad/s (wavelengths of 60 micrometres to
60,000 km in deep water)."""
