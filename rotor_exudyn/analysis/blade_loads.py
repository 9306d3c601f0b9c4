"""Blade-load results over one revolution, in the same form for every structural formulation.

The CSV files, the JSON summary and the plots are built from ``BladeLoads`` only, so the
multibody model, the full FEM and the modal FEM produce identical outputs that can be compared
column by column (docs/conventions.md for signs; harmonics f = A_0 + sum A_n cos(n psi + phase_n)).

Files written by ``write_blade_loads`` (all SI, units in the column names):

* ``waveforms.csv``: psi_deg and every quantity over the last revolution, steady value removed
  (as in the paper's figures);
* ``steady.csv``: the steady (0/rev) value of every quantity;
* ``harmonics.csv``: quantity, n, amplitude, phase_deg for n = 0..10.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.analysis.harmonics import Harmonics, harmonics

HARMONICS = 10


@dataclass(frozen=True)
class BladeLoads:
    """One blade's loads over one revolution (n uniform samples from psi = 0).

    Fields
    ------
    psi_rad : (n,) [rad]
    root_flap_rad, root_lag_rad, root_pitch_rad : (n,) [rad]
    pitch_link_N : (n,) tension + [N]
    station_r_over_R : (k,) [-]
    flap_moment_Nm, chord_moment_Nm, torsion_Nm : (k, n) [N m]
    """

    psi_rad: np.ndarray
    root_flap_rad: np.ndarray
    root_lag_rad: np.ndarray
    root_pitch_rad: np.ndarray
    pitch_link_N: np.ndarray
    station_r_over_R: np.ndarray
    flap_moment_Nm: np.ndarray
    chord_moment_Nm: np.ndarray
    torsion_Nm: np.ndarray

    def columns(self) -> dict[str, np.ndarray]:
        """Every quantity by its output column name (unit in the name): name -> (n,)."""
        columns = {
            "root_flap_deg": np.degrees(self.root_flap_rad),
            "root_lag_deg": np.degrees(self.root_lag_rad),
            "root_pitch_deg": np.degrees(self.root_pitch_rad),
            "pitch_link_N": self.pitch_link_N,
        }
        for kind, values in (("flap_moment", self.flap_moment_Nm), ("chord_moment", self.chord_moment_Nm), ("torsion", self.torsion_Nm)):
            for r, row in zip(self.station_r_over_R, values):
                columns[f"{kind}_{100 * r:.1f}R_Nm"] = row
        return columns

    def harmonics(self) -> dict[str, Harmonics]:
        return {name: harmonics(values, HARMONICS) for name, values in self.columns().items()}

    def monitored(self) -> np.ndarray:
        """All signals stacked (n_signals, n), in the order of ``SIGNAL_GROUPS``' expansion:
        root angles, pitch-link load, then flap, chord and torsion moments at every station."""
        return np.vstack(
            [self.root_flap_rad, self.root_lag_rad, self.root_pitch_rad, self.pitch_link_N,
             self.flap_moment_Nm, self.chord_moment_Nm, self.torsion_Nm]
        )

    def signal_groups(self) -> list[str]:
        """Group of each row of ``monitored()`` (for scale-aware comparisons)."""
        k = len(self.station_r_over_R)
        return ["angle"] * 3 + ["pitch_link"] + ["flap"] * k + ["chord"] * k + ["torsion"] * k


def write_blade_loads(loads: BladeLoads, out_dir: Path, provenance: str, status: str | None = None) -> list[Path]:
    """The three CSV files; the first comment line of each states the inputs' provenance, and a
    second one ``status`` (e.g. "NOT CONVERGED") when the results are not a converged solution."""
    out_dir.mkdir(parents=True, exist_ok=True)
    columns = loads.columns()
    header = f"# provenance of the inputs: {provenance}\n" + (f"# {status}\n" if status else "")
    waveforms = out_dir / "waveforms.csv"
    with waveforms.open("w", newline="") as stream:
        stream.write(header + "# steady (0/rev) value removed; steady values in steady.csv\n")
        writer = csv.writer(stream)
        writer.writerow(["psi_deg"] + list(columns))
        rows = np.column_stack([np.degrees(loads.psi_rad)] + [v - v.mean() for v in columns.values()])
        writer.writerows([[f"{x:.6e}" for x in row] for row in rows])
    steady = out_dir / "steady.csv"
    with steady.open("w", newline="") as stream:
        stream.write(header)
        writer = csv.writer(stream)
        writer.writerow(["quantity", "steady_value"])
        writer.writerows([[name, f"{values.mean():.6e}"] for name, values in columns.items()])
    table = out_dir / "harmonics.csv"
    with table.open("w", newline="") as stream:
        stream.write(header + "# f = A_0 + sum A_n cos(n psi + phase_n); amplitude in the quantity's unit\n")
        writer = csv.writer(stream)
        writer.writerow(["quantity", "n_per_rev", "amplitude", "phase_deg"])
        for name, h in loads.harmonics().items():
            writer.writerows([[name, n, f"{a:.6e}", f"{p:.3f}"] for n, a, p in h.as_rows_deg()])
    return [waveforms, steady, table]


def summary_stations(loads: BladeLoads) -> dict:
    """The JSON ``stations`` block: per station and moment, steady value and harmonics 0-10."""
    stations = {}
    for i, r in enumerate(loads.station_r_over_R):
        entry = {"r_over_R": float(r)}
        for kind, values in (("flap_moment_Nm", loads.flap_moment_Nm), ("chord_moment_Nm", loads.chord_moment_Nm), ("torsion_Nm", loads.torsion_Nm)):
            h = harmonics(values[i], HARMONICS)
            entry[kind] = {"steady": h.steady, "peak_to_peak": float(np.ptp(values[i])), "harmonics": h.as_rows_deg()}
        stations[f"{100 * r:.1f}%R"] = entry
    return stations
