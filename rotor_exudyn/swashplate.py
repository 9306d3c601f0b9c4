"""Swashplate-servo model of the UH-60A: load and displacement transfer, static control-system
stiffness, 3-DOF dynamics under prescribed pitch-link loads, and the 7-DOF blade-swashplate model.

Source: the seed paper, section "Swashplate Dynamics", eqs. (3)-(27), Figs. 18-22, and section
"Seven-Degree-of-Freedom Blade-Swashplate Coupled Model". The equations are re-derived in
``docs/swashplate.md``, which also lists where they differ from the paper's print (eq. 24).

The swashplate is one rigid thin disk (rotating and stationary rings lumped, as in the paper)
with generalised coordinates q = (z, alpha_x, alpha_y) in the hub frame H (x aft, y starboard,
z up; docs/conventions.md):

* z       heave, + up [m]
* alpha_x longitudinal tilt, + nose up: a rotation about +y_H [rad]
* alpha_y lateral tilt, + roll left: a rotation about +x_H [rad]

A point of the disk at azimuth a (from x_H, counter-clockwise seen from above) and radius rho
then moves up by w = z - alpha_x rho cos a + alpha_y rho sin a = g(a, rho) . q, and by virtual
work a vertical force F at that point contributes F g(a, rho) to the generalised force. Every
transfer below follows from this one row vector g (``disk_rows``).

Glossary (SI): psi azimuth of blade 1 [rad]; phi pitch-link phase (link of a blade at psi sits
at psi + phi) [rad]; r, r_s pitch-link and servo radii [m]; h pitch-horn arm [m]; P_k pitch-link
load of blade k, + tension (pulls the horn down, the swashplate up) [N]; R_f, R_l, R_a servo
loads, + tension (pulls the swashplate down) [N]; y_f, y_l, y_a commanded servo extensions,
+ up [m]; theta_k root pitch of blade k, + nose up [rad]; Omega rotor speed [rad/s].
"""
from __future__ import annotations

import csv
import math
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable

import numpy as np
import scipy.linalg
import scipy.optimize

from rotor_exudyn.analysis.harmonics import Harmonics, harmonics
from rotor_exudyn.conventions import DEG, FT, FT_LBF, FT_LBF_PER_DEG
from rotor_exudyn.inputs.errors import CaseError, unknown_name_problem

BLADES = 4
SERVOS = ("forward", "lateral", "aft")
ROTATION_TERMS = ("gyroscopic", "paper", "none")
DEFAULT_PARAMETERS = Path(__file__).resolve().parent.parent / "data" / "uh60a" / "swashplate.toml"
# Paper, "Dynamic Loading": swashplate natural frequencies at psi = 0 [per rev] by mass [kg].
PAPER_FREQUENCIES_PER_REV = {50.0: (11.6, 22.4, 33.4), 75.0: (9.48, 18.3, 27.24), 85.0: (8.9, 17.2, 25.6)}
# Root aerodynamic pitching moment of a blade at azimuth psi [rad] -> + nose up [N m]; vectorised over arrays of any shape.
RootMoment = Callable[[np.ndarray], np.ndarray]


# --- parameters ---------------------------------------------------------------------------------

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


_TOML_KEYS = {
    "geometry": ("forward_servo_azimuth_deg", "lateral_servo_azimuth_deg", "aft_servo_azimuth_deg",
                 "pitch_link_phase_deg", "servo_radius_m", "pitch_link_radius_m"),
    "servos": ("forward_stiffness_N_per_m", "lateral_stiffness_N_per_m", "aft_stiffness_N_per_m",
               "forward_damping_Ns_per_m", "lateral_damping_Ns_per_m", "aft_damping_Ns_per_m"),
    "pitch_link": ("stiffness_N_per_m", "equivalent_root_spring_ft_lbf_per_deg"),
    "mass": ("mass_kg", "tischenko_coefficient_kg_per_m3", "blades", "mean_chord_m",
             "gyration_ratio", "rotating_mass_fraction"),
    "rotor": ("omega_rad_s", "radius_ft"),
    "blade_torsion": ("frequency_per_rev", "propeller_inertia_kgm2"),
}
_POSITIVE = {"servo_radius_m", "pitch_link_radius_m", "forward_stiffness_N_per_m", "lateral_stiffness_N_per_m",
             "aft_stiffness_N_per_m", "stiffness_N_per_m", "equivalent_root_spring_ft_lbf_per_deg", "mass_kg",
             "tischenko_coefficient_kg_per_m3", "blades", "mean_chord_m", "gyration_ratio", "omega_rad_s",
             "radius_ft", "frequency_per_rev"}


def load_parameters(path: str | Path = DEFAULT_PARAMETERS) -> SwashplateParameters:
    """Read and validate ``swashplate.toml`` (format: docs/swashplate.md, "Parameters").

    Raises
    ------
    CaseError
        Missing file or table, unknown/missing key, non-number, non-positive stiffness, radius,
        mass or inertia ratio, negative damping, a fraction outside [0, 1], a torsion frequency
        <= 0, a blade count other than 4, or servos not at distinct azimuths.
    """
    source = Path(path).resolve()
    if not source.is_file():
        raise CaseError(source, "", "swashplate parameter file not found")
    try:
        document = tomllib.loads(source.read_text())
    except tomllib.TOMLDecodeError as error:
        raise CaseError(source, "", f"TOML syntax error: {error}") from error
    values = {table: _read_table(source, document, table, keys) for table, keys in _TOML_KEYS.items()}
    geometry, servos, mass, rotor, torsion = (values[name] for name in ("geometry", "servos", "mass", "rotor", "blade_torsion"))
    azimuths = tuple(geometry[f"{name}_servo_azimuth_deg"] * DEG for name in SERVOS)
    if abs(np.linalg.det(disk_rows(np.array(azimuths), 1.0))) < 1e-6:
        raise CaseError(source, "geometry", "the three servo azimuths must be distinct (the plate is unsupported)", azimuths)
    if not 0.0 <= mass["rotating_mass_fraction"] <= 1.0:
        raise CaseError(source, "mass.rotating_mass_fraction", "must lie in [0, 1]", mass["rotating_mass_fraction"])
    if mass["blades"] != BLADES:
        raise CaseError(source, "mass.blades", f"the swashplate model is written for {BLADES} blades", mass["blades"])
    link = values["pitch_link"]
    root_spring = link["equivalent_root_spring_ft_lbf_per_deg"] * FT_LBF_PER_DEG
    return SwashplateParameters(
        source=source,
        servo_azimuth_rad=azimuths,
        servo_stiffness_N_per_m=tuple(servos[f"{name}_stiffness_N_per_m"] for name in SERVOS),
        servo_damping_Ns_per_m=tuple(servos[f"{name}_damping_Ns_per_m"] for name in SERVOS),
        servo_radius_m=geometry["servo_radius_m"],
        pitch_link_radius_m=geometry["pitch_link_radius_m"],
        pitch_link_phase_rad=geometry["pitch_link_phase_deg"] * DEG,
        pitch_link_stiffness_N_per_m=link["stiffness_N_per_m"],
        pitch_horn_arm_m=math.sqrt(root_spring / link["stiffness_N_per_m"]),
        mass_kg=mass["mass_kg"],
        gyration_ratio=mass["gyration_ratio"],
        rotating_mass_fraction=mass["rotating_mass_fraction"],
        tischenko_coefficient_kg_per_m3=mass["tischenko_coefficient_kg_per_m3"],
        mean_chord_m=mass["mean_chord_m"],
        omega_rad_s=rotor["omega_rad_s"],
        rotor_radius_m=rotor["radius_ft"] * FT,
        torsion_frequency_per_rev=torsion["frequency_per_rev"],
        propeller_inertia_kgm2=torsion["propeller_inertia_kgm2"],
    )


def _read_table(source: Path, document: dict, table: str, keys: tuple[str, ...]) -> dict[str, float]:
    if not isinstance(document.get(table), dict):
        raise CaseError(source, f"[{table}]", "missing required table")
    entries = document[table]
    for key in entries:
        if key not in keys:
            raise CaseError(source, f"{table}.{key}", unknown_name_problem(f"key in [{table}]", key, keys), key)
    values = {}
    for key in keys:
        if key not in entries:
            raise CaseError(source, f"{table}.{key}", "missing required key")
        value = entries[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise CaseError(source, f"{table}.{key}", "must be a finite number", value)
        if key in _POSITIVE and value <= 0.0:
            raise CaseError(source, f"{table}.{key}", "must be > 0", value)
        if (key.endswith("_damping_Ns_per_m") or key == "propeller_inertia_kgm2") and value < 0.0:
            raise CaseError(source, f"{table}.{key}", "must be >= 0", value)
        values[key] = float(value)
    return values


# --- kinematics and load transfer ---------------------------------------------------------------

def disk_rows(azimuth_rad, radius_m: float) -> np.ndarray:
    """Row vectors g(a, rho) = (1, -rho cos a, rho sin a), shape (..., 3).

    g . q is the upward displacement of the disk point at azimuth a, radius rho; by virtual work
    F g is the generalised force (F_z, M_alpha_x, M_alpha_y) of an upward force F there.
    """
    a = np.asarray(azimuth_rad, dtype=float)
    return np.stack([np.ones_like(a), -radius_m * np.cos(a), radius_m * np.sin(a)], axis=-1)


def pitch_link_azimuths(psi_rad, phase_rad: float) -> np.ndarray:
    """Azimuths psi + 2 pi (k-1)/4 + phi of the four pitch-link attachments, shape (n, 4)."""
    psi = np.atleast_1d(np.asarray(psi_rad, dtype=float))
    return psi[:, None] + 2.0 * np.pi * np.arange(BLADES)[None, :] / BLADES + phase_rad


def servo_rows(params: SwashplateParameters) -> np.ndarray:
    """Matrix G (3x3) whose row s is g(a_s, r_s): servo deflections v = G q."""
    return disk_rows(np.array(params.servo_azimuth_rad), params.servo_radius_m)


@dataclass(frozen=True, eq=False)
class NetPitchLinkLoad:
    """Resultant of the four pitch-link loads on the swashplate, fixed frame H (paper eqs. 3-5).

    Fields
    ------
    P_x_Nm : (n,) moment about +x_H; + lifts the starboard side (rolls left): conjugate to alpha_y
    P_y_Nm : (n,) moment about +y_H; + lifts the nose (pitches up): conjugate to alpha_x
    P_z_N : (n,) net upward force on the swashplate [N]
    """

    P_x_Nm: np.ndarray
    P_y_Nm: np.ndarray
    P_z_N: np.ndarray


def net_pitch_link_load(psi_rad, pitch_link_loads_N, radius_m: float, phase_rad: float) -> NetPitchLinkLoad:
    """Paper eqs. (3)-(5), vectorised: P_x = r sum_k P_k sin(psi_k + phi), P_y = -r sum_k P_k cos(psi_k + phi).

    Parameters
    ----------
    psi_rad : (n,) azimuth of blade 1
    pitch_link_loads_N : (n, 4) P_1..P_4, + tension
    """
    a = pitch_link_azimuths(psi_rad, phase_rad)
    loads = np.atleast_2d(pitch_link_loads_N)
    return NetPitchLinkLoad(P_x_Nm=radius_m * np.sum(loads * np.sin(a), axis=1),
                            P_y_Nm=-radius_m * np.sum(loads * np.cos(a), axis=1),
                            P_z_N=np.sum(loads, axis=1))


def servo_loads_from_reactions(F_z, M_x, M_y, servo_radius_m: float, phase_rad: float) -> np.ndarray:
    """Paper eqs. (15)-(17): servo loads (R_f, R_l, R_a), shape (n, 3), from the net load they carry.

    F_z, M_x, M_y are the force and the moments about +x_H, +y_H that the swashplate passes to
    the servos (pitch-link resultant minus inertia), i.e. sum R_s = F_z, sum R_s y_s = M_x,
    -sum R_s x_s = M_y. Valid for the UH-60A layout only (servos at 90 + phi, 180 + phi, 270 + phi).
    """
    s, c, rs = math.sin(phase_rad), math.cos(phase_rad), servo_radius_m
    F_z, M_x, M_y = (np.asarray(v, dtype=float) for v in (F_z, M_x, M_y))
    R_f = F_z / 2 + (M_x * (s + c) + M_y * (s - c)) / (2 * rs)
    R_l = (M_y * c - M_x * s) / rs
    R_a = F_z / 2 + (M_x * (s - c) - M_y * (s + c)) / (2 * rs)
    return np.stack([R_f, R_l, R_a], axis=-1)


def servo_deflections(z, alpha_x, alpha_y, servo_radius_m: float, phase_rad: float) -> np.ndarray:
    """Paper eqs. (18)-(20) in our tilt names: v_f = z + alpha_y r_s cos phi + alpha_x r_s sin phi, ...

    (The paper prints alpha_x where our roll-left alpha_y stands; see docs/swashplate.md.)
    Returns (v_f, v_l, v_a), shape (n, 3) [m].
    """
    s, c, rs = math.sin(phase_rad), math.cos(phase_rad), servo_radius_m
    z, alpha_x, alpha_y = (np.asarray(v, dtype=float) for v in (z, alpha_x, alpha_y))
    return np.stack([z + rs * (alpha_y * c + alpha_x * s),
                     z + rs * (-alpha_y * s + alpha_x * c),
                     z - rs * (alpha_y * c + alpha_x * s)], axis=-1)


def generalised_pitch_link_force(psi_rad, pitch_link_loads_N, params: SwashplateParameters) -> np.ndarray:
    """Q = sum_k P_k g(psi_k + phi, r), shape (n, 3) = (P_z, P_y, P_x) in the order of q."""
    rows = disk_rows(pitch_link_azimuths(psi_rad, params.pitch_link_phase_rad), params.pitch_link_radius_m)
    return np.einsum("nk,nki->ni", np.atleast_2d(pitch_link_loads_N), rows)


def phase_shifted_blade_loads(reference_load_N) -> np.ndarray:
    """Loads of blades 1-4, (n, 4), from one blade's load sampled on psi_j = 2 pi j / n over a rev.

    Blade k at psi_k = psi + (k-1) 90 deg carries the reference waveform at its own azimuth:
    P_k(psi) = P_ref(psi + (k-1) pi/2). Exact sample shifts when n is a multiple of 4, otherwise
    a Fourier (band-limited) shift.
    """
    samples = np.asarray(reference_load_N, dtype=float)
    n = samples.size
    if n % BLADES == 0:
        return np.stack([np.roll(samples, -k * n // BLADES) for k in range(BLADES)], axis=1)
    spectrum = np.fft.rfft(samples)
    orders = np.arange(spectrum.size)
    return np.stack([np.fft.irfft(spectrum * np.exp(1j * orders * k * 2 * np.pi / BLADES), n)
                     for k in range(BLADES)], axis=1)


# --- static loading (Fig. 19) -------------------------------------------------------------------

@dataclass(frozen=True)
class StaticLoadCase:
    """A static root-moment test of Kufeld and Johnson [25] as simulated by the paper.

    Fields
    ------
    name : label
    moments_Nm : nose-up root moments on blades 1-4 [N m] (the paper's "+1824 ft lb" is nose down)
    baseline_Nm : moments of the state from which the increment is measured [N m]
    measured_blade : 0-based index of the blade whose stiffness (Delta M / Delta theta) is reported
    """

    name: str
    moments_Nm: tuple[float, float, float, float]
    baseline_Nm: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    measured_blade: int = 0


def _nose_down(*ft_lbf: float) -> tuple[float, ...]:
    return tuple(-value * FT_LBF for value in ft_lbf)


STATIC_CASES = (
    StaticLoadCase("collective", _nose_down(1824, 1824, 1824, 1824)),
    StaticLoadCase("reactionless", _nose_down(1824, -1824, 1824, -1824)),
    StaticLoadCase("cyclic loading 1", _nose_down(1824, 1063, 303, 1063), _nose_down(1063, 1063, 1063, 1063), 0),
    StaticLoadCase("cyclic loading 2", _nose_down(1063, 1824, 1063, 303), _nose_down(1063, 1063, 1063, 1063), 1),
)


def servo_stiffness_matrix(params: SwashplateParameters) -> np.ndarray:
    """K_s = sum_s k_s g_s g_s^T = G^T diag(k) G (3x3), servos only."""
    rows = servo_rows(params)
    return rows.T @ np.diag(params.servo_stiffness_N_per_m) @ rows


def root_compliance(psi_rad, params: SwashplateParameters) -> np.ndarray:
    """Root twist per root moment, C = (I / k_pl + B^T K_s^-1 B) / h^2, shape (n, 4, 4) [rad/(N m)].

    Blade k in static equilibrium carries P_k = M_k / h; the link stretches P_k / k_pl and the
    swashplate, loaded by Q = B P on the servos, lifts the link foot by (B^T q)_k, so
    theta_k = (P_k / k_pl + (B^T K_s^-1 B P)_k) / h.
    """
    B = disk_rows(pitch_link_azimuths(psi_rad, params.pitch_link_phase_rad), params.pitch_link_radius_m)  # (n, 4, 3)
    swash = B @ np.linalg.solve(servo_stiffness_matrix(params), np.swapaxes(B, 1, 2))
    return (np.eye(BLADES) / params.pitch_link_stiffness_N_per_m + swash) / params.pitch_horn_arm_m**2


@dataclass(frozen=True, eq=False)
class StaticResponse:
    """Static response of one load case around the azimuth.

    Fields
    ------
    case : StaticLoadCase
    psi_rad : (n,) azimuth of blade 1 [rad]; blade_azimuth_rad : (n,) of the measured blade
    stiffness_Nm_per_rad : (n,) Delta M / Delta theta of the measured blade
    root_twist_rad : (n, 4) twist of every blade under ``moments_Nm``
    servo_deflection_m : (n, 3) (v_f, v_l, v_a) under ``moments_Nm``
    """

    case: StaticLoadCase
    psi_rad: np.ndarray
    blade_azimuth_rad: np.ndarray
    stiffness_Nm_per_rad: np.ndarray
    root_twist_rad: np.ndarray
    servo_deflection_m: np.ndarray


def static_response(case: StaticLoadCase, psi_rad, params: SwashplateParameters) -> StaticResponse:
    """Blade stiffness and servo deflections of a static root-moment case (paper Fig. 19)."""
    psi = np.atleast_1d(np.asarray(psi_rad, dtype=float))
    compliance = root_compliance(psi, params)
    moments, baseline = np.array(case.moments_Nm), np.array(case.baseline_Nm)
    twist = compliance @ moments
    increment = (compliance @ (moments - baseline))[:, case.measured_blade]
    loads = generalised_pitch_link_force(psi, np.tile(moments / params.pitch_horn_arm_m, (psi.size, 1)), params)
    q = np.linalg.solve(servo_stiffness_matrix(params), loads.T).T
    blade_azimuth = np.mod(psi + 2 * np.pi * case.measured_blade / BLADES, 2 * np.pi)
    return StaticResponse(case, psi, blade_azimuth, (moments - baseline)[case.measured_blade] / increment,
                          twist, q @ servo_rows(params).T)


# --- 3-DOF dynamics (Fig. 20) -------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class SwashplateDynamics:
    """Linear time-invariant swashplate in H: M q'' + D q' + K q = Q_pl + G^T (k y + c y').

    Fields
    ------
    mass_kg, omega_rad_s, rotation_terms : as built
    mass_matrix : (3, 3) diag(m, I, I) [kg, kg m^2]
    damping_matrix : (3, 3) servo damping G^T diag(c) G plus gyroscopic coupling (skew)
    stiffness_matrix : (3, 3) servo stiffness (+ pitch links, + the paper's I Omega^2 if chosen)
    servo_rows : (3, 3) G; servo_stiffness_N_per_m, servo_damping_Ns_per_m : (3,)
    """

    mass_kg: float
    omega_rad_s: float
    rotation_terms: str
    mass_matrix: np.ndarray
    damping_matrix: np.ndarray
    stiffness_matrix: np.ndarray
    servo_rows: np.ndarray
    servo_stiffness_N_per_m: np.ndarray
    servo_damping_Ns_per_m: np.ndarray


def gyroscopic_matrix(spin_inertia_kgm2: float, omega_rad_s: float) -> np.ndarray:
    """Gyroscopic coupling of a disk spinning at Omega about +z, in the order (z, alpha_x, alpha_y).

    Angular momentum H = I theta_dot + I_p Omega n with the tilted normal n = (theta_y, -theta_x, 1)
    gives I theta_x'' + I_p Omega theta_y' = M_x, I theta_y'' - I_p Omega theta_x' = M_y, and with
    alpha_x = theta_y, alpha_y = theta_x the rows (alpha_x: -I_p Omega alpha_y', alpha_y: +I_p Omega alpha_x').
    """
    gyro = np.zeros((3, 3))
    gyro[1, 2], gyro[2, 1] = -spin_inertia_kgm2 * omega_rad_s, spin_inertia_kgm2 * omega_rad_s
    return gyro


def pitch_link_support_stiffness(params: SwashplateParameters, psi_rad: float = 0.0) -> np.ndarray:
    """k_pl sum_k g_k g_k^T (3x3): pitch links to rigid, fixed blades. diag(4 k, 2 k r^2, 2 k r^2) for 4 blades."""
    rows = disk_rows(pitch_link_azimuths(psi_rad, params.pitch_link_phase_rad)[0], params.pitch_link_radius_m)
    return params.pitch_link_stiffness_N_per_m * rows.T @ rows


def build_dynamics(params: SwashplateParameters, mass_kg: float, rotation_terms: str = "gyroscopic",
                   with_pitch_links: bool = False) -> SwashplateDynamics:
    """Matrices of the 3-DOF swashplate (docs/swashplate.md, "Equations of motion").

    Parameters
    ----------
    mass_kg : swashplate mass m >= 0; the tilt inertia m (kappa r_s)^2 scales with it
    rotation_terms : "gyroscopic" (derived here: spinning rotating ring, I_p = 2 f I), "paper"
        (paper eqs. 13-14: I Omega^2 added to the tilt stiffness, no gyroscopic coupling) or
        "none" (non-rotating disk)
    with_pitch_links : add the pitch links as springs to rigid, fixed blades
    """
    if rotation_terms not in ROTATION_TERMS:
        raise ValueError(f"rotation_terms must be one of {ROTATION_TERMS}, got {rotation_terms!r}")
    if mass_kg < 0.0:
        raise ValueError(f"mass_kg must be >= 0, got {mass_kg!r}")
    rows = servo_rows(params)
    k, c = np.array(params.servo_stiffness_N_per_m), np.array(params.servo_damping_Ns_per_m)
    inertia, omega = params.tilt_inertia_kgm2(mass_kg), params.omega_rad_s
    stiffness = rows.T @ np.diag(k) @ rows
    damping = rows.T @ np.diag(c) @ rows
    if rotation_terms == "gyroscopic":
        damping = damping + gyroscopic_matrix(2.0 * params.rotating_mass_fraction * inertia, omega)
    elif rotation_terms == "paper":
        stiffness = stiffness + np.diag([0.0, inertia * omega**2, inertia * omega**2])
    if with_pitch_links:
        stiffness = stiffness + pitch_link_support_stiffness(params)
    return SwashplateDynamics(mass_kg, omega, rotation_terms, np.diag([mass_kg, inertia, inertia]), damping,
                              stiffness, rows, k, c)


def natural_frequencies_per_rev(dynamics: SwashplateDynamics) -> np.ndarray:
    """Undamped natural frequencies (servo damping left out, gyroscopic coupling kept) [per rev], rising.

    Eigenvalues of the first-order form of M q'' + G q' + K q = 0; the system is time-invariant
    in H, so the paper's "at 0 deg azimuth" makes no difference here.
    """
    if dynamics.mass_kg <= 0.0:
        raise ValueError("a massless swashplate has no natural frequencies (pure force transfer)")
    rows = dynamics.servo_rows
    gyro = dynamics.damping_matrix - rows.T @ np.diag(dynamics.servo_damping_Ns_per_m) @ rows
    m_inv = np.linalg.inv(dynamics.mass_matrix)
    state = np.block([[np.zeros((3, 3)), np.eye(3)], [-m_inv @ dynamics.stiffness_matrix, -m_inv @ gyro]])
    eigenvalues = np.linalg.eigvals(state)
    return np.sort(np.abs(eigenvalues.imag[eigenvalues.imag > 0.0]))[:3] / dynamics.omega_rad_s


@dataclass(frozen=True, eq=False)
class ServoLoadSolution:
    """Periodic response of the swashplate to prescribed pitch-link loads, one revolution.

    Fields
    ------
    mass_kg : swashplate mass [kg]
    psi_rad : (n,) azimuth of blade 1, uniformly spaced from 0 [rad]
    pitch_link_loads_N : (n, 4) P_1..P_4 [N]
    displacement, velocity, acceleration : (n, 3) q = (z, alpha_x, alpha_y) [m, rad] and its
        time derivatives [/s, /s^2]
    servo_loads_N : (n, 3) (R_f, R_l, R_a), + tension [N]
    """

    mass_kg: float
    psi_rad: np.ndarray
    pitch_link_loads_N: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    servo_loads_N: np.ndarray

    def servo_harmonics(self, n_max: int) -> tuple[Harmonics, Harmonics, Harmonics]:
        """Harmonics 0..n_max of R_f, R_l, R_a (docs/conventions.md)."""
        return tuple(harmonics(self.servo_loads_N[:, s], n_max) for s in range(3))


def solve_servo_loads(dynamics: SwashplateDynamics, params: SwashplateParameters, reference_load_N,
                      servo_extension_m=(0.0, 0.0, 0.0)) -> ServoLoadSolution:
    """Periodic servo loads under phase-shifted pitch-link loads, solved harmonic by harmonic.

    The system is linear and time-invariant in H, so each harmonic n of the generalised force
    Q(psi) = sum_k P_k g(psi_k + phi, r) is answered exactly by
    q_n = (K - (n Omega)^2 M + i n Omega D)^-1 Q_n (Nyquist bin of an even sample count: the
    i n Omega terms are dropped, keeping its static balance exact). Servo loads follow from
    R_s = k_s (v_s - y_s) + c_s v_s'.

    Parameters
    ----------
    reference_load_N : (n,) pitch-link load of blade 1 at psi_j = 2 pi j / n, + tension [N]
    servo_extension_m : steady commanded servo extensions (y_f, y_l, y_a) [m]
    """
    loads = phase_shifted_blade_loads(reference_load_N)
    n = loads.shape[0]
    psi = 2.0 * np.pi * np.arange(n) / n
    y = np.asarray(servo_extension_m, dtype=float)
    force = generalised_pitch_link_force(psi, loads, params) + dynamics.servo_rows.T @ (dynamics.servo_stiffness_N_per_m * y)
    spectrum = np.fft.rfft(force, axis=0)
    omega_n = np.arange(spectrum.shape[0]) * dynamics.omega_rad_s
    rate = 1j * omega_n
    if n % 2 == 0:
        rate[-1] = 0.0
    impedance = (dynamics.stiffness_matrix[None] - omega_n[:, None, None] ** 2 * dynamics.mass_matrix[None]
                 + rate[:, None, None] * dynamics.damping_matrix[None])
    response = np.linalg.solve(impedance, spectrum[..., None])[..., 0]
    q, q_dot, q_ddot = (np.fft.irfft(factor[:, None] * response, n, axis=0)
                        for factor in (np.ones_like(rate), rate, -omega_n**2 + 0j))
    servo = (q @ dynamics.servo_rows.T - y) * dynamics.servo_stiffness_N_per_m \
        + (q_dot @ dynamics.servo_rows.T) * dynamics.servo_damping_Ns_per_m
    return ServoLoadSolution(dynamics.mass_kg, psi, loads, q, q_dot, q_ddot, servo)


@dataclass(frozen=True, eq=False)
class GyrationFit:
    """Tilt inertia identified from the paper's natural frequencies.

    Fields
    ------
    gyration_ratio : kappa = radius of gyration / r_s [-]
    rotation_terms : model form used
    masses_kg : masses of the quoted frequencies
    paper_per_rev, model_per_rev : (len(masses), 3) [per rev]
    """

    gyration_ratio: float
    rotation_terms: str
    masses_kg: tuple[float, ...]
    paper_per_rev: np.ndarray
    model_per_rev: np.ndarray

    @property
    def max_relative_error(self) -> float:
        return float(np.max(np.abs(self.model_per_rev / self.paper_per_rev - 1.0)))


def identify_gyration_ratio(params: SwashplateParameters, rotation_terms: str = "paper",
                            paper=PAPER_FREQUENCIES_PER_REV) -> GyrationFit:
    """Least-squares kappa (one parameter) reproducing all quoted frequencies (relative errors).

    Servo stiffnesses and geometry are fixed; kappa is the only unknown once I_xx = I_yy = m
    (kappa r_s)^2, since the frequencies depend on r_s only through kappa.
    """
    masses = tuple(paper)
    quoted = np.array([paper[m] for m in masses])

    def model(kappa: float) -> np.ndarray:
        trial = _with_gyration(params, kappa)
        return np.array([natural_frequencies_per_rev(build_dynamics(trial, m, rotation_terms)) for m in masses])

    fit = scipy.optimize.least_squares(lambda p: (model(p[0]) / quoted - 1.0).ravel(), [params.gyration_ratio],
                                       bounds=(1e-3, 10.0), xtol=1e-12, ftol=1e-12)
    kappa = float(fit.x[0])
    return GyrationFit(kappa, rotation_terms, masses, quoted, model(kappa))


def _with_gyration(params: SwashplateParameters, kappa: float) -> SwashplateParameters:
    return replace(params, gyration_ratio=kappa)


# --- 7-DOF blade-swashplate model (Fig. 22) -----------------------------------------------------

def fourier_differentiation_matrix(n_points: int) -> np.ndarray:
    """Spectral d/dpsi on n (odd) equispaced points of one period (Trefethen, Spectral Methods in MATLAB, ch. 3)."""
    if n_points % 2 == 0 or n_points < 3:
        raise ValueError(f"n_points must be odd and >= 3, got {n_points}")
    offset = np.arange(n_points)[:, None] - np.arange(n_points)[None, :]
    with np.errstate(divide="ignore"):
        matrix = 0.5 * (-1.0) ** offset / np.sin(offset * np.pi / n_points)
    matrix[offset == 0] = 0.0
    return matrix


@dataclass(frozen=True, eq=False)
class CoupledSolution:
    """Periodic response of the 7-DOF model, one revolution (blade 1 azimuth psi_j = 2 pi j / n).

    Fields
    ------
    psi_rad : (n,); servo_extension_m : (3,) (y_f, y_l, y_a) [m]
    swashplate : (n, 3) q = (z, alpha_x, alpha_y) [m, rad]
    root_pitch_rad : (n, 4) theta_1..theta_4, + nose up [rad]
    pitch_link_loads_N : (n, 4) P_k = k_pl (h theta_k - g_k . q), + tension [N]
    servo_loads_N : (n, 3) (R_f, R_l, R_a) [N]
    """

    psi_rad: np.ndarray
    servo_extension_m: np.ndarray
    swashplate: np.ndarray
    root_pitch_rad: np.ndarray
    pitch_link_loads_N: np.ndarray
    servo_loads_N: np.ndarray

    def root_pitch_controls_rad(self, blade: int = 0) -> np.ndarray:
        """(theta_0, theta_1c, theta_1s) of theta_k(psi_k) = theta_0 + theta_1c cos psi_k + theta_1s sin psi_k."""
        return _controls(self.root_pitch_rad[:, blade], self.psi_rad + 2 * np.pi * blade / BLADES)


def _controls(theta: np.ndarray, azimuth: np.ndarray) -> np.ndarray:
    n = theta.shape[0]
    return np.array([theta.mean(axis=0), 2.0 / n * np.cos(azimuth) @ theta, 2.0 / n * np.sin(azimuth) @ theta])


@dataclass(frozen=True, eq=False)
class CoupledModel:
    """7-DOF matrices x = (z, alpha_x, alpha_y, theta_1..theta_4): M x'' + D x' + K(psi) x = F(psi).

    Fields
    ------
    params : SwashplateParameters; swashplate : SwashplateDynamics (servos only)
    mass_matrix, damping_matrix : (7, 7)
    """

    params: SwashplateParameters
    swashplate: SwashplateDynamics
    mass_matrix: np.ndarray
    damping_matrix: np.ndarray

    def stiffness(self, psi_rad) -> np.ndarray:
        """K(psi), (n, 7, 7): servos, pitch links k_pl (h theta_k - g_k . q)^2 / 2, root propeller moment."""
        p = self.params
        rows = disk_rows(pitch_link_azimuths(psi_rad, p.pitch_link_phase_rad), p.pitch_link_radius_m)  # (n, 4, 3)
        k, h = p.pitch_link_stiffness_N_per_m, p.pitch_horn_arm_m
        blade = (k * h**2 + p.propeller_inertia_kgm2 * p.omega_rad_s**2) * np.eye(BLADES)
        matrix = np.zeros((rows.shape[0], 7, 7))
        matrix[:, :3, :3] = self.swashplate.stiffness_matrix + k * np.swapaxes(rows, 1, 2) @ rows
        matrix[:, :3, 3:] = -k * h * np.swapaxes(rows, 1, 2)
        matrix[:, 3:, :3] = -k * h * rows
        matrix[:, 3:, 3:] = blade
        return matrix

    def pitch_link_loads(self, psi_rad, state: np.ndarray) -> np.ndarray:
        """P_k = k_pl (h theta_k - g(psi_k + phi, r) . q), (n, 4) [N], from states (n, 7)."""
        p = self.params
        rows = disk_rows(pitch_link_azimuths(psi_rad, p.pitch_link_phase_rad), p.pitch_link_radius_m)
        foot = np.einsum("nki,ni->nk", rows, state[:, :3])
        return p.pitch_link_stiffness_N_per_m * (p.pitch_horn_arm_m * state[:, 3:] - foot)

    def blade_forces(self, psi_rad, aero_moment: RootMoment) -> np.ndarray:
        """F(psi) of the aerodynamic root moments M_aero(psi_k) on blades 1-4, (n, 7)."""
        force = np.zeros((np.size(psi_rad), 7))
        force[:, 3:] = aero_moment(pitch_link_azimuths(psi_rad, 0.0))
        return force

    def servo_forces(self) -> np.ndarray:
        """dF/dy (7, 3): a servo extension y_s pushes with k_s y_s g_s."""
        force = np.zeros((7, 3))
        force[:3] = self.swashplate.servo_rows.T * self.swashplate.servo_stiffness_N_per_m
        return force


def build_coupled_model(params: SwashplateParameters, mass_kg: float | None = None,
                        rotation_terms: str = "gyroscopic") -> CoupledModel:
    """7-DOF model: the 3-DOF swashplate (default mass ``params.mass_kg``) and four rigid torsion blades."""
    swashplate = build_dynamics(params, params.mass_kg if mass_kg is None else mass_kg, rotation_terms)
    mass = scipy.linalg.block_diag(swashplate.mass_matrix, params.blade_torsion_inertia_kgm2() * np.eye(BLADES))
    damping = scipy.linalg.block_diag(swashplate.damping_matrix, np.zeros((BLADES, BLADES)))
    return CoupledModel(params, swashplate, mass, damping)


def _collocation_matrix(model: CoupledModel, psi: np.ndarray) -> np.ndarray:
    """Fourier collocation of M x'' + D x' + K(psi) x over one period: (7n, 7n), state index j*7 + i."""
    omega = model.params.omega_rad_s
    diff = fourier_differentiation_matrix(psi.size)
    matrix = omega**2 * np.kron(diff @ diff, model.mass_matrix) + omega * np.kron(diff, model.damping_matrix)
    stiffness = model.stiffness(psi)
    for j in range(psi.size):
        matrix[7 * j:7 * j + 7, 7 * j:7 * j + 7] += stiffness[j]
    return matrix


def solve_coupled_periodic(model: CoupledModel, aero_moment: RootMoment, servo_extension_m=(0.0, 0.0, 0.0),
                           n_points: int = 91) -> CoupledSolution:
    """Periodic response of the 7-DOF model for given servo extensions (Fourier collocation)."""
    return _coupled_responses(model, aero_moment, n_points).with_servos(np.asarray(servo_extension_m, float))


@dataclass(frozen=True, eq=False)
class _Superposition:
    """Periodic states of the aero load alone and of unit servo extensions (the model is linear)."""

    model: CoupledModel
    psi: np.ndarray
    aero: np.ndarray        # (n, 7)
    per_servo: np.ndarray   # (3, n, 7)

    def with_servos(self, y: np.ndarray) -> CoupledSolution:
        state = self.aero + np.tensordot(y, self.per_servo, axes=1)
        sw = self.model.swashplate
        servo_loads = (state[:, :3] @ sw.servo_rows.T - y) * sw.servo_stiffness_N_per_m
        # servo damping acts on v' alone (y is steady): spectral derivative of the periodic samples
        rate = fourier_differentiation_matrix(self.psi.size) @ state[:, :3] * self.model.params.omega_rad_s
        servo_loads = servo_loads + (rate @ sw.servo_rows.T) * sw.servo_damping_Ns_per_m
        return CoupledSolution(self.psi, y, state[:, :3], state[:, 3:], self.model.pitch_link_loads(self.psi, state),
                               servo_loads)


def _coupled_responses(model: CoupledModel, aero_moment: RootMoment, n_points: int) -> _Superposition:
    psi = 2.0 * np.pi * np.arange(n_points) / n_points
    lu = scipy.linalg.lu_factor(_collocation_matrix(model, psi))
    rhs = np.column_stack([model.blade_forces(psi, aero_moment).ravel()]
                          + [np.tile(model.servo_forces()[:, s], n_points) for s in range(3)])
    states = scipy.linalg.lu_solve(lu, rhs).reshape(n_points, 7, 4)
    return _Superposition(model, psi, states[..., 0], np.moveaxis(states[..., 1:], 2, 0))


@dataclass(frozen=True, eq=False)
class TrimResult:
    """Steady servo extensions giving blade 1 the target root pitch controls.

    Fields
    ------
    target_rad, achieved_rad : (theta_0, theta_1c, theta_1s) [rad]
    servo_extension_m : (y_f, y_l, y_a) [m]
    solution : CoupledSolution with those extensions
    """

    target_rad: np.ndarray
    achieved_rad: np.ndarray
    servo_extension_m: np.ndarray
    solution: CoupledSolution


def trim_servo_extensions(model: CoupledModel, target_controls_rad, aero_moment: RootMoment,
                          n_points: int = 91) -> TrimResult:
    """Servo extensions (y_f, y_l, y_a) whose periodic response has the target root pitch.

    Linear superposition: theta(y) = theta_aero + J y with J from three unit-extension solutions
    sharing one factorisation; y = J^-1 (target - theta_aero). The root pitch includes the
    pitch-link and servo flexibility under the aerodynamic moment and the propeller moment.
    """
    superposition = _coupled_responses(model, aero_moment, n_points)
    base = _controls(superposition.aero[:, 3], superposition.psi)   # blade 1
    jacobian = np.column_stack([_controls(superposition.per_servo[s][:, 3], superposition.psi) for s in range(3)])
    target = np.asarray(target_controls_rad, dtype=float)
    y = np.linalg.solve(jacobian, target - base)
    solution = superposition.with_servos(y)
    return TrimResult(target, solution.root_pitch_controls_rad(), y, solution)


def periodic_interpolant(psi_deg, values) -> RootMoment:
    """Band-limited (Fourier) interpolant of uniformly sampled one-revolution data, psi from 0.

    The airloads module can hand its integrated root moment to the 7-DOF model through this.
    """
    samples = np.asarray(values, dtype=float)
    n = samples.size
    spectrum = np.fft.rfft(samples) / n
    orders = np.arange(spectrum.size)
    weight = np.where((orders == 0) | ((n % 2 == 0) & (orders == n // 2)), 1.0, 2.0)
    start = float(np.asarray(psi_deg, dtype=float)[0]) * DEG

    def evaluate(psi_rad):
        phase = np.multiply.outer(np.asarray(psi_rad, dtype=float) - start, orders)
        return (np.exp(1j * phase) * (weight * spectrum)).real.sum(axis=-1)

    return evaluate


# --- pitch-link load file (CLI input) -----------------------------------------------------------

@dataclass(frozen=True, eq=False)
class PitchLinkLoadTable:
    """One revolution of blade 1's pitch-link load read from CSV ``psi_deg,P_N``.

    Fields
    ------
    source : Path; provenance : text of the ``# provenance:`` comment, or None
    psi_rad : (n,) uniformly spaced from 0 [rad]; load_N : (n,) + tension [N]
    """

    source: Path
    provenance: str | None
    psi_rad: np.ndarray
    load_N: np.ndarray


PITCH_LINK_COLUMNS = ("psi_deg", "P_N")
MIN_SAMPLES = 8
SPACING_RTOL = 1e-6


def load_pitch_link_loads(path: str | Path) -> PitchLinkLoadTable:
    """Read and validate a pitch-link load CSV (format: docs/swashplate.md, "Pitch-link load file").

    Raises
    ------
    CaseError
        Missing file, wrong header, non-numeric/NaN value, psi not starting at 0, not rising
        uniformly, reaching 360 deg, or not covering one revolution in whole steps.
    """
    source = Path(path).resolve()
    if not source.is_file():
        raise CaseError(source, "", "pitch-link load file not found")
    provenance, rows = None, []
    try:
        lines = source.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as error:
        raise CaseError(source, "", f"cannot read as a text CSV file: {error}") from None
    for line_number, line in enumerate(lines, start=1):
        text = line.strip()
        if text.startswith("#"):
            body = text.lstrip("#").strip()
            if body.lower().startswith("provenance:") and provenance is None:
                provenance = body.split(":", 1)[1].strip()
            continue
        if text:
            rows.append((line_number, next(csv.reader([text]))))
    if not rows:
        raise CaseError(source, "", "no header row psi_deg,P_N")
    (header_line, header), data = rows[0], rows[1:]
    names = tuple(name.strip() for name in header)
    if names != PITCH_LINK_COLUMNS:
        raise CaseError(source, f"line {header_line}", f"header must be {','.join(PITCH_LINK_COLUMNS)}", ",".join(names))
    if len(data) < MIN_SAMPLES:
        raise CaseError(source, "", f"needs at least {MIN_SAMPLES} data rows over one revolution", len(data))
    values = np.array([_csv_row(source, line, row, index) for index, (line, row) in enumerate(data, start=1)])
    _check_azimuths(source, [line for line, _ in data], values[:, 0])
    return PitchLinkLoadTable(source, provenance, values[:, 0] * DEG, values[:, 1])


def _csv_row(source: Path, line: int, row: list[str], index: int) -> tuple[float, float]:
    where = f"line {line} (data row {index})"
    if len(row) != 2:
        raise CaseError(source, where, "must have 2 values (psi_deg,P_N)", ",".join(row))
    numbers = []
    for column, text in zip(PITCH_LINK_COLUMNS, row):
        try:
            value = float(text)
        except ValueError:
            raise CaseError(source, f"{where}, column '{column}'", "is not a number", text.strip()) from None
        if not math.isfinite(value):
            raise CaseError(source, f"{where}, column '{column}'", "must be finite (no NaN/inf)", text.strip())
        numbers.append(value)
    return numbers[0], numbers[1]


def _check_azimuths(source: Path, lines: list[int], psi_deg: np.ndarray) -> None:
    if abs(psi_deg[0]) > 1e-9:
        raise CaseError(source, f"line {lines[0]} (data row 1), column 'psi_deg'", "must start at 0", psi_deg[0])
    if psi_deg[-1] >= 360.0 - SPACING_RTOL * 360.0:
        raise CaseError(source, f"line {lines[-1]} (data row {psi_deg.size}), column 'psi_deg'",
                        "must be < 360 (one revolution, psi = 360 repeats psi = 0)", psi_deg[-1])
    step = 360.0 / psi_deg.size
    for index in range(1, psi_deg.size):
        if abs(psi_deg[index] - psi_deg[index - 1] - step) > SPACING_RTOL * 360.0:
            raise CaseError(source, f"line {lines[index]} (data row {index + 1}), column 'psi_deg'",
                            f"psi must rise uniformly by 360/{psi_deg.size} = {step:g} deg over one revolution "
                            "(from 0, below 360)", psi_deg[index])
