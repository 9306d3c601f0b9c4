"""Reading the swashplate-servo model's inputs: its parameter file (TOML) and a pitch-link load (CSV).

Formats: docs/swashplate.md ("Parameters", "Pitch-link load file"). Every problem raises
:class:`CaseError` naming the file, the key or line, and the value.
"""
from __future__ import annotations

import csv
import math
import tomllib
from dataclasses import astuple, dataclass
from pathlib import Path

import numpy as np

from rotor_exudyn.conventions import DEG
from rotor_exudyn.inputs.case import RotorCase, load_case
from rotor_exudyn.inputs.errors import CaseError, unknown_name_problem
from rotor_exudyn.swashplate.geometry import PitchLinkGeometry, pitch_link_geometry
from rotor_exudyn.swashplate.kinematics import disk_rows
from rotor_exudyn.swashplate.parameters import BLADES, DEFAULT_PARAMETERS, SERVOS, SwashplateParameters


_TOML_KEYS = {
    "geometry": ("forward_servo_azimuth_deg", "lateral_servo_azimuth_deg", "aft_servo_azimuth_deg", "servo_radius_m"),
    "servos": ("forward_stiffness_N_per_m", "lateral_stiffness_N_per_m", "aft_stiffness_N_per_m",
               "forward_damping_Ns_per_m", "lateral_damping_Ns_per_m", "aft_damping_Ns_per_m"),
    "mass": ("mass_kg", "tischenko_coefficient_kg_per_m3", "blades", "mean_chord_m",
             "gyration_ratio", "rotating_mass_fraction"),
    "blade_torsion": ("frequency_per_rev", "propeller_inertia_kgm2"),
}
_POSITIVE = {"servo_radius_m", "forward_stiffness_N_per_m", "lateral_stiffness_N_per_m", "aft_stiffness_N_per_m",
             "mass_kg", "tischenko_coefficient_kg_per_m3", "blades", "mean_chord_m", "gyration_ratio", "frequency_per_rev"}
# Keys that are not numbers, per table.
_TEXT_KEYS = {"geometry": ("rotor_case",)}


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
    geometry, servos, mass, torsion = (values[name] for name in ("geometry", "servos", "mass", "blade_torsion"))
    azimuths = tuple(geometry[f"{name}_servo_azimuth_deg"] * DEG for name in SERVOS)
    if abs(np.linalg.det(disk_rows(np.array(azimuths), 1.0))) < 1e-6:
        raise CaseError(source, "geometry", "the three servo azimuths must be distinct (the plate is unsupported)", azimuths)
    if not 0.0 <= mass["rotating_mass_fraction"] <= 1.0:
        raise CaseError(source, "mass.rotating_mass_fraction", "must lie in [0, 1]", mass["rotating_mass_fraction"])
    if mass["blades"] != BLADES:
        raise CaseError(source, "mass.blades", f"the swashplate model is written for {BLADES} blades", mass["blades"])
    rotor_case, link = _pitch_links(source, document["geometry"])
    return SwashplateParameters(
        source=source,
        servo_azimuth_rad=azimuths,
        servo_stiffness_N_per_m=tuple(servos[f"{name}_stiffness_N_per_m"] for name in SERVOS),
        servo_damping_Ns_per_m=tuple(servos[f"{name}_damping_Ns_per_m"] for name in SERVOS),
        servo_radius_m=geometry["servo_radius_m"],
        pitch_link_radius_m=link.foot_radius_m,
        pitch_link_phase_rad=link.phase_rad,
        pitch_link_stiffness_N_per_m=rotor_case.root.control_stiffness_Nm_per_rad / link.horn_arm_m**2,
        pitch_horn_arm_m=link.horn_arm_m,
        mass_kg=mass["mass_kg"],
        gyration_ratio=mass["gyration_ratio"],
        rotating_mass_fraction=mass["rotating_mass_fraction"],
        tischenko_coefficient_kg_per_m3=mass["tischenko_coefficient_kg_per_m3"],
        mean_chord_m=mass["mean_chord_m"],
        omega_rad_s=rotor_case.rotor.omega_rad_s,
        rotor_radius_m=rotor_case.rotor.radius_m,
        torsion_frequency_per_rev=torsion["frequency_per_rev"],
        propeller_inertia_kgm2=torsion["propeller_inertia_kgm2"],
        rotor_case_source=rotor_case.source,
        pitch_link=link,
    )


def _pitch_links(source: Path, geometry: dict) -> tuple[RotorCase, PitchLinkGeometry]:
    """The rotor case named by ``geometry.rotor_case`` (relative to ``source``) and its pitch link."""
    name = geometry["rotor_case"]
    if not isinstance(name, str) or not name.strip():
        raise CaseError(source, "geometry.rotor_case", "must be the path of the rotor case (TOML) that states the pitch links", name)
    rotor_case = load_case(source.parent / name)
    if rotor_case.rotor.blades != BLADES:
        raise CaseError(source, "geometry.rotor_case", f"the swashplate model is written for {BLADES} blades, "
                        f"{rotor_case.source} has {rotor_case.rotor.blades}", name)
    return rotor_case, _pitch_link_of(rotor_case)


def _pitch_link_of(rotor_case: RotorCase) -> PitchLinkGeometry:
    """The rotor case's pitch link; a CaseError on the rotor case if it has none."""
    if not rotor_case.has_pitch_link:
        raise CaseError(rotor_case.source, "root", "a rotor on the swashplate needs pitch links: an articulated root with "
                        "pitch_horn_arm_m and control_stiffness_Nm_per_rad")
    return pitch_link_geometry(rotor_case.root, rotor_case.rotor.hinge_offset_m, rotor_case.source)


def _read_table(source: Path, document: dict, table: str, keys: tuple[str, ...]) -> dict[str, float]:
    if not isinstance(document.get(table), dict):
        raise CaseError(source, f"[{table}]", "missing required table")
    entries = document[table]
    for key in entries:
        allowed = keys + _TEXT_KEYS.get(table, ())
        if key not in allowed:
            raise CaseError(source, f"{table}.{key}", unknown_name_problem(f"key in [{table}]", key, allowed), key)
    values = {}
    for key in _TEXT_KEYS.get(table, ()):
        if key not in entries:
            raise CaseError(source, f"{table}.{key}", "missing required key")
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


def check_rotor_case(params: SwashplateParameters, rotor_case: RotorCase) -> None:
    """A run that loads a rotor case and a swashplate file together must see one pitch link.

    Raises
    ------
    CaseError
        When ``rotor_case`` and the rotor case named by the swashplate file differ in the link's
        geometry, the control stiffness or the rotor speed (both files named).
    """
    link = _pitch_link_of(rotor_case)
    for name, ours, theirs in (("pitch link", astuple(link), astuple(params.pitch_link)),
                               ("control stiffness [N m/rad]", (rotor_case.root.control_stiffness_Nm_per_rad,),
                                (params.root_spring_Nm_per_rad,)),
                               ("rotor speed [rad/s]", (rotor_case.rotor.omega_rad_s,), (params.omega_rad_s,))):
        if not np.allclose(ours, theirs, rtol=1e-9, atol=0.0):
            raise CaseError(rotor_case.source, "root", f"its {name} {ours} differs from {theirs} of {params.rotor_case_source}, "
                            f"the rotor case of the swashplate file {params.source}: state the pitch links once")
