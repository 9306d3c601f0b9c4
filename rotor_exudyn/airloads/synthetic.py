"""SYNTHETIC flight-case data: quasi-steady blade-element airloads and a nonlinear lag damper.

The UH-60A flight-test airloads and damper force (counters 8534 and 9017) are not public. This
module makes physically reasonable stand-ins so that every model runs out of the box. Everything
it writes is labelled ``synthetic (...)``; nothing here is, or approximates in detail, flight data.
Run: ``rotor-exudyn synth-airloads data/uh60a/c8534/case.toml [--out-dir DIR]``. All parameters
live in the ``[synthetic]`` table of the case file and are described in
``docs/flight_case_format.md`` (section "Synthetic stand-ins").

Model (rigid articulated blade, flap only; r from the rotor centre, e the hinge radius)
--------------------------------------------------------------------------------------------
Flapping      beta(psi) = beta_0 + beta_1c cos psi + beta_1s sin psi, beta' = d beta / d psi.
Velocities    U_T = Omega r + mu Omega R sin psi
              U_P = Omega R lambda(r, psi) + Omega (r - e) beta' + mu Omega R beta cos psi
Inflow        Drees linear inflow (Drees 1949, as tabulated with the other linear inflow models
              in Leishman, Principles of Helicopter Aerodynamics, 2nd ed., 2006, ch. 3):
              lambda = mu tan alpha_d + lambda_i (1 + k_x (r/R) cos psi + k_y (r/R) sin psi),
              k_x = (4/3)(1 - cos chi - 1.8 mu^2) / sin chi, k_y = -2 mu, chi = atan2(mu, lambda_0),
              lambda_0 = mu tan alpha_d + lambda_i, with Glauert's momentum inflow
              lambda_i = C_T / (2 sqrt(mu^2 + lambda_0^2)) for the target C_T = (C_W/sigma) sigma,
              solved by fixed-point iteration. alpha_d is the forward tilt of the disc (hub
              plane) into the free stream; psi = 0 is downstream (over the tail).
Airfoil       alpha = theta - atan2(U_P, U_T) (wrapped to (-pi, pi]), M = sqrt(U_T^2 + U_P^2) / a,
              theta = theta_0 + theta_1c cos psi + theta_1s sin psi + theta_tw(r) (paper's root
              pitch controls plus the Davis twist table).
              attached (|alpha| <= alpha_s):  c_l = a_0 alpha / sqrt(1 - min(M, M_cap)^2),
                  c_d = c_d0 + k_d alpha^2, c_m = c_m0 (about the quarter chord);
              stall angle alpha_s = c_lmax(M) / slope, c_lmax(M) = c_lmax - dc_lmax/dM (M - M_0)
                  clipped to [c_lmax_min, c_lmax];
              stalled: |c_l| = max(c_lmax - k_post (|alpha| - alpha_s),
                  min(1, c_lmax) |sin 2 alpha|) (linear drop to the flat plate), c_d rises from
                  its stall value to 2 + c_d0 at 90 deg as sin^2 alpha, and the centre of pressure
                  moves from the quarter to the mid chord over Delta alpha_m:
                  c_m = c_m0 - 0.25 c_n min((|alpha| - alpha_s) / Delta alpha_m, 1)
                  (the nose-down stall break);
              reversed flow (|alpha| > 90 deg): flat plate c_l = sin 2 alpha,
                  c_d = c_d0 + 2 sin^2 alpha, c_m = c_m0 - 0.25 c_n.
              No dynamic stall, no unsteady aerodynamics, no tip loss, no transonic drag rise.
Section loads q = rho (U_T^2 + U_P^2) / 2; F_n = q c (c_l cos alpha + c_d sin alpha) (+ up),
              F_c = q c (c_d cos alpha - c_l sin alpha) (+ towards the trailing edge),
              M = q c^2 c_m (+ nose up, about the quarter chord).
Flap balance  Harmonic balance of I_beta Omega^2 (beta'' + nu_beta^2 beta) = M_beta(psi) with
              M_beta = int (r - e) F_z dr the aerodynamic flap moment of the *written dataset*
              (station values, linear spanwise interpolation, zero at root cut-out and tip),
              nu_beta^2 = 1 + e S_beta / I_beta; gravity neglected.
Trim          Unknowns alpha_d, beta_0, beta_1c, beta_1s; equations: the three flap harmonics and
              C_T/sigma of the written dataset (airloads.integrate_rotor) = C_W/sigma. The
              controls are the paper's and stay fixed: the **inflow** (through the disc tilt
              alpha_d) is what is adjusted to reach the flight's thrust.
Damper        A prescribed lag-angle history zeta(psi) = sum_{n=1,2} (zeta_nc cos n psi +
              zeta_ns sin n psi) (+ lag), stroke rate v = d_arm Omega dzeta/dpsi (the damper is
              taken to extend when the blade lags), and a blow-off damper: F = c_1 v for
              |v| <= F_bo / c_1, else F = sign(v) (F_bo + c_2 (|v| - F_bo / c_1)); F + tension.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.airloads import (
    CHORD,
    FLIGHT_TEST_STATIONS_R_OVER_R,
    GENERATOR_TABLE,
    MOMENT,
    NORMAL,
    AirloadField,
    AirloadGrid,
    DamperForce,
    FlightCaseSpec,
    Provenance,
    integrate_rotor,
    write_airload_grid,
    write_damper_force,
)
from rotor_exudyn.conventions import DEG
from rotor_exudyn.inputs.toml_table import TomlTable, read_toml

TOP_KEYS = ("azimuth_points", "damper_azimuth_points", "stations_r_over_R", "airfoil", "flap",
            "damper")
AIRFOIL_KEYS = ("lift_slope_per_rad", "mach_cap", "cl_max", "cl_max_mach_start", "cl_max_per_mach",
                "cl_max_min", "post_stall_slope_per_rad", "cd0", "cd_alpha2_per_rad2", "cm0",
                "cm_stall_range_deg")
FLAP_KEYS = ("hinge_offset_m", "inertia_kg_m2", "first_moment_kg_m")
DAMPER_KEYS = ("arm_m", "linear_damping_N_s_per_m", "blowoff_force_N",
               "post_blowoff_damping_N_s_per_m", "lag_1c_deg", "lag_1s_deg", "lag_2c_deg",
               "lag_2s_deg")
MIN_AZIMUTH_POINTS = 72          # 5 deg, the coarsest resolution the issue allows
INFLOW_TOLERANCE = 1e-14
INFLOW_MAX_ITERATIONS = 200
TRIM_XTOL = 1e-12
TILT_SCAN_DEG = (-10.0, 30.0, 2.0)  # first, last, step of the disc-tilt bracket scan
THRUST_TOLERANCE = 0.05          # the acceptance: C_T/sigma within 5 % of C_W/sigma
SYNTHETIC_LABEL = "SYNTHETIC stand-in, NOT UH-60A flight-test data"


# ================================================================================================
# Parameters
# ================================================================================================

@dataclass(frozen=True)
class AirfoilModel:
    """Quasi-steady airfoil with compressibility and static stall (see the module docstring).

    Attributes
    ----------
    lift_slope_per_rad : float
        Incompressible lift-curve slope a_0 [1/rad].
    mach_cap : float
        Mach number above which the Prandtl-Glauert factor 1/sqrt(1 - M^2) is frozen.
    cl_max, cl_max_mach_start, cl_max_per_mach, cl_max_min : float
        c_lmax(M) = cl_max - cl_max_per_mach (M - cl_max_mach_start), within [cl_max_min, cl_max].
    post_stall_slope_per_rad : float
        Drop of c_l per radian beyond the stall angle [1/rad].
    cd0, cd_alpha2_per_rad2 : float
        Attached-flow drag c_d = cd0 + cd_alpha2 alpha^2.
    cm0 : float
        Quarter-chord pitching moment in attached flow.
    cm_stall_range_rad : float
        Angle beyond stall over which the centre of pressure moves to mid chord [rad].
    """

    lift_slope_per_rad: float
    mach_cap: float
    cl_max: float
    cl_max_mach_start: float
    cl_max_per_mach: float
    cl_max_min: float
    post_stall_slope_per_rad: float
    cd0: float
    cd_alpha2_per_rad2: float
    cm0: float
    cm_stall_range_rad: float

    def lift_slope(self, mach) -> np.ndarray:
        """Compressible lift-curve slope a_0 / sqrt(1 - min(M, M_cap)^2) [1/rad]."""
        capped = np.minimum(mach, self.mach_cap)
        return self.lift_slope_per_rad / np.sqrt(1.0 - capped**2)

    def cl_max_at(self, mach) -> np.ndarray:
        """Maximum lift coefficient at Mach number M."""
        value = self.cl_max - self.cl_max_per_mach * (np.asarray(mach) - self.cl_max_mach_start)
        return np.clip(value, self.cl_max_min, self.cl_max)

    def coefficients(self, alpha_rad, mach) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(c_l, c_d, c_m about the quarter chord) at angles of attack in (-pi, pi] and Mach M."""
        alpha = np.asarray(alpha_rad, dtype=float)
        slope = self.lift_slope(mach)
        stall = self.cl_max_at(mach) / slope
        size, sign = np.abs(alpha), np.sign(alpha)
        attached = size <= stall
        reversed_flow = size > 0.5 * np.pi
        cd_stall = self.cd0 + self.cd_alpha2_per_rad2 * stall**2
        # Stalled, forward flow: linear drop of c_l to the flat plate, sin^2 rise of c_d to 2.
        # The flat-plate floor is capped at c_lmax so that c_l never rises above it after stall.
        cl_max = self.cl_max_at(mach)
        cl_stalled = sign * np.maximum(cl_max - self.post_stall_slope_per_rad * (size - stall),
                                       np.minimum(1.0, cl_max) * np.abs(np.sin(2.0 * alpha)))
        sin2, sin2_stall = np.sin(alpha)**2, np.sin(stall)**2
        cd_stalled = (cd_stall + (2.0 + self.cd0 - cd_stall) * (sin2 - sin2_stall)
                      / (1.0 - sin2_stall))
        cl = np.where(attached, slope * alpha,
                      np.where(reversed_flow, np.sin(2.0 * alpha), cl_stalled))
        cd = np.where(attached, self.cd0 + self.cd_alpha2_per_rad2 * alpha**2,
                      np.where(reversed_flow, self.cd0 + 2.0 * sin2, cd_stalled))
        cn = cl * np.cos(alpha) + cd * np.sin(alpha)
        shift = np.where(reversed_flow, 1.0,
                         np.clip((size - stall) / self.cm_stall_range_rad, 0.0, 1.0))
        cm = self.cm0 - 0.25 * cn * shift
        return cl, cd, cm


@dataclass(frozen=True)
class FlapModel:
    """Rigid articulated flapping blade.

    Attributes
    ----------
    hinge_offset_m : float
        Flap hinge radius e [m].
    inertia_kg_m2 : float
        I_beta = int m (r - e)^2 dr about the hinge [kg m^2].
    first_moment_kg_m : float
        S_beta = int m (r - e) dr [kg m].
    """

    hinge_offset_m: float
    inertia_kg_m2: float
    first_moment_kg_m: float

    @property
    def nu_squared(self) -> float:
        """nu_beta^2 = 1 + e S_beta / I_beta (rotating flap frequency squared, /rev^2)."""
        return 1.0 + self.hinge_offset_m * self.first_moment_kg_m / self.inertia_kg_m2


@dataclass(frozen=True)
class DamperModel:
    """Blow-off lag damper driven by a prescribed lag history (see the module docstring).

    Attributes
    ----------
    arm_m : float
        Stroke per lag angle, d_arm [m/rad].
    linear_damping_N_s_per_m : float
        c_1, below blow-off.
    blowoff_force_N : float
        F_bo, the force at which the relief valve opens.
    post_blowoff_damping_N_s_per_m : float
        c_2, above blow-off.
    lag_harmonics_rad : tuple of float
        (zeta_1c, zeta_1s, zeta_2c, zeta_2s), + lag [rad].
    """

    arm_m: float
    linear_damping_N_s_per_m: float
    blowoff_force_N: float
    post_blowoff_damping_N_s_per_m: float
    lag_harmonics_rad: tuple[float, float, float, float]

    def lag_rate(self, psi_rad, omega_rad_s: float) -> np.ndarray:
        """d zeta / dt = Omega sum n (-zeta_nc sin n psi + zeta_ns cos n psi) [rad/s]."""
        z1c, z1s, z2c, z2s = self.lag_harmonics_rad
        slope = (-z1c * np.sin(psi_rad) + z1s * np.cos(psi_rad)
                 + 2.0 * (-z2c * np.sin(2.0 * psi_rad) + z2s * np.cos(2.0 * psi_rad)))
        return omega_rad_s * slope

    def force(self, stroke_rate_m_s) -> np.ndarray:
        """Damper force (+ tension) for a stroke rate (+ extension) [N]."""
        rate = np.asarray(stroke_rate_m_s, dtype=float)
        c1, c2 = self.linear_damping_N_s_per_m, self.post_blowoff_damping_N_s_per_m
        knee = self.blowoff_force_N / c1
        blown = np.sign(rate) * (self.blowoff_force_N + c2 * (np.abs(rate) - knee))
        return np.where(np.abs(rate) <= knee, c1 * rate, blown)


@dataclass(frozen=True)
class SyntheticSpec:
    """The ``[synthetic]`` table of a flight case.

    Attributes
    ----------
    source : Path
    azimuth_points, damper_azimuth_points : int
        Uniform azimuths per revolution of the two files.
    stations_r_over_R : tuple of float
        Radial stations of the airload file.
    airfoil : AirfoilModel
    flap : FlapModel
    damper : DamperModel
    """

    source: Path
    azimuth_points: int
    damper_azimuth_points: int
    stations_r_over_R: tuple[float, ...]
    airfoil: AirfoilModel
    flap: FlapModel
    damper: DamperModel


@dataclass(frozen=True)
class Trim:
    """Solution of the synthetic trim.

    Attributes
    ----------
    disc_tilt_rad : float
        alpha_d, + disc tilted forward (nose down) into the free stream [rad].
    inflow_ratio, induced_inflow_ratio : float
        lambda_0 = mu tan alpha_d + lambda_i and lambda_i (momentum theory).
    drees_kx, drees_ky : float
    beta_0_rad, beta_1c_rad, beta_1s_rad : float
        Flapping harmonics, + up.
    CT_sigma : float
        Thrust coefficient over solidity of the generated dataset.
    lock_number : float
        gamma = rho a_0 c R^4 / I_beta at the case density.
    """

    disc_tilt_rad: float
    inflow_ratio: float
    induced_inflow_ratio: float
    drees_kx: float
    drees_ky: float
    beta_0_rad: float
    beta_1c_rad: float
    beta_1s_rad: float
    CT_sigma: float
    lock_number: float


@dataclass(frozen=True)
class SyntheticResult:
    """Generated data: the trim and the two labelled synthetic datasets."""

    spec: FlightCaseSpec
    synthetic: SyntheticSpec
    trim: Trim
    airloads: AirloadGrid
    damper: DamperForce


def load_synthetic_spec(path: str | Path) -> SyntheticSpec:
    """Read and validate the ``[synthetic]`` table of a flight-case TOML file.

    Raises
    ------
    CaseError
        Missing table or key, unknown key, wrong type or out-of-range value.
    """
    source = Path(path).resolve()
    document = read_toml(source, "flight-case")
    top = TomlTable.from_document(source, document, GENERATOR_TABLE)
    top.reject_unknown_keys(TOP_KEYS)
    return SyntheticSpec(
        source=source,
        azimuth_points=_azimuth_count(top, "azimuth_points"),
        damper_azimuth_points=_azimuth_count(top, "damper_azimuth_points"),
        stations_r_over_R=_stations(top),
        airfoil=_airfoil(_sub_table(top, "airfoil", AIRFOIL_KEYS)),
        flap=_flap(_sub_table(top, "flap", FLAP_KEYS)),
        damper=_damper(_sub_table(top, "damper", DAMPER_KEYS)))


def _sub_table(top: TomlTable, name: str, keys: tuple[str, ...]) -> TomlTable:
    table = TomlTable.from_document(top.source, top.table, name)
    table.name = f"{GENERATOR_TABLE}.{name}"
    table.reject_unknown_keys(keys)
    return table


def _azimuth_count(table: TomlTable, key: str) -> int:
    value = table.integer(key)
    if value < MIN_AZIMUTH_POINTS:
        raise table.fail(key, f"must be >= {MIN_AZIMUTH_POINTS} (5 deg resolution)", value)
    return value


def _stations(table: TomlTable) -> tuple[float, ...]:
    stations = table.reals("stations_r_over_R") if "stations_r_over_R" in table.table \
        else np.array(FLIGHT_TEST_STATIONS_R_OVER_R)
    if stations.size < 1 or np.any(np.diff(stations) <= 0.0) or stations[0] <= 0.0 \
            or stations[-1] >= 1.0:
        raise table.fail("stations_r_over_R", "must be increasing inside (0, 1)",
                         stations.tolist())
    return tuple(float(s) for s in stations)


def _airfoil(table: TomlTable) -> AirfoilModel:
    values = {key: table.real(key) for key in AIRFOIL_KEYS}
    for key in ("lift_slope_per_rad", "cl_max", "cl_max_min", "cm_stall_range_deg"):
        if values[key] <= 0.0:
            raise table.fail(key, "must be > 0", values[key])
    if not 0.0 < values["mach_cap"] < 1.0:
        raise table.fail("mach_cap", "must lie in (0, 1)", values["mach_cap"])
    if values["cl_max_min"] > values["cl_max"]:
        raise table.fail("cl_max_min", "must not exceed cl_max", values["cl_max_min"])
    values["cm_stall_range_rad"] = values.pop("cm_stall_range_deg") * DEG
    return AirfoilModel(**values)


def _flap(table: TomlTable) -> FlapModel:
    return FlapModel(hinge_offset_m=table.real("hinge_offset_m"),
                     inertia_kg_m2=table.positive("inertia_kg_m2"),
                     first_moment_kg_m=table.positive("first_moment_kg_m"))


def _damper(table: TomlTable) -> DamperModel:
    lags = tuple(table.real(key) * DEG for key in DAMPER_KEYS[4:])
    return DamperModel(arm_m=table.positive("arm_m"),
                       linear_damping_N_s_per_m=table.positive("linear_damping_N_s_per_m"),
                       blowoff_force_N=table.positive("blowoff_force_N"),
                       post_blowoff_damping_N_s_per_m=table.real("post_blowoff_damping_N_s_per_m"),
                       lag_harmonics_rad=lags)


# ================================================================================================
# Inflow and section loads
# ================================================================================================

def momentum_inflow(thrust_coefficient: float, advance_ratio: float,
                    disc_tilt_rad: float) -> tuple[float, float]:
    """Glauert's forward-flight momentum inflow, (lambda_0, lambda_i).

    lambda_i = C_T / (2 sqrt(mu^2 + lambda_0^2)), lambda_0 = mu tan alpha_d + lambda_i, solved by
    fixed-point iteration from the hover value sqrt(C_T / 2) (Glauert's forward-flight momentum
    theory, e.g. Leishman, Principles of Helicopter Aerodynamics, ch. 2).
    """
    mu = advance_ratio
    induced = math.sqrt(thrust_coefficient / 2.0)
    for _ in range(INFLOW_MAX_ITERATIONS):
        total = mu * math.tan(disc_tilt_rad) + induced
        updated = thrust_coefficient / (2.0 * math.hypot(mu, total))
        if abs(updated - induced) <= INFLOW_TOLERANCE:
            return mu * math.tan(disc_tilt_rad) + updated, updated
        induced = updated
    raise RuntimeError(f"momentum inflow did not converge (C_T = {thrust_coefficient}, mu = {mu})")


def drees_coefficients(advance_ratio: float, inflow_ratio: float) -> tuple[float, float]:
    """Drees' linear-inflow gradients (k_x, k_y), wake skew chi = atan2(mu, lambda_0)."""
    mu = advance_ratio
    chi = math.atan2(mu, inflow_ratio)
    if math.sin(chi) < 1e-6:       # hover or axial flight: uniform inflow
        return 0.0, -2.0 * mu
    return (4.0 / 3.0) * (1.0 - math.cos(chi) - 1.8 * mu**2) / math.sin(chi), -2.0 * mu


@dataclass(frozen=True)
class _State:
    """Trim unknowns and the inflow they imply (internal)."""

    disc_tilt_rad: float
    beta: tuple[float, float, float]
    inflow_ratio: float
    induced_inflow_ratio: float
    kx: float
    ky: float


def _state(spec: FlightCaseSpec, unknowns) -> _State:
    tilt, beta_0, beta_1c, beta_1s = (float(x) for x in unknowns)
    target_ct = spec.flight.CW_sigma * spec.rotor.solidity
    total, induced = momentum_inflow(target_ct, spec.flight.advance_ratio, tilt)
    kx, ky = drees_coefficients(spec.flight.advance_ratio, total)
    return _State(tilt, (beta_0, beta_1c, beta_1s), total, induced, kx, ky)


def section_loads(spec: FlightCaseSpec, synthetic: SyntheticSpec, state: _State,
                  r_m: np.ndarray, psi_rad: np.ndarray) -> np.ndarray:
    """Blade-element loads at (r, psi) (broadcast), stacked (3, ...): F_n, F_c [N/m], M [N m/m]."""
    radius, omega = spec.rotor.radius_m, spec.flight.omega_rad_s
    mu, tip_speed = spec.flight.advance_ratio, spec.tip_speed_m_s
    beta_0, beta_1c, beta_1s = state.beta
    beta = beta_0 + beta_1c * np.cos(psi_rad) + beta_1s * np.sin(psi_rad)
    beta_rate = -beta_1c * np.sin(psi_rad) + beta_1s * np.cos(psi_rad)
    x = r_m / radius
    inflow = mu * math.tan(state.disc_tilt_rad) + state.induced_inflow_ratio * (
        1.0 + state.kx * x * np.cos(psi_rad) + state.ky * x * np.sin(psi_rad))
    u_t = omega * r_m + mu * tip_speed * np.sin(psi_rad)
    u_p = (tip_speed * inflow + omega * (r_m - synthetic.flap.hinge_offset_m) * beta_rate
           + mu * tip_speed * beta * np.cos(psi_rad))
    theta = spec.section_pitch_rad(r_m, psi_rad)
    alpha = np.angle(np.exp(1j * (theta - np.arctan2(u_p, u_t))))   # wrapped to (-pi, pi]
    speed_squared = u_t**2 + u_p**2
    mach = np.sqrt(speed_squared) / spec.flight.speed_of_sound_m_s
    cl, cd, cm = synthetic.airfoil.coefficients(alpha, mach)
    chord = spec.rotor.chord_m
    pressure = 0.5 * spec.flight.density_kg_m3 * speed_squared
    normal = pressure * chord * (cl * np.cos(alpha) + cd * np.sin(alpha))
    chordwise = pressure * chord * (cd * np.cos(alpha) - cl * np.sin(alpha))
    moment = pressure * chord**2 * cm
    return np.stack(np.broadcast_arrays(normal, chordwise, moment))


# ================================================================================================
# Trim and generation
# ================================================================================================

def _grid(spec: FlightCaseSpec, synthetic: SyntheticSpec, state: _State,
          provenance: Provenance) -> AirloadGrid:
    n = synthetic.azimuth_points
    psi = 2.0 * np.pi * np.arange(n) / n
    r = np.array(synthetic.stations_r_over_R) * spec.rotor.radius_m
    loads = section_loads(spec, synthetic, state, r[None, :], psi[:, None])
    return AirloadGrid(source=spec.airloads_path, provenance=provenance, psi_rad=psi, r_m=r,
                       normal_N_per_m=loads[NORMAL], chord_N_per_m=loads[CHORD],
                       moment_Nm_per_m=loads[MOMENT])


def _residual(spec: FlightCaseSpec, synthetic: SyntheticSpec, unknowns) -> np.ndarray:
    """[C_T/sigma error (relative), three flap-balance errors (rad)]."""
    state = _state(spec, unknowns)
    grid = _grid(spec, synthetic, state, Provenance("synthetic", "synthetic (trim iterate)"))
    field = AirloadField.from_grid(grid, spec.rotor, spec.moment_axis)
    integrals = integrate_rotor(field, spec)
    hinge = synthetic.flap.hinge_offset_m
    flap_moment = integrals.blade_vertical_moment_Nm - hinge * integrals.blade_vertical_force_N
    psi = integrals.psi_rad
    scale = synthetic.flap.inertia_kg_m2 * spec.flight.omega_rad_s**2
    m0 = np.mean(flap_moment) / scale
    m1c = 2.0 * np.mean(flap_moment * np.cos(psi)) / scale
    m1s = 2.0 * np.mean(flap_moment * np.sin(psi)) / scale
    nu2 = synthetic.flap.nu_squared
    beta_0, beta_1c, beta_1s = state.beta
    return np.array([integrals.CT_sigma / spec.flight.CW_sigma - 1.0,
                     nu2 * beta_0 - m0, (nu2 - 1.0) * beta_1c - m1c, (nu2 - 1.0) * beta_1s - m1s])


def solve_trim(spec: FlightCaseSpec, synthetic: SyntheticSpec) -> Trim:
    """Disc tilt and flapping that balance the flap moments and give C_T/sigma = C_W/sigma.

    Nested solution. Inner: for a given disc tilt alpha_d, the three flap harmonics from the
    flap-moment balance (MINPACK hybrid Powell, ``scipy.optimize.root``). Outer: alpha_d such that
    the dataset's C_T/sigma equals C_W/sigma (Brent's method). Near the stall limit the thrust is
    not monotonic in alpha_d (aft tilt stalls the retreating side), so the outer bracket is the
    first sign change from too much to too little thrust in a scan of alpha_d from
    ``TILT_SCAN_DEG[0]`` forward in ``TILT_SCAN_DEG[2]`` steps: the branch on which, as in normal
    operation, more forward tilt (more inflow) gives less thrust. The controls stay the paper's.

    Raises
    ------
    RuntimeError
        If no disc tilt in the scan reaches the thrust, or a solver fails.
    """
    first, last, step = TILT_SCAN_DEG
    tilts = np.arange(first, last + 0.5 * step, step) * DEG
    beta = np.array([3.0 * DEG, 0.0, 0.0])
    previous = None
    for tilt in tilts:
        beta = _balance_flapping(spec, synthetic, tilt, beta)
        error = _residual(spec, synthetic, (tilt, *beta))[0]
        if previous is not None and previous[1] > 0.0 >= error:
            return _trim_in_bracket(spec, synthetic, previous, tilt)
        previous = (tilt, error, beta)
    raise RuntimeError(f"synthetic trim failed for {spec.source}: no disc tilt in "
                       f"[{first}, {last}] deg gives C_W/sigma = {spec.flight.CW_sigma}")


def _balance_flapping(spec: FlightCaseSpec, synthetic: SyntheticSpec, tilt: float,
                      guess) -> np.ndarray:
    from scipy.optimize import root   # here, not at import: scipy.optimize costs a third of a second of every start-up

    solution = root(lambda beta: _residual(spec, synthetic, (tilt, *beta))[1:], x0=guess,
                    method="hybr", options={"xtol": TRIM_XTOL})
    if not solution.success:
        raise RuntimeError(f"synthetic flap balance failed for {spec.source} at disc tilt "
                           f"{tilt / DEG:g} deg: {solution.message}")
    return solution.x


def _trim_in_bracket(spec: FlightCaseSpec, synthetic: SyntheticSpec, low: tuple,
                     high_tilt: float) -> Trim:
    low_tilt, _, low_beta = low

    def thrust_error(tilt: float) -> float:
        # Always warm-started from the bracket's end, so the result does not depend on the
        # order in which Brent's method visits the points.
        beta = _balance_flapping(spec, synthetic, tilt, low_beta)
        return _residual(spec, synthetic, (tilt, *beta))[0]

    from scipy.optimize import brentq

    tilt = brentq(thrust_error, low_tilt, high_tilt, xtol=TRIM_XTOL, rtol=4.0 * np.finfo(float).eps)
    beta = _balance_flapping(spec, synthetic, tilt, low_beta)
    residual = _residual(spec, synthetic, (tilt, *beta))
    if abs(residual[0]) > THRUST_TOLERANCE:
        raise RuntimeError(f"synthetic trim missed the thrust for {spec.source}: "
                           f"{residual[0]:+.3%}")
    state = _state(spec, (tilt, *beta))
    lock = (spec.flight.density_kg_m3 * synthetic.airfoil.lift_slope_per_rad * spec.rotor.chord_m
            * spec.rotor.radius_m**4 / synthetic.flap.inertia_kg_m2)
    return Trim(disc_tilt_rad=state.disc_tilt_rad, inflow_ratio=state.inflow_ratio,
                induced_inflow_ratio=state.induced_inflow_ratio, drees_kx=state.kx,
                drees_ky=state.ky, beta_0_rad=state.beta[0], beta_1c_rad=state.beta[1],
                beta_1s_rad=state.beta[2],
                CT_sigma=spec.flight.CW_sigma * (1.0 + residual[0]), lock_number=lock)


def damper_force(spec: FlightCaseSpec, synthetic: SyntheticSpec) -> DamperForce:
    """The synthetic damper-force history on its uniform azimuth grid."""
    n = synthetic.damper_azimuth_points
    psi = 2.0 * np.pi * np.arange(n) / n
    model = synthetic.damper
    rate = model.arm_m * model.lag_rate(psi, spec.flight.omega_rad_s)
    provenance = Provenance("synthetic", "synthetic (rotor_exudyn synth-airloads: blow-off "
                            "lag-damper model driven by a prescribed 1/rev + 2/rev lag-angle "
                            "history; not UH-60A flight-test data)")
    return DamperForce(source=spec.damper_path, provenance=provenance, psi_rad=psi,
                       force_N=model.force(rate))


def generate(spec: FlightCaseSpec, synthetic: SyntheticSpec) -> SyntheticResult:
    """Trim the blade-element model and produce both synthetic datasets."""
    trim = solve_trim(spec, synthetic)
    state = _state(spec, (trim.disc_tilt_rad, trim.beta_0_rad, trim.beta_1c_rad, trim.beta_1s_rad))
    provenance = Provenance("synthetic", (
        "synthetic (rotor_exudyn synth-airloads: quasi-steady blade-element model with Drees "
        "linear inflow and momentum mean inflow, rigid flapping from the flap-moment balance, "
        "the seed paper's root pitch controls; the inflow (disc tilt) was adjusted to reach "
        f"C_W/sigma = {spec.flight.CW_sigma:g}; not UH-60A flight-test data)"))
    return SyntheticResult(spec=spec, synthetic=synthetic, trim=trim,
                           airloads=_grid(spec, synthetic, state, provenance),
                           damper=damper_force(spec, synthetic))


def write_synthetic(result: SyntheticResult, out_dir: str | Path | None = None) -> list[Path]:
    """Write the two files (next to the case by default), with fixed formatting (``%.6e``).

    Parameters
    ----------
    result : SyntheticResult
    out_dir : str or Path, optional
        Folder for the files (their names are those the case references); by default the paths
        the case references, i.e. the shipped files are overwritten.

    Returns
    -------
    list of Path
        The airload file and the damper file.
    """
    spec = result.spec
    airload_path, damper_path = spec.airloads_path, spec.damper_path
    if out_dir is not None:
        airload_path = Path(out_dir) / airload_path.name
        damper_path = Path(out_dir) / damper_path.name
    return [write_airload_grid(airload_path, result.airloads, spec.rotor.radius_m,
                               _airload_comments(result)),
            write_damper_force(damper_path, result.damper, _damper_comments(result))]


def _airload_comments(result: SyntheticResult) -> tuple[str, ...]:
    trim, spec, flap = result.trim, result.spec, result.synthetic.flap
    return (
        f"{spec.name}: {SYNTHETIC_LABEL}",
        "signs: normal force + up (section z), chord force + towards the trailing edge, "
        "pitching moment + nose up about the quarter chord; r_over_R = r / R",
        f"trim (adjusted: inflow via the disc tilt): disc tilt forward = "
        f"{trim.disc_tilt_rad / DEG:.4f} deg, lambda_0 = {trim.inflow_ratio:.6f}, "
        f"lambda_i = {trim.induced_inflow_ratio:.6f}, Drees k_x = {trim.drees_kx:.4f}, "
        f"k_y = {trim.drees_ky:.4f}",
        f"flapping: beta_0 = {trim.beta_0_rad / DEG:.4f} deg, beta_1c = "
        f"{trim.beta_1c_rad / DEG:.4f} deg, beta_1s = {trim.beta_1s_rad / DEG:.4f} deg "
        f"(e = {flap.hinge_offset_m:g} m, nu_beta = {math.sqrt(flap.nu_squared):.4f}/rev, "
        f"Lock number {trim.lock_number:.3f})",
        f"C_T/sigma of this dataset = {trim.CT_sigma:.6f} (target C_W/sigma = "
        f"{spec.flight.CW_sigma:g})",
        "parameters: [synthetic] table of case.toml; model: rotor_exudyn/airloads/synthetic.py, "
        "docs/flight_case_format.md",
    )


def _damper_comments(result: SyntheticResult) -> tuple[str, ...]:
    damper = result.synthetic.damper
    lags = ", ".join(f"{value / DEG:g}" for value in damper.lag_harmonics_rad)
    return (
        f"{result.spec.name}: {SYNTHETIC_LABEL}",
        "sign: damper force + tension",
        f"damper: c_1 = {damper.linear_damping_N_s_per_m:g} N s/m, blow-off "
        f"{damper.blowoff_force_N:g} N, c_2 = {damper.post_blowoff_damping_N_s_per_m:g} N s/m, "
        f"arm {damper.arm_m:g} m/rad; lag (1c, 1s, 2c, 2s) = ({lags}) deg",
    )
