"""The flight-case TOML file: flight condition, root pitch controls, rotor geometry.

A flight case is a TOML file that references two CSV files, the sectional airloads and the
lag-damper force (read by :mod:`rotor_exudyn.airloads.files`). This module reads and checks the
TOML (format and rules: ``docs/flight_case_format.md``), raising :class:`CaseError`, and holds
its data classes. It is a different file type from the rotor/beam case of
:mod:`rotor_exudyn.inputs.case`; both read their tables through
:class:`rotor_exudyn.inputs.toml_table.TomlTable`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.conventions import DEG
from rotor_exudyn.inputs.arrays import read_only_array
from rotor_exudyn.inputs.damping import DampingSpec, parse_damping
from rotor_exudyn.inputs.errors import CaseError, unknown_name_problem
from rotor_exudyn.inputs.toml_table import TomlTable, read_toml

# --- physical constants ------------------------------------------------------------------------
KNOT_M_S = 1852.0 / 3600.0            # m/s per knot (international nautical mile per hour)
GAS_CONSTANT_AIR_J_KG_K = 287.05287   # specific gas constant of dry air (ISA)
HEAT_CAPACITY_RATIO_AIR = 1.4

# --- checks ------------------------------------------------------------------------------------
MOMENT_AXES = ("quarter_chord", "elastic_axis")
PROVENANCE_KINDS = ("measured", "synthetic", "computed by")
ADVANCE_RATIO_RTOL = 0.02             # speed_kt / (Omega R) vs advance_ratio (rounded values)
WEIGHT_RTOL = 0.005                   # weight_N vs CW_sigma
CONTROL_LIMIT_DEG = 90.0

# --- flight-case TOML --------------------------------------------------------------------------
CASE_TOP_KEYS = ("name", "provenance")
CASE_TABLES = ("rotor", "flight", "controls", "airloads", "damper")
# Optional tables (defaults documented in their readers).
OPTIONAL_TABLES = ("damping",)
# Parameters of the synthetic generator, read by rotor_exudyn.airloads.synthetic only.
GENERATOR_TABLE = "synthetic"
ROTOR_KEYS = ("blades", "radius_m", "chord_m", "root_cutout_m", "twist_radius_m", "twist_deg")
FLIGHT_KEYS = ("speed_kt", "advance_ratio", "CW_sigma", "density_kg_m3", "temperature_K",
               "omega_rad_s", "weight_N")
CONTROL_KEYS = ("theta_0_deg", "theta_1c_deg", "theta_1s_deg")
AIRLOAD_KEYS = ("file", "moment_axis")
DAMPER_KEYS = ("file",)


# ================================================================================================
# Data classes
# ================================================================================================

@dataclass(frozen=True)
class Provenance:
    """Where a file's numbers come from.

    Attributes
    ----------
    kind : str
        ``"measured"``, ``"synthetic"`` or ``"computed by"``.
    text : str
        The full statement as written, e.g. ``"synthetic (blade-element model, ...)"``.
    """

    kind: str
    text: str

    @property
    def is_synthetic(self) -> bool:
        """True for synthetic data, which every plot and report must label as such."""
        return self.kind == "synthetic"


@dataclass(frozen=True, eq=False)
class RotorGeometry:
    """Rotor data a flight case needs (SI).

    Attributes
    ----------
    blades : int
        Number of blades N_b.
    radius_m : float
        Rotor radius R [m].
    chord_m : float
        Reference chord c [m] (solidity, coefficients).
    root_cutout_m : float
        Radius where the airloads start [m]; they are zero inboard of it.
    twist_radius_m, twist_rad : ndarray, shape (k,)
        Built-in twist theta_tw(r), + nose up, linear between the points and constant beyond
        them [m, rad]; empty arrays mean no twist.
    """

    blades: int
    radius_m: float
    chord_m: float
    root_cutout_m: float
    twist_radius_m: np.ndarray
    twist_rad: np.ndarray

    @property
    def solidity(self) -> float:
        """sigma = N_b c / (pi R)."""
        return self.blades * self.chord_m / (math.pi * self.radius_m)

    @property
    def disk_area_m2(self) -> float:
        """pi R^2 [m^2]."""
        return math.pi * self.radius_m**2

    def twist_at(self, r_m) -> np.ndarray:
        """Built-in twist at radius r [rad] (linear interpolation, constant extrapolation)."""
        if self.twist_radius_m.size == 0:
            return np.zeros_like(np.asarray(r_m, dtype=float))
        return np.interp(r_m, self.twist_radius_m, self.twist_rad)


@dataclass(frozen=True)
class FlightCondition:
    """Flight condition of a case (SI).

    Attributes
    ----------
    speed_m_s : float
        Flight speed as written (``speed_kt``) [m/s]; the models use ``advance_ratio``.
    advance_ratio : float
        mu = V / (Omega R) [-].
    CW_sigma : float
        Weight coefficient over solidity, C_W / sigma [-].
    density_kg_m3 : float
        Air density rho [kg/m^3].
    temperature_K : float
        Air temperature [K] (speed of sound).
    omega_rad_s : float
        Rotor speed Omega [rad/s].
    weight_N : float
        Gross weight W [N], consistent with CW_sigma.
    """

    speed_m_s: float
    advance_ratio: float
    CW_sigma: float
    density_kg_m3: float
    temperature_K: float
    omega_rad_s: float
    weight_N: float

    @property
    def speed_of_sound_m_s(self) -> float:
        """a = sqrt(gamma R_air T) for dry air."""
        return math.sqrt(HEAT_CAPACITY_RATIO_AIR * GAS_CONSTANT_AIR_J_KG_K * self.temperature_K)


@dataclass(frozen=True)
class Controls:
    """Root pitch controls [rad]: theta_0 + theta_1c cos psi + theta_1s sin psi, + nose up."""

    theta_0_rad: float
    theta_1c_rad: float
    theta_1s_rad: float

    def pitch_rad(self, psi_rad) -> np.ndarray:
        """Root pitch angle at azimuth psi [rad]."""
        return (self.theta_0_rad + self.theta_1c_rad * np.cos(psi_rad)
                + self.theta_1s_rad * np.sin(psi_rad))


@dataclass(frozen=True)
class FlightCaseSpec:
    """The flight-case TOML file, validated; the data files are only referenced.

    Attributes
    ----------
    source : Path
        Resolved path of the TOML file.
    name : str
    provenance : Provenance
    rotor : RotorGeometry
    flight : FlightCondition
    controls : Controls
    airloads_path, damper_path : Path
        Resolved paths of the airload and damper CSV files (they need not exist yet).
    moment_axis : str
        ``"quarter_chord"`` or ``"elastic_axis"``: the axis of the pitching moments.
    damping : DampingSpec
        Damping the structural model adds (``[damping]``, :mod:`rotor_exudyn.inputs.damping`).
    """

    source: Path
    name: str
    provenance: Provenance
    rotor: RotorGeometry
    flight: FlightCondition
    controls: Controls
    airloads_path: Path
    damper_path: Path
    moment_axis: str
    damping: DampingSpec = DampingSpec()

    @property
    def tip_speed_m_s(self) -> float:
        """Omega R [m/s]."""
        return self.flight.omega_rad_s * self.rotor.radius_m

    @property
    def free_stream_m_s(self) -> float:
        """V = mu Omega R [m/s], the speed the models use."""
        return self.flight.advance_ratio * self.tip_speed_m_s

    @property
    def thrust_scale_N(self) -> float:
        """rho pi R^2 (Omega R)^2 [N], the denominator of C_T and C_W."""
        return self.flight.density_kg_m3 * self.rotor.disk_area_m2 * self.tip_speed_m_s**2

    @property
    def coefficient_scale_N_per_m(self) -> float:
        """(1/2) rho a^2 c [N/m]: F / this = M^2 c_n (airloads-catalogue scaling)."""
        a = self.flight.speed_of_sound_m_s
        return 0.5 * self.flight.density_kg_m3 * a**2 * self.rotor.chord_m

    def section_pitch_rad(self, r_m, psi_rad) -> np.ndarray:
        """Rigid section pitch theta(r, psi) = root pitch controls + built-in twist [rad]."""
        return self.controls.pitch_rad(psi_rad) + self.rotor.twist_at(r_m)


# ================================================================================================
# Reading the TOML
# ================================================================================================

def load_flight_case_spec(path: str | Path) -> FlightCaseSpec:
    """Read and validate the flight-case TOML file only (the data files are not opened).

    The ``[synthetic]`` table, if present, belongs to :mod:`rotor_exudyn.airloads.synthetic` and is not
    read here.
    """
    source = Path(path).resolve()
    document = read_toml(source, "flight-case")
    _check_top_level(source, document)
    rotor = _parse_rotor(TomlTable.from_document(source, document, "rotor"))
    flight = _parse_flight(TomlTable.from_document(source, document, "flight"), rotor)
    controls = _parse_controls(TomlTable.from_document(source, document, "controls"))
    airloads = TomlTable.from_document(source, document, "airloads")
    airloads.reject_unknown_keys(AIRLOAD_KEYS)
    damper = TomlTable.from_document(source, document, "damper")
    damper.reject_unknown_keys(DAMPER_KEYS)
    damping = parse_damping(TomlTable.from_document(source, document, "damping") if "damping" in document else None)
    return FlightCaseSpec(
        source=source, name=_top_string(source, document, "name", source.parent.name),
        provenance=parse_provenance(_top_string(source, document, "provenance", None),
                                    source, "provenance"),
        rotor=rotor, flight=flight, controls=controls,
        airloads_path=_data_path(airloads), damper_path=_data_path(damper),
        moment_axis=_moment_axis(airloads), damping=damping)


def _check_top_level(source: Path, document: dict) -> None:
    allowed = CASE_TOP_KEYS + CASE_TABLES + OPTIONAL_TABLES + (GENERATOR_TABLE,)
    for name in document:
        if name not in allowed:
            raise CaseError(source, name, unknown_name_problem("top-level key or table", name,
                                                               allowed), name)


def _top_string(source: Path, document: dict, key: str, default: str | None) -> str:
    """A top-level string; ``default`` None means the key is required."""
    if key not in document:
        if default is None:
            raise CaseError(source, key, "missing required key (measured, synthetic (how made) "
                            "or computed by <code>)")
        return default
    value = document[key]
    if not isinstance(value, str):
        raise CaseError(source, key, "must be a string", value)
    return value


def _parse_rotor(table: TomlTable) -> RotorGeometry:
    table.reject_unknown_keys(ROTOR_KEYS)
    blades = table.integer("blades")
    if blades < 1:
        raise table.fail("blades", "must be >= 1", blades)
    radius = table.positive("radius_m")
    cutout = table.real("root_cutout_m")
    if not 0.0 <= cutout < radius:
        raise table.fail("root_cutout_m", f"must lie in [0, radius_m = {radius!r})", cutout)
    twist_r, twist_deg = table.reals("twist_radius_m"), table.reals("twist_deg")
    if twist_r.size != twist_deg.size:
        raise table.fail("twist_deg", f"must have as many entries as twist_radius_m "
                         f"({twist_r.size})", twist_deg.size)
    if twist_r.size == 1 or np.any(np.diff(twist_r) <= 0.0):
        raise table.fail("twist_radius_m", "needs at least 2 strictly increasing radii",
                         twist_r.tolist())
    return RotorGeometry(blades=blades, radius_m=radius, chord_m=table.positive("chord_m"),
                         root_cutout_m=cutout, twist_radius_m=read_only_array(twist_r),
                         twist_rad=read_only_array(twist_deg * DEG))


def _parse_flight(table: TomlTable, rotor: RotorGeometry) -> FlightCondition:
    table.reject_unknown_keys(FLIGHT_KEYS)
    flight = FlightCondition(
        speed_m_s=table.positive("speed_kt") * KNOT_M_S,
        advance_ratio=table.positive("advance_ratio"), CW_sigma=table.positive("CW_sigma"),
        density_kg_m3=table.positive("density_kg_m3"),
        temperature_K=table.positive("temperature_K"),
        omega_rad_s=table.positive("omega_rad_s"), weight_N=table.positive("weight_N"))
    tip_speed = flight.omega_rad_s * rotor.radius_m
    mu = flight.speed_m_s / tip_speed
    if abs(mu / flight.advance_ratio - 1.0) > ADVANCE_RATIO_RTOL:
        raise table.fail("advance_ratio", f"inconsistent with speed_kt / (omega_rad_s radius_m) "
                         f"= {mu:.4f} (allowed {ADVANCE_RATIO_RTOL:.0%})", flight.advance_ratio)
    cw_sigma = flight.weight_N / (flight.density_kg_m3 * rotor.disk_area_m2 * tip_speed**2
                                  * rotor.solidity)
    if abs(cw_sigma / flight.CW_sigma - 1.0) > WEIGHT_RTOL:
        raise table.fail("weight_N", f"inconsistent with CW_sigma: W / (rho pi R^2 (Omega R)^2 "
                         f"sigma) = {cw_sigma:.5f} (allowed {WEIGHT_RTOL:.1%})", flight.weight_N)
    return flight


def _parse_controls(table: TomlTable) -> Controls:
    table.reject_unknown_keys(CONTROL_KEYS)
    angles = []
    for key in CONTROL_KEYS:
        value = table.real(key)
        if abs(value) >= CONTROL_LIMIT_DEG:
            raise table.fail(key, f"must lie in (-{CONTROL_LIMIT_DEG:g}, {CONTROL_LIMIT_DEG:g}) "
                             "deg", value)
        angles.append(value * DEG)
    return Controls(*angles)


def _data_path(table: TomlTable) -> Path:
    # Relative to the case file, so that cases run from any working directory.
    return (table.source.parent / table.non_empty_string("file")).resolve()


def _moment_axis(table: TomlTable) -> str:
    axis = table.non_empty_string("moment_axis")
    if axis not in MOMENT_AXES:
        raise table.fail("moment_axis", f"must be one of {', '.join(map(repr, MOMENT_AXES))}",
                         axis)
    return axis


def parse_provenance(text: str, source: Path, where: str) -> Provenance:
    """Check a provenance statement: ``measured ...``, ``synthetic (how made)``, ``computed by X``.

    Raises
    ------
    CaseError
        If the statement starts with none of the three, or a synthetic one does not say how it
        was made (in parentheses), or a computed one does not name the code.
    """
    statement = " ".join(text.split())
    lowered = statement.lower()
    if lowered == "measured" or lowered.startswith(("measured ", "measured(", "measured;",
                                                    "measured,")):
        return Provenance("measured", statement)
    if lowered.startswith("synthetic"):
        detail = statement[len("synthetic"):].strip()
        if detail.startswith("(") and ")" in detail and detail[1:detail.rindex(")")].strip():
            return Provenance("synthetic", statement)
        raise CaseError(source, where, "a synthetic provenance must say how the data were made: "
                        "'synthetic (how made)'", text)
    if lowered.startswith("computed by "):
        if statement[len("computed by "):].strip():
            return Provenance("computed by", statement)
    raise CaseError(source, where, "provenance must be 'measured', 'synthetic (how made)' or "
                    "'computed by <code>'", text)

