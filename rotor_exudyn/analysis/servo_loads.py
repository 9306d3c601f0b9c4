"""Swashplate servo loads over one revolution, and their files.

``servo_loads.csv``: psi_deg (blade 1's azimuth) and forward_N, lateral_N, aft_N, + tension
(the servo pulls the plate down), the whole waveform. The summary holds, per servo, the peak to
peak and harmonics 0-12 (f = A_0 + sum A_n cos(n psi + phase_n), docs/conventions.md).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.analysis.harmonics import Harmonics, harmonics
from rotor_exudyn.atomic import write_text_atomic

SERVOS = ("forward", "lateral", "aft")
# 4, 8 and 12/rev are the four-bladed rotor's servo-load harmonics.
SERVO_HARMONICS = 12


@dataclass(frozen=True)
class ServoLoads:
    """Servo loads of one revolution (n uniform samples of blade 1's azimuth from 0).

    Fields
    ------
    psi_rad : (n,) [rad]
    loads_N : (n, 3) forward, lateral, aft, + tension [N]
    pitch_link_pull_N : (n, blades) what the plate carries: the vertical component of each pitch
        link's force at its foot, + up (the link in tension) [N]
    """

    psi_rad: np.ndarray
    loads_N: np.ndarray
    pitch_link_pull_N: np.ndarray

    def harmonics(self, n_max: int = SERVO_HARMONICS) -> dict[str, Harmonics]:
        return {name: harmonics(self.loads_N[:, s], n_max) for s, name in enumerate(SERVOS)}

    def summary(self) -> dict:
        """``{servo: {"peak_to_peak": N, "harmonics": [[n, A_n, phase_deg], ...]}}``."""
        return {name: {"peak_to_peak": float(np.ptp(self.loads_N[:, s])), "harmonics": h.as_rows_deg()}
                for s, (name, h) in enumerate(self.harmonics().items())}


def write_servo_loads(loads: ServoLoads, path: Path, provenance: str) -> Path:
    """``servo_loads.csv`` (module doc), with a provenance comment."""
    lines = [f"# provenance: {provenance}", "psi_deg," + ",".join(f"{name}_N" for name in SERVOS)]
    lines += [f"{np.degrees(psi):.6f}," + ",".join(f"{v:.6f}" for v in row) for psi, row in zip(loads.psi_rad, loads.loads_N)]
    write_text_atomic(path, "\n".join(lines) + "\n")
    return path
