"""Rotor case read from a TOML file.

A case file has a ``[rotor]`` table (hub and operating data) and a ``[blade]`` table (the
sectional-property CSV and the beam discretisation); the format and every validation rule are
documented in ``docs/input_files.md``. Each table is parsed by its own small function; any
other top-level table or key is an error.

Values are SI inside; the only conversion at this edge is ``precone_deg`` -> ``precone_rad``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from rotor_exudyn.conventions import DEG
from rotor_exudyn.inputs.errors import CaseError, unknown_name_problem
from rotor_exudyn.inputs.sections import SectionTable, load_section_table
from rotor_exudyn.inputs.toml_table import TomlTable, read_toml

ROOT_TYPES = ("hingeless", "articulated")
KNOWN_TABLES = ("rotor", "blade", "root", "tip")
ROOT_KEYS = (
    "flap_spring_Nm_per_rad", "flap_damper_Nms_per_rad", "lag_spring_Nm_per_rad",
    "lag_damper_Nms_per_rad", "pitch_bearing_spring_Nm_per_rad", "pitch_bearing_damper_Nms_per_rad",
    "control_stiffness_Nm_per_rad", "pitch_horn_arm_m", "pitch_horn_radius_m",
    "pitch_link_damper_Ns_per_m", "lag_damper_hub_point_m", "lag_damper_blade_radius_m",
    "pitch_link_phase_deg", "pitch_link_foot_radius_m", "pitch_link_length_m",
)
TIP_KEYS = ("sweep_start_m", "sweep_deg")
ROTOR_KEYS = ("name", "blades", "radius_m", "omega_rad_s", "root", "hinge_offset_m",
              "precone_deg")
BLADE_KEYS = ("properties", "elements")
PRECONE_LIMIT_DEG = 30.0   # |precone| must be strictly below this
TIP_RADIUS_RTOL = 1e-3     # the last station must be the tip, radius_m, within this fraction


@dataclass(frozen=True)
class RotorSpec:
    """Rotor-level data of a case (SI).

    Attributes
    ----------
    name : str
        Free-text case name.
    blades : int
        Number of blades, >= 1.
    radius_m : float
        Rotor radius R (rotor centre to tip) [m], > 0.
    omega_rad_s : float
        Rotor speed Omega [rad/s], >= 0 (rotation sense is fixed by ``conventions``).
    root : str
        Blade root type, ``"hingeless"`` or ``"articulated"``.
    hinge_offset_m : float
        Radius of the flap/lag hinge from the rotor centre [m]; unused for ``"hingeless"``.
    precone_rad : float
        Precone angle, + tip up [rad].
    """

    name: str
    blades: int
    radius_m: float
    omega_rad_s: float
    root: str
    hinge_offset_m: float
    precone_rad: float


@dataclass(frozen=True)
class BladeSpec:
    """Blade structural data of a case.

    Attributes
    ----------
    properties_path : Path
        Resolved path of the sectional-property CSV.
    sections : SectionTable
        The table read from it.
    elements : int
        Number of beam finite elements over the table span, >= 1.
    """

    properties_path: Path
    sections: SectionTable
    elements: int


@dataclass(frozen=True)
class RootHardware:
    """Blade-root hardware of an articulated rotor (SI; all optional, default 0 / absent).

    Attributes
    ----------
    flap_spring_Nm_per_rad, flap_damper_Nms_per_rad : float
        Elastomeric-bearing stiffness and damping about the flap hinge.
    lag_spring_Nm_per_rad, lag_damper_Nms_per_rad : float
        The same about the lag hinge (the lag damper itself is a separate, prescribed force).
    pitch_bearing_spring_Nm_per_rad, pitch_bearing_damper_Nms_per_rad : float
        Elastomeric-bearing torsion about the pitch axis, in parallel with the control system.
    control_stiffness_Nm_per_rad : float
        Equivalent root torsion spring of the pitch link and control system, measured at the
        blade root (UH-60A: 1090 ft lb/deg). The multibody model turns it into a pitch-link
        stiffness k = K / a^2 with the undeformed horn arm a; the classical FEM uses it directly.
    pitch_horn_arm_m : float
        Chordwise distance from the pitch axis to the pitch-link attachment, + towards the
        leading edge (the UH-60A has leading-edge pitch links); 0 when absent.
    pitch_horn_radius_m : float
        Radius of the pitch-link attachment from the rotor centre (0 when absent).
    pitch_link_damper_Ns_per_m : float
        Viscous damping of the pitch link.
    pitch_link_phase_rad, pitch_link_foot_radius_m : float or None
        The link's foot on the rotating swashplate: the link of a blade at psi sits at psi + phi,
        at radius r (both or neither; None: the link is vertical, below the horn).
    pitch_link_length_m : float
        Undeformed length of the pitch link (``swashplate.geometry``).
    lag_damper_hub_point_m : tuple[float, float, float] or None
        Hub attachment of the lag damper in the rotating hub frame R of the blade [m].
    lag_damper_blade_radius_m : float or None
        Radius of the damper's blade attachment on the elastic axis [m].
    """

    flap_spring_Nm_per_rad: float = 0.0
    flap_damper_Nms_per_rad: float = 0.0
    lag_spring_Nm_per_rad: float = 0.0
    lag_damper_Nms_per_rad: float = 0.0
    pitch_bearing_spring_Nm_per_rad: float = 0.0
    pitch_bearing_damper_Nms_per_rad: float = 0.0
    control_stiffness_Nm_per_rad: float = 0.0
    pitch_horn_arm_m: float = 0.0
    pitch_horn_radius_m: float = 0.0
    pitch_link_damper_Ns_per_m: float = 0.0
    pitch_link_phase_rad: float | None = None
    pitch_link_foot_radius_m: float | None = None
    pitch_link_length_m: float = 0.45
    lag_damper_hub_point_m: tuple[float, float, float] | None = None
    lag_damper_blade_radius_m: float | None = None

    @property
    def states_pitch_link(self) -> bool:
        """A horn arm and a control stiffness: the controls act through a pitch link."""
        return self.pitch_horn_arm_m != 0.0 and self.control_stiffness_Nm_per_rad > 0.0


@dataclass(frozen=True)
class TipSweep:
    """Swept tip: the elastic axis turns aft by ``sweep_rad`` outboard of ``start_m``.

    ``sweep_rad`` = 0 means a straight blade. Positive sweep is aft (towards the trailing edge).
    """

    start_m: float = 0.0
    sweep_rad: float = 0.0


@dataclass(frozen=True)
class RotorCase:
    """A complete, validated rotor case.

    Attributes
    ----------
    source : Path
        Resolved path of the TOML file.
    rotor : RotorSpec
    blade : BladeSpec
    """

    source: Path
    rotor: RotorSpec
    blade: BladeSpec
    root: RootHardware = RootHardware()
    tip: TipSweep = TipSweep()

    @property
    def has_pitch_link(self) -> bool:
        """An articulated root whose hardware states a pitch link (the multibody model builds it)."""
        return self.rotor.root == "articulated" and self.root.states_pitch_link


def load_case(path: str | Path) -> RotorCase:
    """Read and validate a rotor case TOML file and the sectional table it references.

    Parameters
    ----------
    path : str or Path
        TOML case file; ``blade.properties`` is resolved relative to its directory.

    Returns
    -------
    RotorCase

    Raises
    ------
    CaseError
        For any missing file, syntax error, missing/unknown/mistyped key or out-of-range value;
        the message names the file, the ``table.key`` (or CSV row and column) and the value.
    """
    source = Path(path).resolve()
    document = read_toml(source, "case")
    _check_top_level(source, document)
    rotor = _parse_rotor(TomlTable.from_document(source, document, "rotor"))
    blade = _parse_blade(TomlTable.from_document(source, document, "blade"))
    _check_blade_fits_rotor(source, rotor, blade)
    root = (_parse_root(TomlTable.from_document(source, document, "root"))
            if "root" in document else RootHardware())
    tip = (_parse_tip(TomlTable.from_document(source, document, "tip"), blade)
           if "tip" in document else TipSweep())
    return RotorCase(source=source, rotor=rotor, blade=blade, root=root, tip=tip)


def _check_top_level(source: Path, document: dict) -> None:
    allowed = KNOWN_TABLES
    for name, value in document.items():
        if name not in allowed:
            is_table = isinstance(value, dict)
            kind = "top-level table" if is_table else "top-level key"
            where = f"[{name}]" if is_table else name
            raise CaseError(source, where, unknown_name_problem(kind, name, allowed), name)


# --- [rotor] ---------------------------------------------------------------------------------

def _parse_rotor(reader: TomlTable) -> RotorSpec:
    reader.reject_unknown_keys(ROTOR_KEYS)
    return RotorSpec(
        name=reader.string("name", default=reader.source.stem),
        blades=_positive_count(reader, "blades"),
        radius_m=reader.positive("radius_m"),
        omega_rad_s=_rotor_speed(reader),
        root=_root_type(reader),
        hinge_offset_m=_hinge_offset(reader),
        precone_rad=_precone_deg(reader) * DEG,
    )


def _positive_count(reader: TomlTable, key: str) -> int:
    count = reader.integer(key)
    if count < 1:
        raise reader.fail(key, "must be >= 1", count)
    return count


def _rotor_speed(reader: TomlTable) -> float:
    omega = reader.real("omega_rad_s")
    # The rotation sense is fixed by the frame conventions; a negative speed would silently
    # flip it.
    if omega < 0.0:
        raise reader.fail("omega_rad_s", "must be >= 0", omega)
    return omega


def _root_type(reader: TomlTable) -> str:
    root = reader.string("root")
    if root not in ROOT_TYPES:
        raise reader.fail("root", f"must be one of {', '.join(map(repr, ROOT_TYPES))}", root)
    return root


def _hinge_offset(reader: TomlTable) -> float:
    # Checked for both root types: an unused but nonsensical value is still a mistake.
    # The bound against the beam root is checked once the sectional table is known.
    offset = reader.real("hinge_offset_m", default=0.0)
    if offset < 0.0:
        raise reader.fail("hinge_offset_m", "hinge outside the blade: must be >= 0", offset)
    return offset


def _precone_deg(reader: TomlTable) -> float:
    precone = reader.real("precone_deg", default=0.0)
    if not -PRECONE_LIMIT_DEG < precone < PRECONE_LIMIT_DEG:
        raise reader.fail("precone_deg", f"must lie in (-{PRECONE_LIMIT_DEG:g}, "
                          f"{PRECONE_LIMIT_DEG:g}) deg", precone)
    return precone


# --- [blade] ---------------------------------------------------------------------------------

def _parse_blade(reader: TomlTable) -> BladeSpec:
    reader.reject_unknown_keys(BLADE_KEYS)
    elements = _positive_count(reader, "elements")
    properties_path = _properties_path(reader)
    # Errors inside the CSV propagate as they are: they already name the CSV file and row.
    sections = load_section_table(properties_path)
    return BladeSpec(properties_path=properties_path, sections=sections, elements=elements)


def _properties_path(reader: TomlTable) -> Path:
    text = reader.string("properties")
    if not text.strip():
        raise reader.fail("properties", "must name a CSV file", text)
    # Relative to the case file, not the working directory, so cases can be run from anywhere.
    path = (reader.source.parent / text).resolve()
    if not path.is_file():
        raise reader.fail("properties", f"sectional-property file not found: {path}", text)
    return path


# --- [root] and [tip] ------------------------------------------------------------------------

def _parse_root(reader: TomlTable) -> RootHardware:
    reader.reject_unknown_keys(ROOT_KEYS)
    scalars = {key: _non_negative(reader, key) for key in ROOT_KEYS
               if key not in ("lag_damper_hub_point_m", "lag_damper_blade_radius_m", "pitch_horn_arm_m", "pitch_link_phase_deg",
                              "pitch_link_foot_radius_m", "pitch_link_length_m")}
    # The horn arm is signed: + ahead of the pitch axis (leading-edge link).
    scalars["pitch_horn_arm_m"] = reader.real("pitch_horn_arm_m", default=0.0)
    hub_point = _point3(reader, "lag_damper_hub_point_m")
    blade_radius = reader.real("lag_damper_blade_radius_m", default=-1.0) if "lag_damper_blade_radius_m" in reader.table else None
    if (hub_point is None) != (blade_radius is None):
        raise reader.fail("lag_damper_hub_point_m", "give both lag_damper_hub_point_m and lag_damper_blade_radius_m, or neither",
                          reader.table.get("lag_damper_hub_point_m"))
    if blade_radius is not None and blade_radius <= 0.0:
        raise reader.fail("lag_damper_blade_radius_m", "must be > 0", blade_radius)
    phase, foot = _pitch_link_foot(reader)
    length = reader.real("pitch_link_length_m", default=0.45)
    if length <= 0.0:
        raise reader.fail("pitch_link_length_m", "must be > 0", length)
    return RootHardware(**scalars, pitch_link_phase_rad=phase, pitch_link_foot_radius_m=foot, pitch_link_length_m=length,
                        lag_damper_hub_point_m=hub_point, lag_damper_blade_radius_m=blade_radius)


def _pitch_link_foot(reader: TomlTable) -> tuple[float | None, float | None]:
    """(phi [rad], r [m]) of the link's foot on the rotating plate, or (None, None) for a vertical link."""
    stated = [key in reader.table for key in ("pitch_link_phase_deg", "pitch_link_foot_radius_m")]
    if stated[0] != stated[1]:
        raise reader.fail("pitch_link_foot_radius_m", "give both pitch_link_phase_deg and pitch_link_foot_radius_m, or neither",
                          reader.table.get("pitch_link_foot_radius_m"))
    if not stated[0]:
        return None, None
    radius = reader.real("pitch_link_foot_radius_m")
    if radius <= 0.0:
        raise reader.fail("pitch_link_foot_radius_m", "must be > 0", radius)
    return math.radians(reader.real("pitch_link_phase_deg")), radius


def _non_negative(reader: TomlTable, key: str) -> float:
    value = reader.real(key, default=0.0)
    if value < 0.0:
        raise reader.fail(key, "must be >= 0 (stiffness, damping and radii are magnitudes)", value)
    return value


def _point3(reader: TomlTable, key: str) -> tuple[float, float, float] | None:
    if key not in reader.table:
        return None
    value = reader.table[key]
    if (not isinstance(value, list) or len(value) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)):
        raise reader.fail(key, "must be an array of three finite numbers [x, y, z] in metres", value)
    return tuple(float(v) for v in value)


def _parse_tip(reader: TomlTable, blade: BladeSpec) -> TipSweep:
    reader.reject_unknown_keys(TIP_KEYS)
    start = reader.real("sweep_start_m")
    sweep_deg = reader.real("sweep_deg")
    r_root, r_tip = float(blade.sections.r_m[0]), float(blade.sections.r_m[-1])
    if not r_root < start < r_tip:
        raise reader.fail("sweep_start_m", f"must lie inside the blade ({r_root!r}, {r_tip!r}) m", start)
    if not -45.0 < sweep_deg < 45.0:
        raise reader.fail("sweep_deg", "must lie in (-45, 45) deg", sweep_deg)
    return TipSweep(start_m=start, sweep_rad=sweep_deg * DEG)


# --- cross-table checks ----------------------------------------------------------------------

def _check_blade_fits_rotor(source: Path, rotor: RotorSpec, blade: BladeSpec) -> None:
    """The flexible beam spans the first to the last station; it must fit the rotor."""
    sections = blade.sections
    r_root, r_tip = float(sections.r_m[0]), float(sections.r_m[-1])
    if rotor.hinge_offset_m > r_root:
        raise CaseError(source, "rotor.hinge_offset_m",
                        f"hinge outside the blade: must be at or inboard of the beam root, the "
                        f"first station r_m = {r_root!r} m of {sections.source}",
                        rotor.hinge_offset_m)
    if abs(r_tip - rotor.radius_m) > TIP_RADIUS_RTOL * rotor.radius_m:
        where = "beyond" if r_tip > rotor.radius_m else "short of"
        raise CaseError(source, "rotor.radius_m",
                        f"the last station r_m = {r_tip!r} m of {sections.source} lies {where} the rotor "
                        f"radius: the table must reach the tip (within {TIP_RADIUS_RTOL:.1%})", rotor.radius_m)
