"""Time-tabulated inputs of the multibody rotor, applied once per time step.

Exudyn calls the pre-step function once before each step, with t already the time at the *end* of
the step (Exudyn's documentation of ``SetPreStepUserFunction``), where the implicit integrator
enforces equilibrium; every tabulated input is set to its value there:

* the pitch-link base height z_b(psi) = z_0 + z_1c cos psi + z_1s sin psi of each blade (the
  offset of a coordinate constraint);
* the lag-damper force magnitude F(psi) (the ``force`` of a zero-stiffness spring-damper, so its
  direction follows the deforming geometry exactly and implicitly);
* the airloads: section loads per unit span about the elastic axis
  (``rotor_exudyn.flight.section_loads``, the conversion every formulation shares), evaluated at
  the elements' Gauss points and turned into consistent nodal forces and moments (linear shape
  functions of the 2-node element), applied as body-fixed (follower) loads in the deformed
  section frames,

and, not tabulated, the span dampers' forces (``rotor_exudyn.multibody.span_damping``), from the
state at the start of the step predicted to its end.

Setting a load vector costs one Python call per node and step, never one per Newton iteration.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from rotor_exudyn.flight.section_loads import SectionAirloads, ramp_factor
from rotor_exudyn.multibody.span_damping import apply_span_damping
from rotor_exudyn.multibody.swashplate import update_swashplate

GAUSS_POINTS = 3


@dataclass
class PitchLinkControl:
    """Pitch-link base displacement harmonics [m], the same for every blade (mutable: trimmed).

    z_b(psi) = z_0 + z_1c cos psi + z_1s sin psi, psi the blade's own azimuth.
    """

    harmonics_m: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def height(self, psi_rad: float) -> float:
        z0, z1c, z1s = self.harmonics_m
        return float(z0 + z1c * np.cos(psi_rad) + z1s * np.sin(psi_rad))

    def set(self, values) -> None:
        self.harmonics_m[:] = values


@dataclass
class ServoControl:
    """The three commanded servo extensions (y_f, y_l, y_a), + up [m], of a rotor on a swashplate
    (mutable: trimmed)."""

    extensions_m: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def set(self, values) -> None:
        self.extensions_m[:] = values


@dataclass(frozen=True)
class BladeInputs:
    """What drives the blades: the controls (pitch-link base heights, or the servo extensions of a
    rotor on a swashplate), damper force F(psi) [N], airloads (or None)."""

    control: PitchLinkControl | ServoControl
    damper_force_N: Callable[[float], float] | None = None   # lag-damper force, tension + [N], vs blade azimuth
    airloads: SectionAirloads | None = None


@dataclass(frozen=True)
class NodalLoadMap:
    """Consistent nodal loads of one beam from loads per unit span at its Gauss points.

    Fields
    ------
    gauss_radius_m : (n_el * GAUSS_POINTS,) radius of every Gauss point [m]
    weights : (n_nodes, n_el * GAUSS_POINTS) nodal load = weights @ load per unit span [m]
    qc_offset_m : (n_el * GAUSS_POINTS,) quarter chord ahead of the elastic axis [m]
    """

    gauss_radius_m: np.ndarray
    weights: np.ndarray
    qc_offset_m: np.ndarray


def nodal_load_map(geometry, sections) -> NodalLoadMap:
    """Gauss points and consistent-load weights of a beam (geometry from ``multibody.blade``)."""
    xi, w = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    n_el = geometry.element_count
    weights = np.zeros((n_el + 1, n_el * GAUSS_POINTS))
    radii = np.zeros(n_el * GAUSS_POINTS)
    positions = geometry.node_positions_m
    for e, length in enumerate(geometry.element_lengths_m):
        for g, (x, wg) in enumerate(zip(xi, w)):
            column = e * GAUSS_POINTS + g
            point = positions[e] + 0.5 * (1.0 + x) * (positions[e + 1] - positions[e])
            radii[column] = np.linalg.norm(point[:2])
            weights[e, column] = 0.5 * length * wg * 0.5 * (1.0 - x)
            weights[e + 1, column] = 0.5 * length * wg * 0.5 * (1.0 + x)
    radii = np.clip(radii, sections.r_m[0], sections.r_m[-1])
    qc = np.array([sections.at(r).qc_offset_m for r in radii])
    return NodalLoadMap(radii, weights, qc)


def make_pre_step(model, inputs: BladeInputs, load_maps, observer=None, ramp_s: float = 0.0):
    """The pre-step user function of ``model`` (a closure over its inputs; no globals).

    ``observer(mbs, t)`` is called first and may return False to stop the simulation (the
    periodic driver uses it for convergence checks at revolution boundaries). Every input is
    scaled by ``ramp_factor(t, ramp_s)``.
    """
    mbs = model.mbs
    omega = model.case.rotor.omega_rad_s
    blades = model.blades
    dampings, hub_angle = model.span_dampings, model.hub_angle_coordinate
    evaluators = [
        None if inputs.airloads is None else inputs.airloads.at_points(m.gauss_radius_m, m.qc_offset_m) for m in load_maps
    ]

    def pre_step(mbs_, t):
        if observer is not None and observer(mbs_, t) is False:
            return False
        factor = ramp_factor(t, ramp_s)
        if model.swashplate is not None:
            update_swashplate(mbs, model.swashplate, t, omega, factor * inputs.control.extensions_m)
        for blade, load_map, evaluate_airloads in zip(blades, load_maps, evaluators):
            psi = omega * t + blade.azimuth_offset_rad
            if blade.base_constraint is not None:
                mbs.SetObjectParameter(blade.base_constraint, "offset", factor * inputs.control.height(psi))
            if blade.lag_damper is not None and inputs.damper_force_N is not None:
                mbs.SetObjectParameter(blade.lag_damper, "force", factor * float(inputs.damper_force_N(psi)))
            if evaluate_airloads is not None:
                _apply_airloads(mbs, blade, load_map, factor * evaluate_airloads(psi))
        if dampings:
            apply_span_damping(mbs, hub_angle, dampings, t)
        return True

    return pre_step


def _apply_airloads(mbs, blade, load_map: NodalLoadMap, section_loads: np.ndarray) -> None:
    """Consistent nodal loads from the section loads (3, n_gauss) at the Gauss points."""
    nodal = (load_map.weights @ section_loads.T).tolist()   # Python floats: no conversion per value
    for force, torque, (fy, fz, mx) in zip(blade.node_forces, blade.node_torques, nodal):
        mbs.SetLoadParameter(force, "loadVector", [0.0, fy, fz])
        mbs.SetLoadParameter(torque, "loadVector", [mx, 0.0, 0.0])
