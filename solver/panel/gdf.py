"""WAMIT low-order geometric data files (GDF): read and write panel meshes.

The format (WAMIT User Manual, section 6.1, "the geometric data file"), free-format text:

    line 1   a header (any text)
    line 2   ULEN GRAV      the length scale of the file's coordinates and gravity
    line 3   ISX ISY        symmetry flags: 1 when x = 0 (y = 0) is a plane of symmetry
    line 4   NPAN           the number of panels described
    then     NPAN x 4 vertices, (x, y, z) each, 12 numbers per panel in any line layout

Vertices run counter-clockwise seen from the fluid, so the right-hand rule gives the normal
out of the body into the fluid -- the convention of :class:`solver.panel.mesh.PanelMesh`,
kept as it is; a triangle repeats a vertex.  With a symmetry flag only one half (one
quadrant for both) of the surface is given: :func:`read_gdf` adds the mirror images
(``x -> -x`` for ISX, ``y -> -y`` for ISY, with the vertex order reversed to keep the normals
outward).  Coordinates are dimensional in the file's unit; ``ULEN`` only makes WAMIT's
outputs dimensionless and is returned, not applied.  Panels lying in a plane of symmetry
(which WAMIT forbids) are refused.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from solver.constants import GRAVITY_M_S2
from solver.errors import InputError
from solver.panel.mesh import PanelMesh
from solver.validation import is_number


@dataclass(frozen=True)
class GdfFile:
    """A GDF file's content.

    Attributes
    ----------
    mesh : PanelMesh
        The full surface (symmetries expanded).
    ulen : float
        WAMIT's length scale ``ULEN`` from the file.
    gravity : float
        ``GRAV`` from the file, m/s^2 (in the file's units).
    symmetry_x, symmetry_y : bool
        The file's ISX and ISY flags (already expanded in :attr:`mesh`).
    header : str
        The first line.
    """

    mesh: PanelMesh
    ulen: float
    gravity: float
    symmetry_x: bool
    symmetry_y: bool
    header: str


def read_gdf(source, name: str | None = None) -> GdfFile:
    """Read a low-order WAMIT GDF file, expanding its symmetry planes.

    Parameters
    ----------
    source : str, os.PathLike, bytes or str content
        A path, or the file's content (``bytes``, or a ``str`` containing a line break).
    name : str, optional
        Name of the mesh; default the file's stem (or ``"gdf"``).

    Returns
    -------
    GdfFile

    Raises
    ------
    InputError
        ``field = "gdf"`` for a malformed file: too short a header, flags other than 0 or 1,
        fewer numbers than ``NPAN`` panels need, a value that is not a number.
    """
    text, stem = _text_of(source)
    lines = text.splitlines()
    if len(lines) < 4:
        raise InputError("gdf", f"needs a 4-line header (header, ULEN GRAV, ISX ISY, NPAN); "
                         f"the file has {len(lines)} lines")
    try:
        ulen, gravity = (float(v) for v in lines[1].split()[:2])
        isx, isy = (int(float(v)) for v in lines[2].split()[:2])
        n_panels = int(float(lines[3].split()[0]))
    except (ValueError, IndexError):
        raise InputError("gdf", "lines 2-4 must hold 'ULEN GRAV', 'ISX ISY' and 'NPAN'"
                         ) from None
    if isx not in (0, 1) or isy not in (0, 1):
        raise InputError("gdf", f"the symmetry flags ISX, ISY must be 0 or 1 (got {isx}, {isy})")
    if n_panels < 1:
        raise InputError("gdf", f"NPAN must be at least 1 (got {n_panels})")
    tokens = " ".join(lines[4:]).split()
    needed = 12 * n_panels
    if len(tokens) < needed:
        raise InputError("gdf", f"NPAN = {n_panels} panels need {needed} coordinates; the file "
                         f"has {len(tokens)}")
    try:
        corners = np.array(tokens[:needed], dtype=float).reshape(n_panels, 4, 3)
    except ValueError:
        bad = next(t for t in tokens[:needed] if not is_number(t))
        raise InputError("gdf", f"the coordinate {bad!r} is not a number") from None
    if not np.isfinite(corners).all():
        raise InputError("gdf", "the coordinates must be finite")
    for flag, axis, plane in ((isx, 0, "x = 0"), (isy, 1, "y = 0")):
        if flag:
            in_plane = np.flatnonzero((np.abs(corners[:, :, axis]) <= 1e-12 *
                                       max(np.abs(corners).max(), 1e-300)).all(axis=1))
            if in_plane.size:
                raise InputError("gdf", f"panel {in_plane[0] + 1} lies in the plane of symmetry "
                                 f"{plane}")
            mirror = corners[:, ::-1].copy()
            mirror[:, :, axis] *= -1.0
            corners = np.concatenate([corners, mirror + 0.0])
    tolerance = 1e-9 * max(float(np.ptp(corners.reshape(-1, 3), axis=0).max()), 1e-300)
    mesh = PanelMesh.from_panels(corners, name=name or stem or "gdf", tolerance_m=tolerance)
    return GdfFile(mesh, ulen, gravity, bool(isx), bool(isy), lines[0].rstrip())


def write_gdf(mesh: PanelMesh, path=None, *, ulen: float = 1.0, gravity: float = GRAVITY_M_S2,
              header: str | None = None) -> str:
    """Write a mesh as a low-order GDF file (no symmetry flags).

    Parameters
    ----------
    mesh : PanelMesh
    path : str or os.PathLike, optional
        File to write; the text is returned in any case.
    ulen, gravity : float
        WAMIT's ``ULEN`` and ``GRAV``.
    header : str, optional
        First line; default names the mesh.

    Returns
    -------
    str
        The file's content: coordinates with 17 significant digits (exact round trip).
    """
    if not isinstance(mesh, PanelMesh):
        raise InputError("mesh", "must be a PanelMesh")
    first = header if header is not None else f"{mesh.name} -- written by solver.panel.gdf"
    if "\n" in first or "\r" in first:
        raise InputError("header", "must be a single line")
    rows = mesh.corners.reshape(-1, 3)
    body = "\n".join(f"{x:.17g} {y:.17g} {z:.17g}" for x, y, z in rows.tolist())
    text = (f"{first}\n{float(ulen):.17g} {float(gravity):.17g}   ULEN GRAV\n"
            f"0 0   ISX ISY\n{mesh.n_panels}\n{body}\n")
    if path is not None:
        Path(path).write_text(text)
    return text


def _text_of(source) -> tuple[str, str]:
    if isinstance(source, bytes | bytearray):
        return bytes(source).decode("latin-1"), ""
    if isinstance(source, str) and ("\n" in source or "\r" in source):
        return source, ""
    if isinstance(source, str | os.PathLike):
        path = Path(source)
        return path.read_text(encoding="latin-1"), path.stem
    raise InputError("gdf", f"must be a path or the file's content (got {type(source).__name__})")


