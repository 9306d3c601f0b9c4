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
        fig = _figure((11.0, 2.6 * rows + 0.8))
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
    fig, ax = _figure_and_axes(ax, (7.0, 4.5))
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
    fig, ax = _figure_and_axes(ax, (7.0, 4.0))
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


def _figure(size: tuple[float, float]) -> Figure:
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _figure_and_axes(ax, size: tuple[float, float]):
    if ax is not None:
        return ax.figure, ax
    fig = _figure(size)
    return fig, fig.add_subplot()


# ------------------------------------------------------------------------------------------------
# Blade structural loads (paper Figs. 7-12 and 14-17); any formulation's ``BladeLoads``
# ------------------------------------------------------------------------------------------------

MOMENT_KINDS = {
    "flap_moment_Nm": "flap bending moment",
    "chord_moment_Nm": "chord bending moment",
    "torsion_Nm": "torsion moment",
}


def plot_root_angles(loads, title: str) -> Figure:
    """Root flap, lag and pitch angles vs azimuth (paper Figs. 7 and 14), steady removed except pitch."""
    fig = _figure((11, 3.4))
    psi = np.degrees(loads.psi_rad)
    for ax, (values, label) in zip(
        fig.subplots(1, 3),
        ((loads.root_flap_rad, "root flap, steady removed [deg]"), (loads.root_lag_rad, "root lag, steady removed [deg]"),
         (loads.root_pitch_rad, "root pitch [deg]")),
    ):
        shown = np.degrees(values) if "pitch" in label else np.degrees(values - values.mean())
        ax.plot(psi, shown)
        ax.set_xlabel("azimuth psi [deg]")
        ax.set_ylabel(label)
        ax.set_xticks(range(0, 361, 90))
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    return fig


def plot_moment_waveforms(loads, kind: str, title: str) -> Figure:
    """One moment at every station vs azimuth, steady removed (paper Figs. 8, 10, 12a)."""
    values = getattr(loads, kind)
    count = len(loads.station_r_over_R)
    columns = 3
    rows = math.ceil(count / columns)
    fig = _figure((11, 2.6 * rows))
    axes = np.atleast_1d(fig.subplots(rows, columns, sharex=True)).ravel()
    psi = np.degrees(loads.psi_rad)
    for ax, r, row in zip(axes, loads.station_r_over_R, values):
        ax.plot(psi, row - row.mean())
        ax.set_title(f"{100 * r:.1f} % R", fontsize=9)
        ax.set_ylabel(f"{MOMENT_KINDS[kind]} [N m]", fontsize=8)
        ax.set_xticks(range(0, 361, 90))
        ax.grid(alpha=0.3)
    for ax in axes[count:]:
        ax.set_visible(False)
    for ax in axes[-columns:]:
        ax.set_xlabel("azimuth psi [deg]")
    fig.suptitle(f"{title}\n{MOMENT_KINDS[kind]}, steady removed", fontsize=9)
    return fig


def plot_moment_harmonics(loads, kind: str, orders, title: str) -> Figure:
    """Amplitude and phase of chosen harmonics vs radius (paper Figs. 9 and 11)."""
    from rotor_exudyn.analysis.harmonics import harmonics

    fig = _figure((10, 3.8))
    amplitude_ax, phase_ax = fig.subplots(1, 2)
    values = getattr(loads, kind)
    tables = [harmonics(row, max(orders)) for row in values]
    r = loads.station_r_over_R
    for n in orders:
        amplitude_ax.plot(r, [t.amplitude[n] for t in tables], "-o", ms=3, label=f"{n}/rev")
        phase_ax.plot(r, [np.degrees(t.phase_rad[n]) for t in tables], "-o", ms=3, label=f"{n}/rev")
    amplitude_ax.set_ylabel(f"{MOMENT_KINDS[kind]} amplitude [N m]")
    phase_ax.set_ylabel("phase [deg]")
    for ax in (amplitude_ax, phase_ax):
        ax.set_xlabel("r/R [-]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{title}\n{MOMENT_KINDS[kind]} harmonics", fontsize=9)
    return fig


def plot_pitch_link(loads, title: str) -> Figure:
    """Pitch-link load waveform (steady removed) and its harmonics (paper Figs. 12b-c, 17c-d)."""
    from rotor_exudyn.analysis.harmonics import harmonics

    fig = _figure((10, 3.8))
    wave_ax, bar_ax = fig.subplots(1, 2)
    load = loads.pitch_link_N
    wave_ax.plot(np.degrees(loads.psi_rad), load - load.mean())
    wave_ax.set_xlabel("azimuth psi [deg]")
    wave_ax.set_ylabel("pitch-link load, steady removed [N]")
    wave_ax.set_xticks(range(0, 361, 90))
    wave_ax.grid(alpha=0.3)
    h = harmonics(load, 10)
    bar_ax.bar(h.orders[1:], h.amplitude[1:])
    bar_ax.set_xlabel("harmonic [per rev]")
    bar_ax.set_ylabel("pitch-link load amplitude [N]")
    bar_ax.set_xticks(h.orders[1:])
    bar_ax.grid(alpha=0.3, axis="y")
    fig.suptitle(f"{title}\npitch-link load (tension +), steady {h.steady:.0f} N", fontsize=9)
    return fig


def write_blade_load_plots(loads, title: str, folder: Path) -> list[Path]:
    """Every blade-load figure as PNG in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    figures = {
        "root_angles.png": plot_root_angles(loads, title),
        "flap_moment.png": plot_moment_waveforms(loads, "flap_moment_Nm", title),
        "flap_moment_harmonics.png": plot_moment_harmonics(loads, "flap_moment_Nm", (3, 4, 5), title),
        "chord_moment.png": plot_moment_waveforms(loads, "chord_moment_Nm", title),
        "chord_moment_harmonics.png": plot_moment_harmonics(loads, "chord_moment_Nm", (1, 2, 3, 4, 5), title),
        "torsion_moment.png": plot_moment_waveforms(loads, "torsion_Nm", title),
        "pitch_link.png": plot_pitch_link(loads, title),
    }
    paths = []
    for name, fig in figures.items():
        fig.savefig(folder / name, dpi=110)
        paths.append(folder / name)
    return paths


# --- formulation comparison (paper Fig. 13) -------------------------------------------------------

COMPARISON_LABELS = {**MOMENT_KINDS, "pitch_link_N": "pitch-link load"}


def plot_comparison(loads: dict, quantity: str, title: str, harmonic_orders=(1, 2, 3, 4, 5)) -> Figure:
    """Every formulation's waveform (steady removed) and 1-5/rev amplitudes side by side, one row
    per station (the pitch-link load: one row). ``loads`` maps formulation name -> BladeLoads."""
    from rotor_exudyn.analysis.comparison import load_signals
    from rotor_exudyn.analysis.harmonics import harmonics

    names = list(loads)
    signals = {name: [(r, s) for q, r, s in load_signals(result) if q == quantity] for name, result in loads.items()}
    stations = [r for r, _ in signals[names[0]]]
    unit = "N" if quantity == "pitch_link_N" else "N m"
    fig = _figure((11, 2.3 * len(stations) + 0.8))
    axes = np.atleast_2d(fig.subplots(len(stations), 2, squeeze=False))
    width = 0.8 / len(names)
    for row, (wave_ax, bar_ax) in enumerate(axes):
        for k, name in enumerate(names):
            result = loads[name]
            samples = signals[name][row][1]
            line, = wave_ax.plot(np.degrees(result.psi_rad), samples - samples.mean(), lw=1.2, label=name)
            amplitude = harmonics(samples, max(harmonic_orders)).amplitude[list(harmonic_orders)]
            bar_ax.bar(np.array(harmonic_orders) + (k - (len(names) - 1) / 2) * width, amplitude, width,
                       color=line.get_color(), label=name)
        where = "" if stations[row] is None else f"{100 * stations[row]:.1f} % R, "
        wave_ax.set_ylabel(f"{where}steady removed [{unit}]", fontsize=8)
        bar_ax.set_ylabel(f"amplitude [{unit}]", fontsize=8)
        wave_ax.set_xticks(range(0, 361, 90))
        bar_ax.set_xticks(harmonic_orders)
        wave_ax.grid(alpha=0.3)
        bar_ax.grid(alpha=0.3, axis="y")
    axes[-1, 0].set_xlabel("azimuth psi [deg]")
    axes[-1, 1].set_xlabel("harmonic [per rev]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=len(names), fontsize=8)
    fig.suptitle(f"{title}\n{COMPARISON_LABELS[quantity]}: waveforms and 1-5/rev harmonics", fontsize=9)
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
    fig, ax = _figure_and_axes(ax, (6.0, 4.0))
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
