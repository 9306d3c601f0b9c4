"""Trim of the controls to the measured root pitch, the same for every formulation.

The target is the flight's root pitch, theta(psi) = theta_0 + theta_1c cos psi + theta_1s sin psi.
Each formulation has its own three control inputs (pitch-link base heights for the multibody
model, the control angle of the root torsion spring for the classical FEM) and gives the Jacobian
d(theta_0, theta_1c, theta_1s) / d(controls). After each revolution the controls take a Newton step
on the measured root-pitch harmonics, until every component is within ``tolerance_rad``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotor_exudyn.airloads import Controls
from rotor_exudyn.analysis.harmonics import harmonics


@dataclass(frozen=True)
class TrimTarget:
    """Root pitch to reach: theta = theta_0 + theta_1c cos psi + theta_1s sin psi [rad]."""

    theta_0_rad: float
    theta_1c_rad: float
    theta_1s_rad: float

    @classmethod
    def from_controls(cls, controls: Controls) -> TrimTarget:
        return cls(controls.theta_0_rad, controls.theta_1c_rad, controls.theta_1s_rad)

    def as_array(self) -> np.ndarray:
        return np.array([self.theta_0_rad, self.theta_1c_rad, self.theta_1s_rad])


def pitch_harmonics(root_pitch_rad: np.ndarray) -> np.ndarray:
    """(theta_0, theta_1c, theta_1s) [rad] of one revolution of root pitch samples from psi = 0."""
    pitch = harmonics(root_pitch_rad, 1)
    a1, phase = pitch.amplitude[1], pitch.phase_rad[1]
    return np.array([pitch.amplitude[0], a1 * np.cos(phase), -a1 * np.sin(phase)])


def trim_step(jacobian: np.ndarray, error_rad: np.ndarray) -> np.ndarray:
    """Newton update of the controls for a root-pitch error target - achieved (3,)."""
    return np.linalg.solve(jacobian, error_rad)


def pitch_link_trim_jacobian(psi_rad, theta_rad, horn_arm_m: float) -> np.ndarray:
    """d(theta_0, theta_1c, theta_1s) / d(z_0, z_1c, z_1s) of a vertical pitch link [1/m].

    The horn point rises by a sin(theta), so a base motion dz(psi) turns the blade by
    dtheta(psi) = dz(psi) / (a cos theta(psi)). Projecting that on (1, cos psi, sin psi) for each
    base harmonic gives the 3x3 sensitivity, including the coupling of collective and cyclic
    that large cyclic pitch swings cause (pitch-link stretch and blade torsion are neglected: the
    iteration absorbs them).
    """
    basis = np.vstack([np.ones_like(psi_rad), np.cos(psi_rad), np.sin(psi_rad)])
    weight = 1.0 / (horn_arm_m * np.cos(theta_rad))
    projector = np.vstack([np.ones_like(psi_rad), 2.0 * np.cos(psi_rad), 2.0 * np.sin(psi_rad)]) / psi_rad.size
    return projector @ (basis * weight).T


def pitch_link_first_guess(target: TrimTarget, horn_arm_m: float) -> np.ndarray:
    """Base harmonics from the horn kinematics, dz = a dtheta, as the trim's starting point [m]."""
    theta = target.as_array()
    return horn_arm_m * np.array([np.sin(theta[0]), theta[1] * np.cos(theta[0]), theta[2] * np.cos(theta[0])])
