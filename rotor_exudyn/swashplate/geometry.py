"""The pitch link's geometry, stated once in the rotor case and shared by the blade and the swashplate.

The rotor case's ``[root]`` table states the pitch horn (radius r_h and arm a, the attachment
a ahead of the pitch axis), the link's foot on the rotating swashplate (radius r and phase phi:
the link of a blade at psi sits at psi + phi) and the link's length L (docs/input_files.md).
The multibody blade builds its link from these numbers, and the swashplate model reads them
from the rotor case its parameter file names, so the two cannot disagree. Frame: the blade's
rotating frame B at zero pitch (docs/conventions.md), x radial, y towards the leading edge, z up:

    horn  H = (r_h, a, 0)
    foot  F = (r cos phi, r sin phi, -sqrt(L^2 - d^2)),   d = |F - H| in plan view.

Without a stated foot the link is vertical, below the horn (r = |(r_h, a)|, phi = atan2(a, r_h)).
The link's stiffness is K / (h cos i)^2, so that the blade's root spring is the stated K for
any lean i; its vertical pull, the pitch-link load times cos i, is what the swashplate model
(k_pl h^2 = K, vertical links) carries, and the horizontal part it leaves out goes to the
plate's bearing. The rotor case is rejected when the link leans by more than
``MAX_INCLINATION_DEG`` or cannot reach its foot.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.inputs.errors import CaseError

# The 3-DOF swashplate model takes the link load as vertical: cos(10 deg) = 0.985.
MAX_INCLINATION_DEG = 10.0
# Link length when the rotor case states none [m]: UH-60A pitch links are roughly half a metre long.
DEFAULT_LINK_LENGTH_M = 0.45


@dataclass(frozen=True)
class PitchLinkGeometry:
    """One blade's pitch link in its frame B at zero pitch (module doc), SI.

    Fields
    ------
    horn_radius_m, horn_arm_m : r_h, a (+ towards the leading edge)
    foot_radius_m, phase_rad : r, phi of the foot on the rotating plate
    length_m : L, the undeformed link length
    """

    horn_radius_m: float
    horn_arm_m: float
    foot_radius_m: float
    phase_rad: float
    length_m: float

    @property
    def horn_point_m(self) -> np.ndarray:
        return np.array([self.horn_radius_m, self.horn_arm_m, 0.0])

    @property
    def plan_offset_m(self) -> float:
        """d, the horizontal distance from the foot to the horn [m]."""
        foot = self.foot_radius_m * np.array([math.cos(self.phase_rad), math.sin(self.phase_rad)])
        return float(np.linalg.norm(foot - self.horn_point_m[:2]))

    @property
    def foot_point_m(self) -> np.ndarray:
        drop = math.sqrt(self.length_m**2 - self.plan_offset_m**2)
        return np.array([self.foot_radius_m * math.cos(self.phase_rad), self.foot_radius_m * math.sin(self.phase_rad), -drop])

    @property
    def inclination_rad(self) -> float:
        """Angle of the link from the vertical [rad]."""
        return math.asin(self.plan_offset_m / self.length_m)

    @property
    def vertical_share(self) -> float:
        """cos(inclination): the stretch of the link per upward motion of the horn (or of its foot)."""
        return math.sqrt(self.length_m**2 - self.plan_offset_m**2) / self.length_m

    def link_stiffness_N_per_m(self, control_stiffness_Nm_per_rad: float) -> float:
        """The link stiffness that gives the blade the root spring K: K / (h cos i)^2.

        A pitch rotation moves the horn up by h per radian, which stretches the link by h cos i;
        the link's vertical pull on horn and plate is then the load of a vertical link of
        stiffness K / h^2, the one the swashplate model uses (k_pl h^2 = K).
        """
        return control_stiffness_Nm_per_rad / (self.horn_arm_m * self.vertical_share) ** 2


def pitch_link_geometry(root, hinge_offset_m: float, source: Path | str = "") -> PitchLinkGeometry:
    """The pitch link of a rotor case's ``RootHardware`` (the horn at the hinge when its radius is 0).

    Raises
    ------
    CaseError
        A link that cannot reach its foot, or inclined by more than ``MAX_INCLINATION_DEG``.
    """
    horn_radius = root.pitch_horn_radius_m if root.pitch_horn_radius_m > 0.0 else hinge_offset_m
    arm = root.pitch_horn_arm_m
    if root.pitch_link_foot_radius_m is None:
        foot_radius, phase = math.hypot(horn_radius, arm), math.atan2(arm, horn_radius)
    else:
        foot_radius, phase = root.pitch_link_foot_radius_m, root.pitch_link_phase_rad
    geometry = PitchLinkGeometry(horn_radius, arm, foot_radius, phase, root.pitch_link_length_m)
    offset = geometry.plan_offset_m
    where = "root.pitch_link_length_m"
    if offset >= geometry.length_m:
        raise CaseError(source, where, f"the link cannot reach from its foot to the horn {offset:.4g} m away in plan view",
                        geometry.length_m)
    if math.degrees(geometry.inclination_rad) > MAX_INCLINATION_DEG:
        raise CaseError(source, where, f"the link would be inclined {math.degrees(geometry.inclination_rad):.3g} deg from the "
                        f"vertical (foot {offset:.4g} m from the horn in plan view); the swashplate model carries the link "
                        f"load as vertical, so at most {MAX_INCLINATION_DEG:g} deg", geometry.length_m)
    return geometry
