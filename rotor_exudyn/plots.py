"""Plots of rotor_exudyn results.

Every function takes result dataclasses and an optional ``ax`` (or ``axes``), draws with
matplotlib's object-oriented API on the Agg canvas (no pyplot state, no ``show()``), and returns
the figure. Axis labels carry their units in brackets. Any plot of synthetic data says
**SYNTHETIC** in its title.

Flight-case plots (airloads-catalogue style)
--------------------------------------------
Airloads are shown as M^2 c_n, M^2 c_c and M^2 c_m, with c_n = F_n / (rho (M a)^2 c / 2),
c_m = M' / (rho (M a)^2 c^2 / 2) and M = (Omega r + V sin psi) / a the local Mach number of the
section: the factor M^2 cancels, so M^2 c_n = F_n / (rho a^2 c / 2) is finite even where M -> 0
inside the reversed-flow circle, and it is proportional to the force per unit span, which is why
flight-test airload catalogues plot it.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from rotor_exudyn.airloads import (
    CHORD,
    MOMENT,
    NORMAL,
    AirloadField,
    DamperForce,
    FlightCase,
    FlightCaseSpec,
    Provenance,
)

COEFFICIENT_LABELS = {NORMAL: "M$^2$c$_n$", CHORD: "M$^2$c$_c$", MOMENT: "M$^2$c$_m$"}
COMPONENT_NAMES = {NORMAL: "normal force", CHORD: "chord force", MOMENT: "pitching moment"}
FILE_STEMS = {NORMAL: "normal", CHORD: "chord", MOMENT: "moment"}
CURVE_AZIMUTHS = 361
DEFAULT_HARMONICS = (1, 2, 3, 4, 5)


def title_for(text: str, provenance: Provenance) -> str:
    """A plot title, prefixed with 'SYNTHETIC' when the data are synthetic."""
    if provenance.is_synthetic:
        return f"SYNTHETIC (not flight data) - {text}"
    return f"{text} [{provenance.kind}]"


def coefficient_scale(spec: FlightCaseSpec, component: int) -> float:
    """Divisor taking a load per unit span to its M^2 c coefficient, rho a^2 c / 2 (x c for M)."""
    scale = spec.coefficient_scale_N_per_m
    return scale * spec.rotor.chord_m if component == MOMENT else scale


def plot_airloads_vs_azimuth(case: FlightCase, field: AirloadField, component: int = NORMAL,
                             axes=None) -> Figure:
    """One panel per station: the file's samples and the Fourier field vs azimuth, as M^2 c.

    Parameters
    ----------
    case : FlightCase
    field : AirloadField
        The field built from ``case.airloads`` (its harmonics give the curves).
    component : int
        NORMAL, CHORD or MOMENT.
    axes : sequence of Axes, optional
        One per station; a grid of three columns is created by default.
    """
    stations = field.stations_m
    if axes is None:
        rows = math.ceil(stations.size / 3)
        fig = new_figure((11.0, 2.6 * rows + 0.8))
        axes = np.atleast_1d(fig.subplots(rows, 3, sharex=True)).ravel()
        for unused in axes[stations.size:]:
            unused.set_visible(False)
    else:
        axes = np.atleast_1d(axes).ravel()
        fig = axes[0].figure
    scale = coefficient_scale(case.spec, component)
    psi_curve = np.linspace(0.0, 2.0 * np.pi, CURVE_AZIMUTHS)
    curves = field.station_values(psi_curve)[component] / scale
    samples = case.airloads.stacked()[component] / scale
    psi_samples = np.degrees(case.airloads.psi_rad)
    for i, ax in enumerate(axes[:stations.size]):
        ax.plot(np.degrees(psi_curve), curves[i], "-", color="C0", lw=1.2,
                label=f"Fourier, {field.series.n_harmonics} harmonics")
        ax.plot(psi_samples, samples[:, i], ".", color="k", ms=3, label="file samples")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_title(f"r/R = {stations[i] / case.spec.rotor.radius_m:.3f}", fontsize=9)
        ax.set_xlim(0.0, 360.0)
        ax.set_xticks(np.arange(0, 361, 90))
        ax.set_ylabel(f"{COEFFICIENT_LABELS[component]} [-]")
        ax.set_xlabel("azimuth psi [deg]")
    axes[0].legend(fontsize=7)
    fig.suptitle(title_for(f"{case.spec.name}\n{COMPONENT_NAMES[component]} vs azimuth",
                           field.provenance), fontsize=10)
    return fig


def plot_harmonics_vs_radius(case: FlightCase, field: AirloadField, component: int = NORMAL,
                             harmonics=DEFAULT_HARMONICS, ax=None) -> Figure:
    """Radial distribution of the harmonic amplitudes A_n (n/rev) of one component, as M^2 c."""
    fig, ax = figure_and_axes(ax, (7.0, 4.5))
    table = field.harmonics(component)
    scale = coefficient_scale(case.spec, component)
    r_over_R = table.r_m / case.spec.rotor.radius_m
    for n in harmonics:
        if n <= field.series.n_harmonics:
            ax.plot(r_over_R, table.amplitude[:, n] / scale, "o-", ms=4, label=f"{n}/rev")
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel("r/R [-]")
    ax.set_ylabel(f"amplitude of {COEFFICIENT_LABELS[component]} [-]")
    ax.legend(fontsize=8)
    ax.set_title(title_for(f"{case.spec.name}\n{COMPONENT_NAMES[component]} harmonics",
                           field.provenance), fontsize=9)
    return fig


def plot_damper_force(case: FlightCase, damper: DamperForce, ax=None) -> Figure:
    """Lag-damper force (+ tension) vs azimuth: samples and the Fourier series."""
    fig, ax = figure_and_axes(ax, (7.0, 4.0))
    psi = np.linspace(0.0, 2.0 * np.pi, CURVE_AZIMUTHS)
    series = damper.series()
    ax.plot(np.degrees(psi), series.evaluate(psi) / 1e3, "-", color="C1", lw=1.0,
            label=f"Fourier, {series.n_harmonics} harmonics")
    ax.plot(np.degrees(damper.psi_rad), damper.force_N / 1e3, ".", color="k", ms=2,
            label="file samples")
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.set_xlim(0.0, 360.0)
    ax.set_xticks(np.arange(0, 361, 45))
    ax.set_xlabel("azimuth psi [deg]")
    ax.set_ylabel("damper force, + tension [kN]")
    ax.legend(fontsize=8)
    ax.set_title(title_for(f"{case.spec.name}\nlag-damper force", damper.provenance), fontsize=9)
    return fig


def write_flight_case_plots(case: FlightCase, field: AirloadField,
                            out_dir: str | Path) -> list[Path]:
    """All flight-case plots as PNG files in ``out_dir``; returns their paths."""
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    figures = []
    for component in (NORMAL, CHORD, MOMENT):
        stem = FILE_STEMS[component]
        figures.append((f"airloads_{stem}_vs_azimuth.png",
                        plot_airloads_vs_azimuth(case, field, component)))
        figures.append((f"airloads_{stem}_harmonics.png",
                        plot_harmonics_vs_radius(case, field, component)))
    figures.append(("damper_force.png", plot_damper_force(case, case.damper)))
    paths = []
    for name, fig in figures:
        fig.savefig(folder / name, dpi=110)
        paths.append(folder / name)
    return paths


def new_figure(size: tuple[float, float], layout: str | None = "constrained") -> Figure:
    """A figure on the Agg canvas: no pyplot state, nothing shown."""
    fig = Figure(figsize=size, layout=layout)
    FigureCanvasAgg(fig)
    return fig


def figure_and_axes(ax, size: tuple[float, float], layout: str | None = "constrained"):
    """(figure, axis): the caller's ``ax``, or a new figure with one axis."""
    if ax is not None:
        return ax.figure, ax
    fig = new_figure(size, layout)
    return fig, fig.add_subplot()


def figure_and_panels(axes, count: int, size: tuple[float, float], rows: int = 1, columns: int | None = None,
                      layout: str | None = "constrained", **grid):
    """(figure, flat list of ``count`` axes): the caller's ``axes`` (any array of them), or a new
    rows x columns grid."""
    if axes is not None:
        axes = list(np.ravel(axes))
        if len(axes) < count:
            raise ValueError(f"need {count} axes, got {len(axes)}")
        return axes[0].figure, axes
    fig = new_figure(size, layout)
    return fig, list(fig.subplots(rows, columns or count, squeeze=False, **grid).ravel())


# ------------------------------------------------------------------------------------------------
# Blade structural loads (paper Figs. 7-12 and 14-17); any formulation's ``BladeLoads``
# ------------------------------------------------------------------------------------------------

MOMENT_KINDS = {
    "flap_moment_Nm": "flap bending moment",
    "chord_moment_Nm": "chord bending moment",
    "torsion_Nm": "torsion moment",
}


# The harmonic convention, printed on every harmonics figure (docs/conventions.md).
PHASE_CONVENTION = "f($\\psi$) = A$_0$ + $\\Sigma$ A$_n$ cos(n$\\psi$ + $\\phi_n$)"
# Harmonics shown for every moment (the same range for flap, chord and torsion).
MOMENT_HARMONICS = (1, 2, 3, 4, 5)


def plot_root_angles(loads, title: str, axes=None) -> Figure:
    """Root flap, lag and pitch angles vs azimuth (paper Figs. 7 and 14), steady value removed and
    stated in each panel's title. ``axes``: three axes to draw on."""
    fig, axes = figure_and_panels(axes, 3, (11, 3.6))
    psi = np.degrees(loads.psi_rad)
    for ax, (values, name) in zip(axes, ((loads.root_flap_rad, "root flap"), (loads.root_lag_rad, "root lag"),
                                         (loads.root_pitch_rad, "root pitch"))):
        degrees = np.degrees(values)
        ax.plot(psi, degrees - degrees.mean())
        ax.set_title(f"{name}, steady {degrees.mean():.2f} deg", fontsize=9)
        ax.set_xlabel("azimuth psi [deg]")
        ax.set_ylabel(f"{name}, steady removed [deg]")
        ax.set_xticks(range(0, 361, 90))
        ax.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    return fig


def plot_moment_waveforms(loads, kind: str, title: str, axes=None) -> Figure:
    """One moment at every station vs azimuth, steady value removed and stated in each panel's
    title (paper Figs. 8, 10, 12a). ``axes``: one axis per station."""
    values = getattr(loads, kind)
    count = len(loads.station_r_over_R)
    columns = 3
    rows = math.ceil(count / columns)
    fig, axes = figure_and_panels(axes, count, (11, 2.7 * rows), rows, columns, sharex=True)
    psi = np.degrees(loads.psi_rad)
    for ax, r, row in zip(axes, loads.station_r_over_R, values):
        ax.plot(psi, row - row.mean())
        ax.set_title(f"{100 * r:.1f} % R, steady {row.mean():.0f} N m", fontsize=9)
        ax.set_ylabel("steady removed [N m]", fontsize=8)
        ax.set_xticks(range(0, 361, 90))
        ax.grid(alpha=0.3)
    for ax in axes[count:]:
        ax.set_visible(False)
    for ax in axes[count - min(columns, count):count]:
        ax.set_xlabel("azimuth psi [deg]")
    fig.suptitle(f"{title}\n{MOMENT_KINDS[kind]} [N m] at every station, steady removed", fontsize=9)
    return fig


def plot_moment_harmonics(loads, kind: str, title: str, orders=MOMENT_HARMONICS, axes=None) -> Figure:
    """Amplitude and phase of the 1-5/rev harmonics vs radius (paper Figs. 9 and 11), phases
    unwrapped along the span, the phase convention on the figure. ``axes``: two axes."""
    from rotor_exudyn.analysis.harmonics import harmonics

    fig, (amplitude_ax, phase_ax) = figure_and_panels(axes, 2, (10, 4.2))
    values = getattr(loads, kind)
    tables = [harmonics(row, max(orders)) for row in values]
    r = loads.station_r_over_R
    for n in orders:
        amplitude_ax.plot(r, [t.amplitude[n] for t in tables], "-o", ms=3, label=f"{n}/rev")
        phase = np.degrees(np.unwrap([t.phase_rad[n] for t in tables]))
        phase_ax.plot(r, phase, "-o", ms=3)
    amplitude_ax.set_ylabel("amplitude $A_n$ [N m]")
    phase_ax.set_ylabel("phase $\\phi_n$, unwrapped along the span [deg]")
    for ax in (amplitude_ax, phase_ax):
        ax.set_xlabel("r/R [-]")
        ax.grid(alpha=0.3)
    handles, labels = amplitude_ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=len(orders), fontsize=8)
    fig.suptitle(f"{title}\n{MOMENT_KINDS[kind]} harmonics, {PHASE_CONVENTION}", fontsize=9)
    return fig


def plot_pitch_link(loads, title: str, axes=None) -> Figure:
    """Pitch-link load waveform (steady removed) and its 1-10/rev amplitudes (paper Figs. 12b-c,
    17c-d), the steady value in the title. ``axes``: two axes."""
    from rotor_exudyn.analysis.harmonics import harmonics

    fig, (wave_ax, bar_ax) = figure_and_panels(axes, 2, (10, 3.9))
    load = loads.pitch_link_N
    h = harmonics(load, 10)
    wave_ax.plot(np.degrees(loads.psi_rad), load - load.mean())
    wave_ax.set_title(f"steady {h.steady:.0f} N, peak to peak {np.ptp(load):.0f} N", fontsize=9)
    wave_ax.set_xlabel("azimuth psi [deg]")
    wave_ax.set_ylabel("pitch-link load, steady removed [N]")
    wave_ax.set_xticks(range(0, 361, 90))
    wave_ax.grid(alpha=0.3)
    bar_ax.bar(h.orders[1:], h.amplitude[1:])
    bar_ax.set_title(PHASE_CONVENTION, fontsize=9)
    bar_ax.set_xlabel("harmonic n [per rev]")
    bar_ax.set_ylabel("amplitude $A_n$ [N]")
    bar_ax.set_xticks(h.orders[1:])
    bar_ax.grid(alpha=0.3, axis="y")
    fig.suptitle(f"{title}\npitch-link load (tension +)", fontsize=9)
    return fig


def plot_servo_loads(servo, title: str, axes=None) -> Figure:
    """Servo-load waveforms (steady removed; steady values in the title) and their 1-12/rev
    amplitudes, the four-bladed rotor's 4, 8 and 12/rev marked (paper Fig. 23). ``servo``: a
    ``ServoLoads``; ``axes``: two axes."""
    from rotor_exudyn.analysis.servo_loads import SERVOS

    fig, (wave_ax, bar_ax) = figure_and_panels(axes, 2, (10, 3.9))
    psi = np.degrees(servo.psi_rad)
    harmonics = servo.harmonics()
    width = 0.27
    for s, name in enumerate(SERVOS):
        load = servo.loads_N[:, s]
        wave_ax.plot(psi, load - load.mean(), label=f"{name} (steady {load.mean():.0f} N)")
        h = harmonics[name]
        bar_ax.bar(h.orders[1:] + (s - 1) * width, h.amplitude[1:], width, label=name)
    for n in (4, 8, 12):
        bar_ax.axvspan(n - 0.5, n + 0.5, color="0.9", zorder=0)
    wave_ax.set_xlabel("azimuth of blade 1 psi [deg]")
    wave_ax.set_ylabel("servo load, steady removed [N]")
    wave_ax.set_xticks(range(0, 361, 90))
    wave_ax.grid(alpha=0.3)
    wave_ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.18), ncol=3, frameon=False)
    bar_ax.set_title(f"{PHASE_CONVENTION}; 4, 8, 12/rev shaded", fontsize=9)
    bar_ax.set_xlabel("harmonic n [per rev]")
    bar_ax.set_ylabel("amplitude $A_n$ [N]")
    bar_ax.set_xticks(range(1, 13))
    bar_ax.grid(alpha=0.3, axis="y")
    bar_ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
    fig.suptitle(f"{title}\nservo loads (tension +)", fontsize=9)
    return fig


BLADE_LOAD_FIGURES = (
    ("root_angles.png", "root angles"),
    ("flap_moment.png", "flap bending moment"),
    ("flap_moment_harmonics.png", "flap bending moment harmonics"),
    ("chord_moment.png", "chord bending moment"),
    ("chord_moment_harmonics.png", "chord bending moment harmonics"),
    ("torsion_moment.png", "torsion moment"),
    ("torsion_moment_harmonics.png", "torsion moment harmonics"),
    ("pitch_link.png", "pitch-link load"),
)


def blade_load_figures(loads, title: str) -> dict[str, Figure]:
    """Every blade-load figure, by the file name ``write_blade_load_plots`` gives it."""
    figures = {"root_angles.png": plot_root_angles(loads, title)}
    for kind, stem in (("flap_moment_Nm", "flap_moment"), ("chord_moment_Nm", "chord_moment"), ("torsion_Nm", "torsion_moment")):
        figures[f"{stem}.png"] = plot_moment_waveforms(loads, kind, title)
        figures[f"{stem}_harmonics.png"] = plot_moment_harmonics(loads, kind, title)
    figures["pitch_link.png"] = plot_pitch_link(loads, title)
    return figures


def write_blade_load_plots(loads, title: str, folder: Path) -> list[Path]:
    """Every blade-load figure as PNG in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, fig in blade_load_figures(loads, title).items():
        fig.savefig(folder / name, dpi=110)
        paths.append(folder / name)
    return paths


# --- formulation comparison (paper Fig. 13) -------------------------------------------------------

COMPARISON_LABELS = {**MOMENT_KINDS, "pitch_link_N": "pitch-link load"}


def plot_comparison(loads: dict, quantity: str, title: str, harmonic_orders=MOMENT_HARMONICS, axes=None) -> Figure:
    """Every formulation's waveform (steady removed, the steady values in each row's title) and
    1-5/rev amplitudes side by side, one row per station (the pitch-link load: one row).
    ``loads`` maps formulation name -> BladeLoads; ``axes``: (stations, 2) axes."""
    from rotor_exudyn.analysis.comparison import load_signals
    from rotor_exudyn.analysis.harmonics import harmonics

    names = list(loads)
    signals = {name: [(r, s) for q, r, s in load_signals(result) if q == quantity] for name, result in loads.items()}
    stations = [r for r, _ in signals[names[0]]]
    unit = "N" if quantity == "pitch_link_N" else "N m"
    fig, flat = figure_and_panels(axes, 2 * len(stations), (11, 2.5 * len(stations) + 0.9), len(stations), 2)
    axes = np.array(flat[:2 * len(stations)]).reshape(len(stations), 2)
    width = 0.8 / len(names)
    for row, (wave_ax, bar_ax) in enumerate(axes):
        for k, name in enumerate(names):
            result = loads[name]
            samples = signals[name][row][1]
            line, = wave_ax.plot(np.degrees(result.psi_rad), samples - samples.mean(), lw=1.2, label=name)
            amplitude = harmonics(samples, max(harmonic_orders)).amplitude[list(harmonic_orders)]
            bar_ax.bar(np.array(harmonic_orders) + (k - (len(names) - 1) / 2) * width, amplitude, width,
                       color=line.get_color(), label=name)
        where = "" if stations[row] is None else f"{100 * stations[row]:.1f} % R: "
        steady = ", ".join(f"{name} {signals[name][row][1].mean():.0f}" for name in names)
        wave_ax.set_title(f"{where}steady {steady} {unit}", fontsize=8)
        wave_ax.set_ylabel(f"steady removed [{unit}]", fontsize=8)
        bar_ax.set_ylabel(f"amplitude $A_n$ [{unit}]", fontsize=8)
        wave_ax.set_xticks(range(0, 361, 90))
        bar_ax.set_xticks(harmonic_orders)
        wave_ax.grid(alpha=0.3)
        bar_ax.grid(alpha=0.3, axis="y")
    axes[-1, 0].set_xlabel("azimuth psi [deg]")
    axes[-1, 1].set_xlabel("harmonic [per rev]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=len(names), fontsize=8)
    fig.suptitle(f"{title}\n{COMPARISON_LABELS[quantity]}: waveforms and 1-5/rev harmonics, {PHASE_CONVENTION}", fontsize=9)
    return fig


def write_comparison_plots(loads: dict, title: str, folder: Path) -> list[Path]:
    """One comparison figure per quantity as PNG in ``folder``."""
    from rotor_exudyn.analysis.comparison import QUANTITIES

    paths = []
    for quantity in QUANTITIES:
        path = folder / f"compare_{quantity.removesuffix('_Nm').removesuffix('_N')}.png"
        plot_comparison(loads, quantity, title).savefig(path, dpi=100)
        paths.append(path)
    return paths


# --- sweeps --------------------------------------------------------------------------------------

SWEEP_OUTPUT_LABELS = {
    "root_flap_1rev_deg": "1/rev root flap [deg]",
    "pitch_link_pp_N": "pitch-link load, peak to peak [N]",
    "pitch_link_4rev_N": "pitch-link load, 4/rev [N]",
    "revolutions": "revolutions [-]",
}


def plot_sweep_output(result, output: str, axis_key: str, ax=None) -> Figure:
    """One key output of a sweep against one numeric axis; runs that failed are left out and
    runs that did not converge are drawn hollow."""
    fig, ax = figure_and_axes(ax, (6.0, 4.0))
    column = f"param:{axis_key}"
    for status, style in (("converged", dict(marker="o", linestyle="none")),
                          ("not converged", dict(marker="o", linestyle="none", markerfacecolor="none"))):
        points = sorted((row[column], row[output]) for row in result.rows if row["status"] == status and row[output] is not None)
        if points:
            ax.plot(*zip(*points), label=status, **style)
    # Keys carry their unit in their name (radius_m, theta_0_deg); ratios and counts have none.
    unit_suffixes = ("_m", "_deg", "_kg", "_N", "_Nm", "_rad", "_s", "_per_rev", "_per_m", "_per_rad", "_m2", "_Nm2", "_kgm", "_K")
    ax.set_xlabel(axis_key if axis_key.split(".")[-1].endswith(unit_suffixes) else f"{axis_key} [-]")
    ax.set_ylabel(SWEEP_OUTPUT_LABELS.get(output, output))
    synthetic = "SYNTHETIC inputs (not flight data) - " if any(row.get("synthetic_inputs") for row in result.rows) else ""
    ax.set_title(f"{synthetic}{result.sweep.name}: {SWEEP_OUTPUT_LABELS.get(output, output)}", fontsize=9)
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, alpha=0.3)
    return fig


def write_sweep_plots(result, outputs, folder: Path) -> list[Path]:
    """``summary_<output>_vs_<axis>.png`` for every one of ``outputs`` and every numeric axis."""
    paths = []
    for axis in result.sweep.axes:
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in axis.values):
            continue
        for output in outputs:
            path = folder / f"summary_{output}_vs_{axis.key.replace('.', '_')}.png"
            plot_sweep_output(result, output, axis.key).savefig(path, dpi=100)
            paths.append(path)
    return paths
