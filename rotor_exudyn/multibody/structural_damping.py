"""Stiffness-proportional structural damping of the beam elements: beta times each element's section
stiffness on its strain rates, the multibody counterpart of the FEM's beta K_U(q) q'.

Exudyn's geometrically exact beam ignores its section damping matrix (docs/exudyn_beam_element.md),
so each element gets two zero-stiffness connectors between its end nodes:

- bending and torsion: a rigid-body spring-damper, c = beta (GJ, EI_flap, EI_lag) / L on the nodes'
  relative angular velocity, in the first node's section frame. A rigid rotation of the blade
  gives no relative angular velocity, so the hub's rotation is not damped;
- extension: a spring-damper along the element's chord, c = beta EA / L on the chord's length rate.
  The length rate and not the relative velocity along a node's axis: a node frame a little off the
  chord (a bent element, the swept tip's kink) sees Omega x chord as an axial velocity, and a
  damper on it damps the hub's rotation (Newton failed in the first step, measured).

Without the axial dampers the swept tip's 37/rev axial-chordwise mode had the integrator's
damping only, 3.7 % a revolution at generalized-alpha spectral radius 0.8: every Newton-Picard
correction rang it for tens of revolutions, and on the massless swashplate blade 1's 0.9 R chord
moment stopped 6.5 % high in peak to peak (docs/periodic_solution.md). At the structural damping
of the flight cases (1 % at 5/rev) it has 7 % of critical.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import exudyn.itemInterface as eii


@dataclass(frozen=True)
class StructuralDampers:
    """One beam's structural dampers and their damping per unit beta.

    Fields
    ------
    rotational : the bending-torsion damper of each element
    rotational_unit : per element, its (6, 6) damping matrix per unit beta [N m s/rad per s]
    axial : the extension damper of each element
    axial_unit : per element, its damping per unit beta, EA / L [N s/m per s]
    """

    rotational: tuple[int, ...]
    rotational_unit: tuple[np.ndarray, ...]
    axial: tuple[int, ...]
    axial_unit: tuple[float, ...]

    def set_beta(self, mbs, beta_s: float) -> None:
        """Damp every element with beta [s] times its section stiffness (0: undamped)."""
        for damper, unit in zip(self.rotational, self.rotational_unit):
            mbs.SetObjectParameter(damper, "damping", beta_s * unit)
        for damper, unit in zip(self.axial, self.axial_unit):
            mbs.SetObjectParameter(damper, "damping", beta_s * unit)


def add_structural_dampers(mbs, beam, beta_s: float) -> StructuralDampers:
    """The rotational and axial dampers of every element of ``beam`` (module doc), at beta [s]."""
    rotational, rotational_unit, axial, axial_unit = [], [], [], []
    for i, (section, length) in enumerate(zip(beam.geometry.element_sections, beam.geometry.element_lengths_m)):
        first, second = beam.nodes[i], beam.nodes[i + 1]
        per_beta = np.diag([0.0, 0.0, 0.0, section.GJ_Nm2 / length, section.EI_flap_Nm2 / length, section.EI_lag_Nm2 / length])
        rotational.append(mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=first)), mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=second))],
            stiffness=np.zeros((6, 6)), damping=beta_s * per_beta)))
        rotational_unit.append(per_beta)
        axial_per_beta = section.EA_N / float(length)
        axial.append(mbs.AddObject(eii.ObjectConnectorSpringDamper(
            markerNumbers=[mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=first)), mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=second))],
            referenceLength=float(length), stiffness=0.0, damping=beta_s * axial_per_beta)))
        axial_unit.append(axial_per_beta)
    return StructuralDampers(tuple(rotational), tuple(rotational_unit), tuple(axial), tuple(axial_unit))
