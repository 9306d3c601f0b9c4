"""Fan plot: blade natural frequencies over rotor speed, with per-rev lines and reference data.

At each rotor speed Omega = s Omega_0 the steady state at the given collective is solved and the
first n coupled modes are computed (``modes``); modes are listed in ascending frequency at each speed
(no mode tracking), with their type (flap/lag/torsion/axial) from the modal energy fractions.
"""
from __future__ import annotations

import csv
import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.fem.model import FemModel
from rotor_exudyn.fem.modes import modes
from rotor_exudyn.fem.static import steady_state

DEFAULT_SPEED_FRACTIONS = np.linspace(0.0, 1.1, 23)  # 0 to 110 % in 5 % steps
REFERENCE_LABEL = "computed by another code (Bowen-Davies thesis), digitized"


@dataclass(frozen=True, eq=False)
class FanPlot:
    """Frequencies over rotor speed.

    Fields
    ------
    nominal_omega_rad_s : Omega_0, the case's rotor speed [rad/s]
    speed_fraction : (k,) Omega / Omega_0 [-]
    frequency_hz : (k, n) natural frequencies, ascending at each speed [Hz]
    types : k tuples of n mode types
    collective_rad : control angle of the steady states [rad]
    """

    nominal_omega_rad_s: float
    speed_fraction: np.ndarray
    frequency_hz: np.ndarray
    types: tuple[tuple[str, ...], ...]
    collective_rad: float

    @property
    def per_nominal_rev(self) -> np.ndarray:
        """(k, n) frequency / Omega_0 [-]: the per-rev value at 100 % speed."""
        return 2.0 * np.pi * self.frequency_hz / self.nominal_omega_rad_s


@dataclass(frozen=True, eq=False)
class ReferenceFanPlot:
    """A digitized fan plot: speed_fraction (k,), frequency_hz (k, m), labels (m,), description."""

    speed_fraction: np.ndarray
    frequency_hz: np.ndarray
    labels: tuple[str, ...]
    description: str


def fan_plot(model: FemModel, collective_rad: float, n_modes: int = 10,
             speed_fractions=DEFAULT_SPEED_FRACTIONS) -> FanPlot:
    """Frequencies of ``model`` over the rotor speeds s Omega_0 for s in ``speed_fractions``."""
    fractions = np.asarray(speed_fractions, dtype=float)
    frequencies, types = [], []
    for fraction in fractions:
        at_speed = dataclasses.replace(model, omega_rad_s=fraction * model.omega_rad_s)
        result = modes(at_speed, steady_state(at_speed, collective_rad), n_modes)
        frequencies.append(result.frequency_hz)
        types.append(result.types)
    return FanPlot(nominal_omega_rad_s=model.omega_rad_s, speed_fraction=fractions,
                   frequency_hz=np.array(frequencies), types=tuple(types), collective_rad=collective_rad)


def write_fan_csv(fan: FanPlot, path: Path) -> Path:
    """The fan plot as a table, one row per speed, units in the column names."""
    n = fan.frequency_hz.shape[1]
    header = ["rotor_speed_fraction", "omega_rad_s"]
    for i in range(1, n + 1):
        header += [f"mode{i}_frequency_Hz", f"mode{i}_per_nominal_rev", f"mode{i}_type"]
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(header)
        for k, fraction in enumerate(fan.speed_fraction):
            row = [f"{fraction:.4f}", f"{fraction * fan.nominal_omega_rad_s:.6g}"]
            for i in range(n):
                row += [f"{fan.frequency_hz[k, i]:.6g}", f"{fan.per_nominal_rev[k, i]:.6g}", fan.types[k][i]]
            writer.writerow(row)
    return path


def load_reference_fan_plot(path: Path) -> ReferenceFanPlot:
    """Read a digitized fan plot CSV: '#' comment lines (the first is the description), a header
    ``rotor_speed_fraction,<label>_Hz,...``, rows of numbers."""
    lines = Path(path).read_text().splitlines()
    comments = [line.lstrip("# ").strip() for line in lines if line.startswith("#")]
    rows = [line for line in lines if line.strip() and not line.startswith("#")]
    header = [name.strip() for name in rows[0].split(",")]
    data = np.array([[float(x) for x in row.split(",")] for row in rows[1:]])
    labels = tuple(name.removesuffix("_Hz") for name in header[1:])
    return ReferenceFanPlot(speed_fraction=data[:, 0], frequency_hz=data[:, 1:], labels=labels,
                            description=comments[0] if comments else REFERENCE_LABEL)


def plot_fan(fan: FanPlot, reference: ReferenceFanPlot | None = None, max_per_rev: int = 10,
             table_per_rev=None, table_label: str = "reference table", axes=None):
    """Two panels: frequency / Omega_0 and frequency in Hz over Omega / Omega_0, with n/rev rays;
    optionally a reference fan plot (dashed) and a table of frequencies at 100 % speed [/rev]
    (stars). The legend sits below the panels, off the data. ``axes``: two axes to draw on."""
    from rotor_exudyn.plots import figure_and_panels

    figure, (ax_rev, ax_hz) = figure_and_panels(axes, 2, (13, 6.5))
    s = fan.speed_fraction
    rev_hz = fan.nominal_omega_rad_s / (2.0 * np.pi)
    colours = {"flap": "tab:blue", "lag": "tab:red", "torsion": "tab:green", "axial": "tab:gray"}
    for ax, scale, unit in ((ax_rev, 1.0 / rev_hz, "frequency / $\\Omega_0$ [-]"), (ax_hz, 1.0, "frequency [Hz]")):
        for n in range(1, max_per_rev + 1):
            ax.plot([0, s.max()], [0, n * s.max() * rev_hz * scale], color="0.8", lw=0.8, zorder=0)
            ax.text(s.max(), n * s.max() * rev_hz * scale, f" {n}/rev", fontsize=7, color="0.5", va="center")
        for i in range(fan.frequency_hz.shape[1]):
            ax.plot(s, fan.frequency_hz[:, i] * scale, color="0.6", lw=0.6)
            ax.scatter(s, fan.frequency_hz[:, i] * scale, s=10, zorder=3,
                       c=[colours[t[i]] for t in fan.types])
        if reference is not None:
            for j, label in enumerate(reference.labels):
                ax.plot(reference.speed_fraction, reference.frequency_hz[:, j] * scale, "k--", lw=1.0,
                        label=reference.description if j == 0 and ax is ax_rev else None)
        if table_per_rev is not None:
            values = np.asarray(table_per_rev, dtype=float) * rev_hz * scale
            ax.plot(np.ones_like(values), values, "k*", ms=8, zorder=4, label=table_label if ax is ax_rev else None)
        ax.set_xlabel("rotor speed $\\Omega / \\Omega_0$ [-]")
        ax.set_ylabel(unit)
        ax.set_xlim(0, s.max() * 1.08)
        ax.set_ylim(0, max_per_rev * s.max() * rev_hz * scale * 1.02)
        ax.grid(alpha=0.3)
    for name, colour in colours.items():
        ax_rev.scatter([], [], c=colour, s=10, label=f"this FEM: {name}")
    handles, labels = ax_rev.get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside lower center", ncols=3, fontsize=8)
    figure.suptitle(f"Fan plot, $\\Omega_0$ = {fan.nominal_omega_rad_s:g} rad/s, "
                    f"collective {np.degrees(fan.collective_rad):g} deg")
    return figure
