"""The swashplate-servo model's parameters (SI) and the Tischenko mass estimate.

Read from ``swashplate.toml`` by :func:`rotor_exudyn.inputs.swashplate.load_parameters`
(format and provenance of every number: docs/swashplate.md, "Parameters").
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rotor_exudyn.swashplate.geometry import PitchLinkGeometry

BLADES = 4
SERVOS = ("forward", "lateral", "aft")
DEFAULT_PARAMETERS = Path(__file__).resolve().parents[2] / "data" / "uh60a" / "swashplate.toml"


@dataclass(frozen=True)
class SwashplateParameters:
    """UH-60A swashplate, servo, pitch-link and blade-torsion data (SI).

    Fields
    ------
    source : file the values were read from
    servo_azimuth_rad : (forward, lateral, aft) servo azimuths from x_H [rad]
    servo_stiffness_N_per_m, servo_damping_Ns_per_m : (forward, lateral, aft)
    servo_radius_m : r_s [m]; pitch_link_radius_m : r [m]; pitch_link_phase_rad : phi [rad]
    pitch_link_stiffness_N_per_m : k_pl; pitch_horn_arm_m : h = sqrt(K_root / k_pl) [m]
    mass_kg : nominal swashplate mass [kg]
    gyration_ratio : tilt radius of gyration over r_s, I_xx = I_yy = m (kappa r_s)^2 [-]
    rotating_mass_fraction : share of the tilt inertia that spins at Omega (rotating ring) [-]
    tischenko_coefficient_kg_per_m3 : W_sp of eq. (27); mean_chord_m : C_b [m]
    omega_rad_s : rotor speed [rad/s]; rotor_radius_m : R [m]
    torsion_frequency_per_rev : rigid-blade torsion frequency on the root spring [per rev]
    propeller_inertia_kgm2 : blade chordwise mass moment setting the propeller moment
        -Omega^2 I_p theta [kg m^2]
    rotor_case_source : the rotor case that states the pitch links (r, phi, h, k_pl, Omega, R
        come from it); pitch_link : its link geometry (``swashplate.geometry``)
    """

    source: Path
    servo_azimuth_rad: tuple[float, float, float]
    servo_stiffness_N_per_m: tuple[float, float, float]
    servo_damping_Ns_per_m: tuple[float, float, float]
    servo_radius_m: float
    pitch_link_radius_m: float
    pitch_link_phase_rad: float
    pitch_link_stiffness_N_per_m: float
    pitch_horn_arm_m: float
    mass_kg: float
    gyration_ratio: float
    rotating_mass_fraction: float
    tischenko_coefficient_kg_per_m3: float
    mean_chord_m: float
    omega_rad_s: float
    rotor_radius_m: float
    torsion_frequency_per_rev: float
    propeller_inertia_kgm2: float
    rotor_case_source: Path | None = None
    pitch_link: PitchLinkGeometry | None = None

    @property
    def root_spring_Nm_per_rad(self) -> float:
        """Equivalent root torsion spring of the pitch link, k_pl h^2 [N m/rad]."""
        return self.pitch_link_stiffness_N_per_m * self.pitch_horn_arm_m**2

    def tilt_inertia_kgm2(self, mass_kg: float) -> float:
        """I_xx = I_yy = m (kappa r_s)^2 [kg m^2]: scales with the mass (see docs/swashplate.md)."""
        return mass_kg * (self.gyration_ratio * self.servo_radius_m) ** 2

    @property
    def tischenko_mass_kg(self) -> float:
        """Paper eq. (27) with this rotor's data (4 blades)."""
        return tischenko_mass_kg(self.tischenko_coefficient_kg_per_m3, BLADES, self.mean_chord_m, self.rotor_radius_m)

    def blade_torsion_inertia_kgm2(self) -> float:
        """Equivalent rigid-blade inertia about the pitch axis that gives the quoted torsion frequency.

        The rigid blade on the root spring, I_theta theta'' + (K_root + I_p Omega^2) theta = M,
        has nu^2 Omega^2 = (K_root + I_p Omega^2) / I_theta, so
        I_theta = (K_root + I_p Omega^2) / (nu Omega)^2 (paper: nu = 4.38/rev, K_root = 1090 ft lb/deg).
        It stands for the elastic blade's first torsion mode, hence exceeds the blade's own polar
        inertia I_p (docs/swashplate.md).
        """
        stiffness = self.root_spring_Nm_per_rad + self.propeller_inertia_kgm2 * self.omega_rad_s**2
        return stiffness / (self.torsion_frequency_per_rev * self.omega_rad_s) ** 2


def tischenko_mass_kg(coefficient_kg_per_m3: float, blades: int, chord_m: float, radius_m: float) -> float:
    """Tischenko swashplate mass estimate m = W_sp N_b C_b^2 R (paper eq. 27)."""
    return coefficient_kg_per_m3 * blades * chord_m**2 * radius_m
