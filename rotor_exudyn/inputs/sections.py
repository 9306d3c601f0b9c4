"""Blade sectional-property table read from a CSV file.

The file format and its validation rules are documented in ``docs/input_files.md``. In short:
a header row naming the columns, then one row per station in order of increasing radius from
the rotor centre; lines whose first non-blank character is ``#`` are comments. The table is
interpreted as piecewise linear in radius between stations, which is what :meth:`SectionTable.at`
and :meth:`SectionTable.average` evaluate exactly.

Everything stored is SI; the only unit conversion at this edge is ``twist_deg`` -> ``twist_rad``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rotor_exudyn.conventions import DEG
from rotor_exudyn.inputs.arrays import read_only_array
from rotor_exudyn.inputs.csv_table import Row, parse_rows, read_lines, split_header_and_rows
from rotor_exudyn.inputs.errors import CaseError, unknown_name_problem

# --- CSV columns ---------------------------------------------------------------------------
REQUIRED_COLUMNS = ("r_m", "mass_kg_per_m", "EI_flap_Nm2", "EI_lag_Nm2", "GJ_Nm2", "EA_N")
# Optional columns and their defaults; I_polar_kgm is absent on purpose: its default is
# I_flap_kgm + I_lag_kgm (perpendicular-axis theorem), computed per row.
OPTIONAL_DEFAULTS = {
    "twist_deg": 0.0,
    "cg_offset_m": 0.0,
    "tc_offset_m": 0.0,
    "I_flap_kgm": 0.0,
    "I_lag_kgm": 0.0,
    "qc_offset_m": 0.0,
}
OPTIONAL_COLUMNS = tuple(OPTIONAL_DEFAULTS) + ("I_polar_kgm",)
ALLOWED_COLUMNS = REQUIRED_COLUMNS + OPTIONAL_COLUMNS

POSITIVE_COLUMNS = ("mass_kg_per_m", "EI_flap_Nm2", "EI_lag_Nm2", "GJ_Nm2", "EA_N")
# Plausibility. A value this many times its column's median, or beyond the ceiling, is a unit or
# exponent slip, not a blade: the UH-60A table's largest value is 311 times its median (the polar
# inertia of the lumped root hardware; 115 for the mass), and no beam this code is meant for (a
# 20 t blade of a metre's depth) comes near the ceilings. Small values are left alone: a 2 mm
# hinge gap legitimately carries 1e-4 of the median mass.
PLAUSIBLE_MEDIAN_RATIO = 1e4
PLAUSIBLE_CEILING = {"mass_kg_per_m": 1e5, "EI_flap_Nm2": 1e13, "EI_lag_Nm2": 1e13, "GJ_Nm2": 1e13, "EA_N": 1e15,
                     "I_flap_kgm": 1e5, "I_lag_kgm": 1e5, "I_polar_kgm": 1e5}
INERTIA_COLUMNS = ("I_flap_kgm", "I_lag_kgm", "I_polar_kgm")
MIN_STATIONS = 2

# Field names of Section / SectionTable property arrays, in storage order.
PROPERTY_FIELDS = (
    "r_m", "mass_kg_per_m", "EI_flap_Nm2", "EI_lag_Nm2", "GJ_Nm2", "EA_N",
    "twist_rad", "cg_offset_m", "tc_offset_m", "I_flap_kgm", "I_lag_kgm", "I_polar_kgm",
    "qc_offset_m",
)
# Round-off allowance when a query radius lies just outside the table (e.g. an element end
# computed as r0 + n*dr), relative to the largest station radius.
SPAN_RTOL = 1e-12


@dataclass(frozen=True)
class Section:
    """Sectional properties at one radius (SI).

    Attributes
    ----------
    r_m : float
        Radius from the rotor centre [m].
    mass_kg_per_m : float
        Mass per unit length [kg/m].
    EI_flap_Nm2, EI_lag_Nm2 : float
        Flapwise (about chordwise y) and lagwise (about z) bending stiffness [N m^2].
    GJ_Nm2 : float
        Torsional stiffness [N m^2].
    EA_N : float
        Axial stiffness [N].
    twist_rad : float
        Built-in twist, + nose up [rad].
    cg_offset_m, tc_offset_m : float
        Chordwise offsets of the centre of gravity and of the tension centre from the elastic
        axis, + toward the leading edge [m].
    I_flap_kgm, I_lag_kgm, I_polar_kgm : float
        Mass moments of inertia per unit length about the section's y axis, its z axis, and
        about the elastic axis (polar) [kg m].
    qc_offset_m : float
        Chordwise position of the quarter chord (the airloads' reference axis) relative to the
        elastic axis, + toward the leading edge [m]; default 0.
    """

    r_m: float
    mass_kg_per_m: float
    EI_flap_Nm2: float
    EI_lag_Nm2: float
    GJ_Nm2: float
    EA_N: float
    twist_rad: float
    cg_offset_m: float
    tc_offset_m: float
    I_flap_kgm: float
    I_lag_kgm: float
    I_polar_kgm: float
    qc_offset_m: float = 0.0


# eq=False: generated __eq__/__hash__ would compare numpy arrays, whose truth value is
# ambiguous; identity semantics are what a loaded table needs.
@dataclass(frozen=True, eq=False)
class SectionTable:
    """Sectional properties at n stations, piecewise linear in radius between them.

    Arrays are converted to float64 copies and made read-only on construction. The loader
    :func:`load_section_table` performs the user-facing validation (with row numbers); the
    constructor only enforces the structural invariants (1-D, equal length, at least two
    stations, strictly increasing radius) with plain ``ValueError``.

    Attributes
    ----------
    source : Path
        File the table was read from.
    r_m : ndarray, shape (n,)
        Station radius from the rotor centre [m], strictly increasing.
    mass_kg_per_m, EI_flap_Nm2, EI_lag_Nm2, GJ_Nm2, EA_N, twist_rad, cg_offset_m, tc_offset_m, \
I_flap_kgm, I_lag_kgm, I_polar_kgm : ndarray, shape (n,)
        Properties at the stations, SI, as described in :class:`Section`.
    """

    source: Path
    r_m: np.ndarray
    mass_kg_per_m: np.ndarray
    EI_flap_Nm2: np.ndarray
    EI_lag_Nm2: np.ndarray
    GJ_Nm2: np.ndarray
    EA_N: np.ndarray
    twist_rad: np.ndarray
    cg_offset_m: np.ndarray
    tc_offset_m: np.ndarray
    I_flap_kgm: np.ndarray
    I_lag_kgm: np.ndarray
    I_polar_kgm: np.ndarray
    qc_offset_m: np.ndarray = None   # (n,) [m]; None -> zeros (the quarter chord on the elastic axis)
    # All property arrays stacked, shape (len(PROPERTY_FIELDS), n), so interpolation is one
    # vectorised operation for every column at once.
    _columns: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "source", Path(self.source))
        if self.qc_offset_m is None:
            object.__setattr__(self, "qc_offset_m", np.zeros_like(np.asarray(self.r_m, dtype=float)))
        # Float copies the caller cannot mutate.
        arrays = [read_only_array(getattr(self, name)) for name in PROPERTY_FIELDS]
        _check_table_shape(arrays)
        for name, array in zip(PROPERTY_FIELDS, arrays):
            object.__setattr__(self, name, array)
        columns = np.vstack(arrays)
        columns.setflags(write=False)
        object.__setattr__(self, "_columns", columns)

    @property
    def n_stations(self) -> int:
        """Number of stations n."""
        return self.r_m.size

    @property
    def length_m(self) -> float:
        """Span of the table, ``r_m[-1] - r_m[0]`` [m]."""
        return float(self.r_m[-1] - self.r_m[0])

    def total_mass_kg(self) -> float:
        """Integral of the piecewise-linear mass distribution over the table span [kg]."""
        return float(_trapezoid_integral(self.r_m, self.mass_kg_per_m))

    def at(self, r_m: float) -> Section:
        """Properties at radius ``r_m`` by linear interpolation between stations.

        Parameters
        ----------
        r_m : float
            Radius from the rotor centre [m], within ``[r_m[0], r_m[-1]]`` (a round-off
            excess of ``SPAN_RTOL`` times the largest station radius is clipped).

        Returns
        -------
        Section

        Raises
        ------
        ValueError
            If ``r_m`` lies outside the table span. This is a programming error, not an input
            error, hence a plain ``ValueError`` rather than :class:`CaseError`.
        """
        r = self._clip_to_span(r_m)
        values = self._interpolate(np.array([r]))[:, 0]
        return self._section(values)

    def average(self, r_a: float, r_b: float) -> Section:
        """Exact mean of the piecewise-linear properties over ``[r_a, r_b]``.

        Each property is integrated analytically over every linear piece between ``r_a``, the
        stations strictly inside the interval, and ``r_b`` (the trapezoid rule is exact for a
        linear piece), then divided by ``r_b - r_a``. This is the property set a finite element
        spanning ``[r_a, r_b]`` uses.

        Parameters
        ----------
        r_a, r_b : float
            Interval ends [m], ``r_a < r_b``, both within the table span.

        Returns
        -------
        Section
            The means; ``r_m`` of the result is the interval midpoint.

        Raises
        ------
        ValueError
            If ``r_b <= r_a`` or an end lies outside the table span.
        """
        a, b = self._clip_to_span(r_a), self._clip_to_span(r_b)
        if not b > a:
            raise ValueError(f"average() needs r_a < r_b, got r_a={r_a!r}, r_b={r_b!r}")
        inside = self.r_m[(self.r_m > a) & (self.r_m < b)]
        breakpoints = np.concatenate(([a], inside, [b]))
        values = self._interpolate(breakpoints)
        means = _trapezoid_integral(breakpoints, values) / (b - a)
        means[0] = 0.5 * (a + b)
        # The element's c.g. is where its mass is: the mass-weighted mean offset, int m e / int m
        # (a plain mean would lose a concentrated offset mass such as the UH-60A root fitting).
        mass, offset = values[PROPERTY_FIELDS.index("mass_kg_per_m")], values[PROPERTY_FIELDS.index("cg_offset_m")]
        means[PROPERTY_FIELDS.index("cg_offset_m")] = _product_integral(breakpoints, mass, offset) / _trapezoid_integral(breakpoints, mass)
        return self._section(means)

    def _clip_to_span(self, r_m: float) -> float:
        r = float(r_m)
        r_first, r_last = float(self.r_m[0]), float(self.r_m[-1])
        tolerance = SPAN_RTOL * max(abs(r_first), abs(r_last))
        if not (r_first - tolerance <= r <= r_last + tolerance):
            raise ValueError(
                f"radius {r!r} m is outside the sectional table span "
                f"[{r_first!r}, {r_last!r}] m of {self.source}"
            )
        return min(max(r, r_first), r_last)

    def _interpolate(self, radii: np.ndarray) -> np.ndarray:
        """All property columns at ``radii`` (within the span), shape (n_fields, len(radii))."""
        segment = np.clip(np.searchsorted(self.r_m, radii, side="right") - 1,
                          0, self.n_stations - 2)
        r_lo, r_hi = self.r_m[segment], self.r_m[segment + 1]
        weight = (radii - r_lo) / (r_hi - r_lo)
        # (1-w)*lo + w*hi (not lo + w*(hi-lo)) reproduces station values exactly at w = 0 and 1.
        return (1.0 - weight) * self._columns[:, segment] + weight * self._columns[:, segment + 1]

    @staticmethod
    def _section(values: np.ndarray) -> Section:
        return Section(**{name: float(v) for name, v in zip(PROPERTY_FIELDS, values)})


def _check_table_shape(arrays: list[np.ndarray]) -> None:
    radius = arrays[0]
    if radius.ndim != 1 or radius.size < MIN_STATIONS:
        raise ValueError(f"r_m must be 1-D with at least {MIN_STATIONS} stations, "
                         f"got shape {radius.shape}")
    for name, array in zip(PROPERTY_FIELDS, arrays):
        if array.shape != radius.shape:
            raise ValueError(f"{name} has shape {array.shape}, r_m has {radius.shape}")
    if not np.all(np.diff(radius) > 0.0):
        raise ValueError("r_m must be strictly increasing")


def _trapezoid_integral(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Integral over x of the piecewise-linear interpolant of y (last axis), exact."""
    return np.sum(0.5 * (y[..., 1:] + y[..., :-1]) * np.diff(x), axis=-1)


# --- CSV reading -----------------------------------------------------------------------------

def load_section_table(path: str | Path) -> SectionTable:
    """Read and validate a sectional-property CSV file.

    Parameters
    ----------
    path : str or Path
        CSV file, format as documented in ``docs/input_files.md``.

    Returns
    -------
    SectionTable
        With ``source`` the resolved path, optional columns filled with their defaults and
        ``twist_deg`` converted to ``twist_rad``.

    Raises
    ------
    CaseError
        If the file is missing or unreadable, or violates any rule of the format; the message
        names the file, the line / data row and column, and the offending value.
    """
    source = Path(path).resolve()
    lines = read_lines(source, "sectional-property")
    header_line, header, rows = split_header_and_rows(
        source, lines, "empty table: no header row and no stations")
    _check_header(source, header_line, header)
    _check_station_count(source, header_line, rows)
    values = parse_rows(source, header, rows, header)
    columns = _complete_columns(dict(zip(header, values.T)))
    _check_column_values(source, rows, columns)
    return _build_table(source, columns)


def _check_station_count(source: Path, header_line: int, rows: list[Row]) -> None:
    if not rows:
        raise CaseError(source, f"line {header_line} (header)",
                        "empty table: header row but no stations")
    if len(rows) < MIN_STATIONS:
        raise CaseError(source, rows[-1].where(),
                        f"fewer than {MIN_STATIONS} stations", len(rows))


def _check_header(source: Path, line: int, header: list[str]) -> None:
    where = f"line {line} (header)"
    seen = set()
    for name in header:
        if name in seen:
            raise CaseError(source, where, "duplicate column", name)
        seen.add(name)
    for name in header:
        if name not in ALLOWED_COLUMNS:
            raise CaseError(source, where, unknown_name_problem("column", name, ALLOWED_COLUMNS),
                            name)
    for name in REQUIRED_COLUMNS:
        if name not in seen:
            raise CaseError(source, where, f"missing required column {name!r}; required are "
                            f"{', '.join(REQUIRED_COLUMNS)}", header)


def _complete_columns(columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Add absent optional columns with their documented defaults."""
    n = len(columns["r_m"])
    completed = dict(columns)
    for name, default in OPTIONAL_DEFAULTS.items():
        completed.setdefault(name, np.full(n, default))
    if "I_polar_kgm" not in completed:
        # I_flap and I_lag are about the c.g., I_polar about the elastic axis: perpendicular-axis
        # theorem at the c.g., then the parallel-axis shift by the chordwise c.g. offset.
        completed["I_polar_kgm"] = (completed["I_flap_kgm"] + completed["I_lag_kgm"]
                                    + completed["mass_kg_per_m"] * completed["cg_offset_m"] ** 2)
    return completed


def _check_column_values(source: Path, rows: list[Row], columns: dict[str, np.ndarray]) -> None:
    # Runs over the completed columns: defaults always pass, so any offender is a written cell.
    _check_sign(source, rows, columns, "r_m", columns["r_m"] < 0.0, "negative radius")
    _check_strictly_increasing(source, rows, columns["r_m"])
    for name in POSITIVE_COLUMNS:
        _check_sign(source, rows, columns, name, columns[name] <= 0.0, "must be positive")
    for name in INERTIA_COLUMNS:
        _check_sign(source, rows, columns, name, columns[name] < 0.0, "must not be negative")
    for name in POSITIVE_COLUMNS + INERTIA_COLUMNS:
        _check_plausible(source, rows, columns, name)


def _check_plausible(source: Path, rows: list[Row], columns: dict[str, np.ndarray], name: str) -> None:
    values = columns[name]
    ceiling = PLAUSIBLE_CEILING[name]
    _check_sign(source, rows, columns, name, values > ceiling, f"implausibly large (above {ceiling:g}): a unit or exponent slip?")
    nonzero = values[values > 0.0]
    if nonzero.size:
        median = float(np.median(nonzero))
        ratio = np.where(values > 0.0, values / median, 1.0)
        _check_sign(source, rows, columns, name, ratio > PLAUSIBLE_MEDIAN_RATIO,
                    f"implausible: more than {PLAUSIBLE_MEDIAN_RATIO:g} times the column's median {median:g} "
                    "(a unit or exponent slip?)")


def _check_sign(source: Path, rows: list[Row], columns: dict[str, np.ndarray], name: str,
                bad: np.ndarray, problem: str) -> None:
    """Raise for the first row flagged in ``bad`` (boolean per row) in column ``name``."""
    offenders = np.flatnonzero(bad)
    if offenders.size:
        i = offenders[0]
        raise CaseError(source, rows[i].where(name), problem, float(columns[name][i]))


def _check_strictly_increasing(source: Path, rows: list[Row], radius: np.ndarray) -> None:
    offenders = np.flatnonzero(np.diff(radius) <= 0.0)
    if offenders.size:
        i = offenders[0]
        first, second = rows[i], rows[i + 1]
        where = (f"data rows {first.number} and {second.number} "
                 f"(lines {first.line} and {second.line}), column 'r_m'")
        raise CaseError(source, where, "stations not strictly increasing in radius",
                        (float(radius[i]), float(radius[i + 1])))


def _build_table(source: Path, columns: dict[str, np.ndarray]) -> SectionTable:
    fields = {name: columns[name] for name in PROPERTY_FIELDS if name != "twist_rad"}
    return SectionTable(source=source, twist_rad=columns["twist_deg"] * DEG, **fields)


def _product_integral(x: np.ndarray, f: np.ndarray, g: np.ndarray) -> float:
    """Exact integral of the product of two piecewise-linear functions sampled at ``x``."""
    h = np.diff(x)
    return float(np.sum(h / 6.0 * (2.0 * f[:-1] * g[:-1] + f[:-1] * g[1:] + f[1:] * g[:-1] + 2.0 * f[1:] * g[1:])))
