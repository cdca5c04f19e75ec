"""Plots of an encounter: LCF sinkage, trim, bow and stern sinkage of both ships against the
longitudinal separation ``x_cc`` (as in Gourlay 2009, figures 3-5 and 7-15); of a panel wave run:
its RAOs and its wave pattern; PNG or SVG."""

from __future__ import annotations

import io
import math

import matplotlib
import numpy as np

matplotlib.use("Agg")

from matplotlib.figure import Figure  # noqa: E402

from solver.constants import m_s_to_knots  # noqa: E402

PANELS = (("sinkage_lcf_m", "LCF sinkage (m, down)"), ("trim_deg", "trim (deg, bow-down)"),
          ("bow_sinkage_m", "bow sinkage (m, down)"),
          ("stern_sinkage_m", "stern sinkage (m, down)"))
FORMATS = {"png": "image/png", "svg": "image/svg+xml"}


def encounter_figure(answer: dict) -> Figure:
    """A 2 x 2 figure of the histories in ``answer`` (the JSON answer of an encounter)."""
    figure = Figure(figsize=(11, 7.5), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for ax, (key, _) in zip(axes.ravel(), PANELS, strict=True):
        for index, ship in enumerate(answer["ships"]):
            history = ship["history"]
            name = ship.get("name") or ("ship" if index == 0 else "other")
            line, = ax.plot(history["x_cc_m"], history[key], label=f"{name} ({ship['hull_name']}, "
                            f"{ship['speed_kn']:g} kn)")
            if key == "trim_deg":
                for which in ("bow_down", "stern_down"):
                    peak = ship["peak"]["trim_deg"][which]
                    ax.plot(peak["x_cc_m"], peak["value_deg"], "o", color=line.get_color())
            else:
                peak = ship["peak"][key]
                ax.plot(peak["x_cc_m"], peak["value_m"], "o", color=line.get_color())
    _decorate(figure, axes, answer, f" ({answer['channel']})")
    return figure


def _decorate(figure: Figure, axes, answer: dict, title_end: str) -> None:
    """Labels, grid, the x_cc window (approach on the left) and the title of a 2 x 2 figure."""
    for ax, (_, label) in zip(axes.ravel(), PANELS, strict=True):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    span = _interesting_span(answer)
    for ax in axes[1]:
        ax.set_xlabel("x_cc (m): approaching > 0 > departing")
    axes[0, 0].set_xlim(span, -span)
    axes[0, 0].legend(loc="best", fontsize="small")
    kind = answer["kind"].replace("_", "-")
    figure.suptitle(f"{kind} encounter, {answer['separation_m']:g} m apart, depth "
                    f"{answer['depth_m']:g} m{title_end}")


def _interesting_span(answer: dict) -> float:
    """Half-width of the x_cc window shown: three ship lengths or the separation scale."""
    lengths = [abs(s["bow_x_m"] - s["stern_x_m"]) for s in answer["ships"]]
    return max(1.5 * sum(lengths), 3.0 * answer["separation_m"])


def render(figure: Figure, fmt: str = "png") -> bytes:
    """The figure as PNG or SVG bytes."""
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}")
    buffer = io.BytesIO()
    figure.savefig(buffer, format=fmt, dpi=110)
    return buffer.getvalue()


def comparison_figure(panel: dict, slender: dict) -> Figure:
    """The histories of a panel run (solid) over the slender-body ones (dashed), 2 x 2."""
    figure = Figure(figsize=(11, 7.5), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for ax, (key, _) in zip(axes.ravel(), PANELS, strict=True):
        for index, (p, s) in enumerate(zip(panel["ships"], slender["ships"], strict=True)):
            name = p.get("name") or ("ship" if index == 0 else "other")
            line, = ax.plot(p["history"]["x_cc_m"], p["history"][key],
                            label=f"{name}: 3-D panel")
            ax.plot(s["history"]["x_cc_m"], s["history"][key], "--", color=line.get_color(),
                    label=f"{name}: slender body")
    _decorate(figure, axes, panel, ": 3-D panel method against slender-body theory")
    return figure


RAO_MODES = ("heave", "roll", "pitch")


def rao_figure(summary: dict) -> Figure:
    """RAO amplitudes of heave, roll and pitch of every ship against lambda / L, one line per
    heading (the JSON summary of a wave run, :func:`solver.panel.dataset.summary_json`)."""
    rao = summary["rao"]
    bodies = list(dict.fromkeys(entry["body"] for entry in rao.values()))
    figure = Figure(figsize=(4.2 * len(RAO_MODES), 3.4 * len(bodies)), layout="constrained")
    axes = figure.subplots(len(bodies), len(RAO_MODES), squeeze=False)
    x = summary.get("wavelength_over_length") or summary["wavelength_m"]
    for row, body in enumerate(bodies):
        for col, mode in enumerate(RAO_MODES):
            ax = axes[row][col]
            entry = next((e for e in rao.values() if e["body"] == body and e["mode"] == mode),
                         None)
            unit = "m/m" if mode == "heave" else "deg/m"
            if entry is not None:
                values = entry.get("amplitude_m_per_m") or entry.get("amplitude_deg_per_m")
                for heading, series in zip(summary["headings_deg"], values, strict=True):
                    xs = x[list(summary["headings_deg"]).index(heading)] if isinstance(
                        x[0], list) else x
                    ax.plot(xs, series, "o-", markersize=3, label=f"{heading:g} deg")
                if not entry.get("free", True):
                    ax.text(0.5, 0.5, "restrained", transform=ax.transAxes, ha="center",
                            color="0.5")
            ax.set_title(f"{body}: {mode}", fontsize="medium")
            ax.set_ylabel(f"RAO ({unit})")
            ax.set_xlabel("wavelength / L" if summary.get("wavelength_over_length")
                          else "wavelength (m)")
            ax.grid(True, alpha=0.3)
    axes[0][0].legend(fontsize="small", title="heading")
    speed = summary.get("speed_m_s") or 0.0
    at = "zero speed" if not speed else f"{m_s_to_knots(speed):.3g} kn, against wavelength"
    figure.suptitle(f"Response amplitude operators (3-D panel method, {at})")
    return figure


def wave_pattern_figure(view: dict) -> Figure:
    """Filled contours of ``Re(zeta) / zeta_a`` around the ships, waterlines drawn.

    ``view`` is one (heading, frequency) of a wave run
    (:func:`app.services.panel_waves.pattern_view`): the snapshot at ``t = 0`` of the total
    wave (incident, diffracted, radiated) per unit wave amplitude; blank inside the
    waterplanes and beyond the control surface.
    """
    field = view["field"]
    x_min, x_max, y_min, y_max = field["extent_m"]
    rows, cols = field["shape"]
    real = np.array([[np.nan if v is None else v for v in row] for row in field["real"]],
                    dtype=float)
    x = np.linspace(x_min, x_max, cols)
    y = np.linspace(y_min, y_max, rows)
    figure = Figure(figsize=(8.0, 7.2), layout="constrained")
    ax = figure.subplots()
    finite = np.isfinite(real)
    # a symmetric scale that a stray value next to a waterline does not flatten
    top = float(np.percentile(np.abs(real[finite]), 99.5)) if finite.any() else 1.0
    top = top if top > 0.0 else 1.0
    levels = np.linspace(-top, top, 25)
    filled = ax.contourf(x, y, np.ma.masked_invalid(real), levels=levels, cmap="RdBu_r",
                         extend="both")
    figure.colorbar(filled, ax=ax, shrink=0.85, label="Re(zeta) / zeta_a")
    for line in view["waterlines_m"]:
        polygon = np.array(line + line[:1], dtype=float)
        ax.fill(polygon[:, 0], polygon[:, 1], color="0.75", zorder=3)
        ax.plot(polygon[:, 0], polygon[:, 1], color="k", linewidth=1.0, zorder=4)
    # the incident wave's direction of travel, from the upper left corner
    beta = math.radians(view["heading_deg"])
    span = max(x_max - x_min, y_max - y_min)
    start = (x_min + 0.12 * span, y_max - 0.12 * span)
    ax.annotate("", xy=(start[0] + 0.08 * span * math.cos(beta),
                        start[1] + 0.08 * span * math.sin(beta)), xytext=start,
                arrowprops={"arrowstyle": "->", "color": "k", "linewidth": 1.5})
    ax.text(start[0] - 0.03 * span * math.cos(beta), start[1] - 0.03 * span * math.sin(beta),
            "waves", ha="center", va="center", fontsize="small")
    ax.set_aspect("equal")
    ax.set_xlim(x_min, x_max)
    ax.set_ylim(y_min, y_max)
    ax.set_xlabel("x (m, forward)")
    ax.set_ylabel("y (m, to port)")
    ratio = view.get("wavelength_over_length")
    wave = f"lambda/L {ratio:.3g}" if ratio is not None else \
        f"lambda {view['wavelength_m']:.3g} m"
    speed = view.get("speed_kn") or 0.0
    encounter = view.get("encounter_omega_rad_s")
    ax.set_title(f"Wave pattern Re(zeta)/zeta_a: {speed:g} kn, heading "
                 f"{view['heading_deg']:g} deg, {wave}, tau {view.get('tau') or 0.0:.3f}\n"
                 f"omega_0 {view['omega_rad_s']:.4g} rad/s"
                 + ("" if encounter is None or not speed else
                    f", omega_e {encounter:.4g} rad/s"), fontsize="medium")
    return figure


TERM_ORDER = ("fresh_water", "squat", "heel", "wave_motion")


def transit_figure(answer: dict) -> Figure:
    """A transit: the net UKC at each route point with the allowances stacked on it (up to
    the gross clearance under the static draft) and the policy's requirement; below, the
    window's margin over the departure time (or, for one departure, the water level met along
    the route)."""
    departure = answer["departure"]
    points = departure["points"]
    chainage = np.array([p["chainage_m"] for p in points]) / 1000.0
    net = np.array([p["net_ukc_m"] for p in points])
    terms = sorted({t for p in points for t in p["allowances"]},
                   key=lambda t: (TERM_ORDER.index(t) if t in TERM_ORDER else 99, t))
    figure = Figure(figsize=(11, 7.5), layout="constrained")
    top, bottom = figure.subplots(2, 1)
    spacing = np.diff(chainage).min() if chainage.size > 1 else 1.0
    width = 0.6 * spacing
    colours = ["tab:red" if p["verdict"] != "go" else "tab:blue" for p in points]
    top.bar(chainage, np.maximum(net, 0.0), width=width, color=colours, alpha=0.45,
            label="net UKC")
    base = np.maximum(net, 0.0)
    for term in terms:
        values = np.array([p["allowances"].get(term, 0.0) for p in points])
        if not values.any():
            continue
        top.bar(chainage, values, width=width, bottom=base, alpha=0.8, label=term)
        base = base + values
    required = answer["required_net_ukc_m"]
    top.axhline(required, color="red", ls="--", lw=1.2, label=f"required {required:.2f} m")
    top.set_xlabel("chainage (km)")
    top.set_ylabel("clearance (m)")
    top.grid(True, alpha=0.3)
    top.legend(loc="upper right", fontsize="small", ncol=3)
    top.set_title(f"departure {departure['departure']}: {departure['verdict'].upper()}, "
                  f"margin {departure['margin_m']:+.2f} m at {departure['limiting']['name']}")
    window = answer.get("window")
    if window:
        from datetime import datetime

        times = [datetime.fromisoformat(d["time"].replace("Z", "+00:00"))
                 for d in window["departures"]]
        margins = np.array([d["margin_m"] for d in window["departures"]])
        bottom.plot(times, margins, color="black", lw=1.2)
        bottom.fill_between(times, margins, 0.0, where=margins >= 0.0, color="tab:green",
                            alpha=0.4, label="departures that pass")
        bottom.fill_between(times, margins, 0.0, where=margins < 0.0, color="tab:red",
                            alpha=0.3, label="no-go")
        bottom.axhline(0.0, color="grey", lw=0.8)
        bottom.set_xlabel("departure (UTC)")
        bottom.set_ylabel("least margin (m)")
        bottom.legend(loc="best", fontsize="small")
        latest = window.get("latest_departure", "none")
        bottom.set_title(f"tidal window: latest safe departure {latest}")
        bottom.tick_params(axis="x", labelrotation=25)
    else:
        bottom.plot(chainage, [p["water_level_m"] for p in points], marker="o")
        bottom.set_xlabel("chainage (km)")
        bottom.set_ylabel("water level met (m above CD)")
    bottom.grid(True, alpha=0.3)
    figure.suptitle(f"{answer.get('ship_name') or 'ship'}: transit of "
                    f"{answer['route_length_m'] / 1000.0:.1f} km in "
                    f"{answer['passage_s'] / 60.0:.0f} min ({answer['policy']})")
    return figure
