"""Labelled datasets of a panel wave run: xarray, netCDF files and a compact JSON summary.

:func:`wave_dataset` puts the :class:`~solver.panel.coefficients.WaveCoefficients` of a run
(and, optionally, the :class:`~solver.panel.motions.MotionResponse` computed from them) into an
:class:`xarray.Dataset` whose names follow Capytaine's (``omega``, ``radiating_dof``,
``influenced_dof``, ``added_mass``, ``radiation_damping``, ``Froude_Krylov_force``,
``diffraction_force``, ``excitation_force``, ``inertia_matrix``, ``hydrostatic_stiffness``),
so that a reader of one can read the other, except for the wave directions: the dimension is
``heading`` (rad, ``beta`` of :mod:`solver.panel.coefficients`), with the coordinate
``wave_direction`` along it in degrees (Capytaine's ``wave_direction`` is in radians).

Layout
------
- dims ``omega`` (rad/s, the encounter frequency with forward speed), ``heading`` (rad),
  ``radiating_dof``, ``influenced_dof`` (mode labels, ``"body__dof"`` for several bodies),
  ``body``, ``space_coordinate`` (``x, y, z``), ``inertia_product`` (``xy, xz, yz``);
- coordinates ``period`` (s), ``wave_direction`` (deg), ``wave_omega``, ``wavenumber``,
  ``wavelength`` (``omega`` x ``heading``: the absolute wave frequency, rad/s, its wavenumber,
  rad/m, and ``2 pi / k``, m);
- ``added_mass[omega, influenced_dof, radiating_dof] = A_ij`` (force in ``i`` per acceleration
  of ``j``), ``radiation_damping`` likewise; ``Froude_Krylov_force``, ``diffraction_force``,
  ``excitation_force[omega, heading, influenced_dof]`` per unit wave amplitude, complex;
  ``reference_point[body, space_coordinate]``;
- with motions: ``RAO[omega, heading, radiating_dof]`` (m/m, rad/m, complex), ``free``
  (1 free, 0 restrained), ``inertia_matrix``, ``hydrostatic_stiffness``, ``additional_mass``,
  ``additional_damping``, ``additional_stiffness``, ``roll_viscous_damping[omega, body]``,
  ``roll_damping_fraction[body]``, ``mass[body]``, ``center_of_gravity``,
  ``radii_of_gyration``, ``products_of_inertia``;
- attrs: units and conventions in words, ``time_dependence = "exp(-i omega t)"``,
  ``method``, ``water_depth_m`` (``inf`` in deep water), ``speed_m_s``, ``rho_kg_m3``,
  ``gravity_m_s2``, ``ship_length_m`` (when given).

Every variable carries ``units`` and ``long_name`` attributes.  Complex phases are those of
``exp(-i omega t)``: a quantity lags the incident wave crest at the origin by its argument.

netCDF
------
:func:`save_netcdf` writes netCDF3 through xarray's ``scipy`` engine (no compiled netCDF
library needed).  netCDF3 has no complex numbers: each complex variable ``X`` is stored as
``X__real`` and ``X__imag`` (attribute ``complex_part``) and :func:`load_netcdf` joins them
again.  Attributes that netCDF cannot hold (``None``, booleans) are dropped or turned into
numbers.
"""

from __future__ import annotations

import io
import math
import os

import numpy as np
import xarray as xr

from solver.errors import InputError
from solver.panel.coefficients import WaveCoefficients
from solver.validation import positive

_ROTATIONS = {"roll", "pitch", "yaw"}
_COMPLEX_SUFFIX = {"real": "__real", "imag": "__imag"}

CONVENTIONS = (
    "SI units; earth-fixed axes at rest: x forward, y to port, z up from the still water level; "
    "time dependence exp(-i omega t); incident wave zeta = zeta_a Re[exp(i (k (x cos beta + y "
    "sin beta) - omega t))] with beta = heading (pi head seas, pi/2 beam seas from starboard); "
    "radiation force F_i = (omega^2 A_ij + i omega B_ij) eta_j; motions solve [-omega^2 (M + A) "
    "- i omega B + C] eta = F_exc; forces per unit wave amplitude (N/m, N m/m); rotations in "
    "rad; a complex amplitude's argument is its lag behind the wave crest at the origin."
)


def _pair_units(unit_t: str, unit_c: str, unit_r: str) -> str:
    return (f"{unit_t} (translation-translation), {unit_c} (translation-rotation), "
            f"{unit_r} (rotation-rotation)")


# ====================================================================== the dataset
def wave_dataset(coefficients: WaveCoefficients, motions=None, *,
                 ship_length_m: float | None = None, attrs: dict | None = None) -> xr.Dataset:
    """The coefficients (and motions) of a wave run as a labelled dataset (module notes).

    Parameters
    ----------
    coefficients : WaveCoefficients
    motions : MotionResponse, optional
        Motions computed from these coefficients (same frequencies, headings and modes).
    ship_length_m : float, optional
        Length used to scale wavelengths in :func:`summary_json`, m.
    attrs : dict, optional
        Further attributes (numbers or strings).

    Returns
    -------
    xarray.Dataset
    """
    from solver.panel.motions import MotionResponse

    if not isinstance(coefficients, WaveCoefficients):
        raise InputError("coefficients", "must be a WaveCoefficients")
    co = coefficients
    dofs = list(co.dofs)
    headings = np.asarray(co.headings, dtype=float)
    k = np.asarray(co.wavenumber, dtype=float)
    with np.errstate(divide="ignore"):
        wavelength = np.where(k > 0.0, 2.0 * math.pi / np.where(k > 0.0, k, 1.0), np.inf)
    coords = {
        "omega": ("omega", np.asarray(co.omega, dtype=float),
                  {"units": "rad/s", "long_name": "frequency of oscillation (encounter)"}),
        "period": ("omega", 2.0 * math.pi / np.asarray(co.omega, dtype=float),
                   {"units": "s", "long_name": "period of oscillation"}),
        "heading": ("heading", headings,
                    {"units": "rad", "long_name": "wave direction beta (pi: head seas)"}),
        "wave_direction": ("heading", np.degrees(headings),
                           {"units": "deg", "long_name": "wave direction beta"}),
        "wave_omega": (("omega", "heading"), np.asarray(co.wave_omega, dtype=float),
                       {"units": "rad/s", "long_name": "absolute wave frequency"}),
        "wavenumber": (("omega", "heading"), k,
                       {"units": "rad/m", "long_name": "incident wavenumber"}),
        "wavelength": (("omega", "heading"), wavelength,
                       {"units": "m", "long_name": "incident wavelength 2 pi / k"}),
        "radiating_dof": ("radiating_dof", dofs, {"long_name": "mode of motion j"}),
        "influenced_dof": ("influenced_dof", dofs, {"long_name": "mode of force i"}),
        "body": ("body", list(co.body_names)),
        "space_coordinate": ("space_coordinate", ["x", "y", "z"]),
    }
    pair = ("omega", "influenced_dof", "radiating_dof")
    force = ("omega", "heading", "influenced_dof")
    force_units = "N/m (forces), N m/m (moments) per unit wave amplitude"
    data = {
        "added_mass": (pair, np.asarray(co.added_mass, dtype=float),
                       {"units": _pair_units("kg", "kg m", "kg m^2"),
                        "long_name": "added mass A_ij"}),
        "radiation_damping": (pair, np.asarray(co.damping, dtype=float),
                              {"units": _pair_units("kg/s", "kg m/s", "kg m^2/s"),
                               "long_name": "radiation damping B_ij"}),
        "Froude_Krylov_force": (force, np.asarray(co.froude_krylov, dtype=complex),
                                {"units": force_units,
                                 "long_name": "Froude-Krylov (incident pressure) excitation"}),
        "diffraction_force": (force, np.asarray(co.diffraction, dtype=complex),
                              {"units": force_units, "long_name": "diffraction excitation"}),
        "excitation_force": (force, np.asarray(co.excitation, dtype=complex),
                             {"units": force_units, "long_name": "wave excitation F_FK + F_D"}),
        "reference_point": (("body", "space_coordinate"),
                            np.asarray(co.reference_points, dtype=float),
                            {"units": "m", "long_name": "centre of the rotational modes"}),
    }
    out_attrs = {
        "title": "panel-method wave coefficients" + (" and motions" if motions is not None
                                                      else ""),
        "conventions": CONVENTIONS,
        "time_dependence": "exp(-i omega t)",
        "method": str(co.method),
        "water_depth_m": math.inf if co.depth_m is None else float(co.depth_m),
        "speed_m_s": float(co.speed_m_s),
        "rho_kg_m3": float(co.rho),
        "gravity_m_s2": float(co.gravity),
        "source": "solver.panel.dataset.wave_dataset",
    }
    if ship_length_m is not None:
        out_attrs["ship_length_m"] = positive(ship_length_m, "ship_length_m")
    if motions is not None:
        if not isinstance(motions, MotionResponse):
            raise InputError("motions", "must be a MotionResponse")
        if tuple(motions.dofs) != tuple(co.dofs) or motions.omega.shape != co.omega.shape or \
                not np.allclose(motions.omega, co.omega) or \
                motions.headings.shape != co.headings.shape or \
                not np.allclose(motions.headings, co.headings):
            raise InputError("motions", "must come from these coefficients (same modes, "
                             "frequencies and headings)")
        data.update(_motion_variables(motions))
        coords["inertia_product"] = ("inertia_product", ["xy", "xz", "yz"])
        out_attrs["restrained_dofs"] = ", ".join(motions.restrained) or "none"
    for key, value in (attrs or {}).items():
        out_attrs[str(key)] = value
    return xr.Dataset(data, coords=coords, attrs=out_attrs)


def _motion_variables(motions) -> dict:
    pair = ("omega", "influenced_dof", "radiating_dof")
    matrix = ("influenced_dof", "radiating_dof")
    bodies = motions.bodies
    return {
        "RAO": (("omega", "heading", "radiating_dof"), motions.rao,
                {"units": "m/m (translations), rad/m (rotations)",
                 "long_name": "response amplitude operator per unit wave amplitude"}),
        "free": ("radiating_dof", motions.free.astype(np.int8),
                 {"units": "1", "long_name": "mode free (1) or restrained (0)"}),
        "inertia_matrix": (matrix, motions.mass_matrix,
                           {"units": _pair_units("kg", "kg m", "kg m^2"),
                            "long_name": "rigid-body generalised mass M"}),
        "hydrostatic_stiffness": (matrix, motions.hydrostatic_stiffness,
                                  {"units": _pair_units("N/m", "N/rad or N m/m",
                                                        "N m/rad"),
                                   "long_name": "hydrostatic and gravity restoring C"}),
        "additional_mass": (pair, motions.additional_mass,
                            {"units": _pair_units("kg", "kg m", "kg m^2"),
                             "long_name": "additional inertia"}),
        "additional_damping": (pair, motions.additional_damping,
                               {"units": _pair_units("kg/s", "kg m/s", "kg m^2/s"),
                                "long_name": "additional damping (without the viscous roll "
                                             "damping)"}),
        "additional_stiffness": (pair, motions.additional_stiffness,
                                 {"units": _pair_units("N/m", "N/rad or N m/m",
                                                       "N m/rad"),
                                  "long_name": "additional restoring"}),
        "roll_viscous_damping": (("omega", "body"), motions.roll_viscous_damping,
                                 {"units": "kg m^2/s",
                                  "long_name": "equivalent linear viscous roll damping B44v "
                                               "(Yuan, Incecik & Day 2014 eq 42)"}),
        "roll_damping_fraction": ("body", motions.roll_damping_fraction,
                                  {"units": "1", "long_name": "requested fraction of critical "
                                                              "roll damping (NaN: none)"}),
        "mass": ("body", np.array([b.mass_kg for b in bodies]),
                 {"units": "kg", "long_name": "mass"}),
        "center_of_gravity": (("body", "space_coordinate"),
                              np.array([b.center_of_gravity_m for b in bodies]),
                              {"units": "m", "long_name": "centre of gravity"}),
        "radii_of_gyration": (("body", "space_coordinate"),
                              np.array([b.radii_of_gyration_m for b in bodies]),
                              {"units": "m", "long_name": "radii of gyration about axes through "
                                                          "G along x, y, z"}),
        "products_of_inertia": (("body", "inertia_product"),
                                np.array([b.products_of_inertia_kg_m2 for b in bodies]),
                                {"units": "kg m^2", "long_name": "int (x-xG)(y-yG) dm, "
                                                                 "(x-xG)(z-zG), (y-yG)(z-zG)"}),
    }


# ====================================================================== netCDF
def _to_netcdf3(ds: xr.Dataset) -> xr.Dataset:
    out = ds.copy()
    for name in list(out.variables):
        var = out[name].variable
        if np.iscomplexobj(var.values):
            if name in out.coords:
                raise InputError("ds", f"complex coordinate {name!r} cannot be stored")
            for part, suffix in _COMPLEX_SUFFIX.items():
                attrs = dict(var.attrs, complex_part=part, complex_variable=name)
                out[name + suffix] = xr.Variable(var.dims, getattr(var.values, part), attrs)
            out = out.drop_vars(name)
    out.attrs = _netcdf_attrs(out.attrs)
    for name in out.variables:
        out[name].attrs = _netcdf_attrs(out[name].attrs)
        if out[name].dtype == bool:
            out[name] = out[name].astype(np.int8)
    return out


def _netcdf_attrs(attrs: dict) -> dict:
    clean = {}
    for key, value in attrs.items():
        if value is None:
            continue
        if isinstance(value, bool | np.bool_):
            value = int(value)
        clean[key] = value
    return clean


def save_netcdf(ds: xr.Dataset, path=None):
    """Write a wave dataset as netCDF3 (xarray's ``scipy`` engine), complex as real/imag pairs.

    Parameters
    ----------
    ds : xarray.Dataset
        From :func:`wave_dataset`.
    path : str or path-like, optional
        File to write; default none: the file's bytes are returned.

    Returns
    -------
    bytes or None
    """
    if not isinstance(ds, xr.Dataset):
        raise InputError("ds", "must be an xarray.Dataset")
    stored = _to_netcdf3(ds)
    if path is None:
        return bytes(stored.to_netcdf(None, engine="scipy", format="NETCDF3_64BIT"))
    stored.to_netcdf(os.fspath(path), engine="scipy", format="NETCDF3_64BIT")
    return None


def load_netcdf(source) -> xr.Dataset:
    """Read a dataset written by :func:`save_netcdf`, joining the complex variables again.

    Parameters
    ----------
    source : str, path-like or bytes

    Returns
    -------
    xarray.Dataset
        Loaded into memory (the file is closed).
    """
    if isinstance(source, bytes | bytearray | memoryview):
        handle = io.BytesIO(bytes(source))
        with xr.open_dataset(handle, engine="scipy") as opened:
            ds = opened.load()
    else:
        with xr.open_dataset(os.fspath(source), engine="scipy") as opened:
            ds = opened.load()
    for name in list(ds.data_vars):
        if not name.endswith(_COMPLEX_SUFFIX["real"]):
            continue
        base = name[: -len(_COMPLEX_SUFFIX["real"])]
        imag = base + _COMPLEX_SUFFIX["imag"]
        if imag not in ds.data_vars:
            continue
        attrs = {k: v for k, v in ds[name].attrs.items()
                 if k not in ("complex_part", "complex_variable")}
        dims = ds[name].dims
        values = ds[name].values + 1j * ds[imag].values
        ds = ds.drop_vars([name, imag])
        ds[base] = (dims, values, attrs)
    return ds


# ====================================================================== JSON summary
def _finite(values, digits: int = 8):
    """Nested lists of floats rounded to ``digits`` significant figures, non-finite -> None."""
    array = np.asarray(values, dtype=float)
    out = np.empty(array.shape, dtype=object)
    flat = array.reshape(-1)
    result = [float(f"{v:.{digits}g}") if math.isfinite(v) else None for v in flat.tolist()]
    out.reshape(-1)[:] = result
    return out.tolist()


def _attr_number(ds: xr.Dataset, key: str):
    value = ds.attrs.get(key)
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def summary_json(ds: xr.Dataset, ship_length_m: float | None = None) -> dict:
    """A compact, plain-JSON summary of a wave dataset that a web client can plot.

    Arrays over frequency and heading are nested lists indexed ``[heading][omega]``, in the
    order of ``headings_deg`` and ``omega_rad_s``; units are in the keys' suffixes; non-finite
    numbers become ``null``.

    Parameters
    ----------
    ds : xarray.Dataset
        From :func:`wave_dataset` (or :func:`load_netcdf`).
    ship_length_m : float, optional
        Length to scale the wavelengths by; default the dataset's ``ship_length_m``
        attribute; without either ``wavelength_over_length`` is null.

    Returns
    -------
    dict
        ``omega_rad_s``, ``period_s``, ``headings_deg``, ``wavelength_m`` and
        ``wavelength_over_length`` (``[heading][omega]``), ``dofs``, ``bodies``; per mode in
        ``hydrodynamics``: ``added_mass_kg`` / ``added_mass_kg_m2`` and
        ``radiation_damping_kg_s`` / ``radiation_damping_kg_m2_s`` (diagonal terms, against
        ``omega``), ``excitation_amplitude_n_per_m`` / ``excitation_amplitude_n_m_per_m`` and
        ``excitation_phase_deg``; per mode in ``rao`` (null without motions): ``free``,
        ``amplitude_m_per_m`` (translations) or ``amplitude_deg_per_m`` (rotations) and
        ``phase_deg`` (the lag of the motion behind the wave crest at the origin); plus the
        run's ``method``, ``water_depth_m`` (null in deep water), ``speed_m_s``,
        ``rho_kg_m3``, ``gravity_m_s2``.
    """
    if not isinstance(ds, xr.Dataset):
        raise InputError("ds", "must be an xarray.Dataset")
    for name in ("added_mass", "radiation_damping", "excitation_force"):
        if name not in ds:
            raise InputError("ds", f"has no variable {name!r}: make it with wave_dataset")
    length = ship_length_m if ship_length_m is not None else ds.attrs.get("ship_length_m")
    length = None if length is None else positive(length, "ship_length_m")
    dofs = [str(d) for d in ds["radiating_dof"].values]
    wavelength = ds["wavelength"].transpose("heading", "omega").values
    out = {
        "schema": "ukc.panel.wave_summary/1",
        "method": str(ds.attrs.get("method", "")),
        "water_depth_m": _attr_number(ds, "water_depth_m"),
        "speed_m_s": _attr_number(ds, "speed_m_s"),
        "rho_kg_m3": _attr_number(ds, "rho_kg_m3"),
        "gravity_m_s2": _attr_number(ds, "gravity_m_s2"),
        "ship_length_m": length,
        "bodies": [str(b) for b in ds["body"].values],
        "dofs": dofs,
        "omega_rad_s": _finite(ds["omega"].values),
        "period_s": _finite(ds["period"].values),
        "headings_deg": _finite(ds["wave_direction"].values),
        "wavelength_m": _finite(wavelength),
        "wavelength_over_length": None if length is None else _finite(wavelength / length),
    }
    added = ds["added_mass"].transpose("omega", "influenced_dof", "radiating_dof").values
    damping = ds["radiation_damping"].transpose("omega", "influenced_dof", "radiating_dof").values
    excitation = ds["excitation_force"].sel(influenced_dof=dofs) \
        .transpose("heading", "omega", "influenced_dof").values
    hydro = {}
    for i, dof in enumerate(dofs):
        rotation = dof.rsplit("__", 1)[-1] in _ROTATIONS
        hydro[dof] = {
            "added_mass_kg_m2" if rotation else "added_mass_kg": _finite(added[:, i, i]),
            "radiation_damping_kg_m2_s" if rotation else "radiation_damping_kg_s":
                _finite(damping[:, i, i]),
            "excitation_amplitude_n_m_per_m" if rotation else "excitation_amplitude_n_per_m":
                _finite(np.abs(excitation[:, :, i])),
            "excitation_phase_deg": _finite(np.degrees(np.angle(excitation[:, :, i]))),
        }
    out["hydrodynamics"] = hydro
    if "RAO" in ds:
        rao = ds["RAO"].transpose("heading", "omega", "radiating_dof").values
        free = ds["free"].values if "free" in ds else np.ones(len(dofs), dtype=np.int8)
        bodies = [str(b) for b in ds["body"].values]
        motions = {}
        for j, dof in enumerate(dofs):
            mode = dof.rsplit("__", 1)[-1]
            rotation = mode in _ROTATIONS
            amplitude = np.abs(rao[:, :, j])
            entry = {"body": bodies[j // 6], "mode": mode, "free": bool(free[j])}
            if rotation:
                entry["amplitude_deg_per_m"] = _finite(np.degrees(amplitude))
            else:
                entry["amplitude_m_per_m"] = _finite(amplitude)
            entry["phase_deg"] = _finite(np.where(amplitude > 0.0,
                                                  np.degrees(np.angle(rao[:, :, j])), 0.0))
            motions[dof] = entry
        out["rao"] = motions
    else:
        out["rao"] = None
    return out


__all__ = ["CONVENTIONS", "load_netcdf", "save_netcdf", "summary_json", "wave_dataset"]
