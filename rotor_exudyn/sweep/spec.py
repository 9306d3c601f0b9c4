"""The sweep file: a base case, the formulation and the axes, read and checked up front.

Format (docs/sweeps.md)::

    name = "flap damping, counter 8534"
    blade = "../../data/uh60a/blade.toml"          # base blade case, relative to this file
    flight = "../../data/uh60a/c8534/case.toml"    # base flight case
    formulation = "multibody"                        # optional
    combine = "product"                              # or "zip" (axes of equal length)
    max_revolutions = 40                             # optional march settings
    tolerance = 2e-3
    periodic = "march"                               # or "newton-picard" (multibody only)

    [axes]
    "damping.flap_ratio" = [0.0, 0.02, 0.04, 0.06]  # any scalar of the case files by dotted key
    flight_case = ["../c8534/case.toml", "../c9017/case.toml"]   # or a list of flight-case files

A dotted key names a table and a key of the flight case (``damping``, ``controls``, ``flight``)
or of the blade case (``root``, ``tip``, ``blade``); ``[rotor]`` exists in both, so its keys are
written ``flight_case.rotor.KEY`` or ``blade_case.rotor.KEY``. Every run's files are written and
loaded by the ordinary readers before anything runs, so a bad value gets the readers' message,
prefixed with the axis and the value.
"""
from __future__ import annotations

import copy
import itertools
import math
import tempfile
import tomllib
from dataclasses import dataclass
from pathlib import Path

import tomli_w

from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.flight.solution import PERIODIC_METHODS
from rotor_exudyn.inputs import CaseError, load_case
from rotor_exudyn.inputs.toml_table import TomlTable, read_toml

SWEEP_KEYS = ("name", "blade", "flight", "formulation", "combine", "max_revolutions", "tolerance", "periodic", "axes")
COMBINE = ("product", "zip")
FLIGHT_FILE_AXIS = "flight_case"
FLIGHT_TABLES = ("damping", "controls", "flight")
BLADE_TABLES = ("root", "tip", "blade")
# Keys of the case files that name other files: rewritten as absolute paths in a run's copies.
BLADE_FILE_KEYS = (("blade", "properties"),)
FLIGHT_FILE_KEYS = (("airloads", "file"), ("damper", "file"))


@dataclass(frozen=True)
class Axis:
    """One swept quantity: ``key`` (dotted, or ``flight_case``) and its values."""

    key: str
    values: tuple


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep file."""

    source: Path
    name: str
    blade: Path
    flight: Path
    formulation: str
    combine: str
    max_revolutions: int
    tolerance: float
    axes: tuple[Axis, ...]
    periodic: str = "march"

    def runs(self) -> list[dict]:
        """The parameter set of every run, {axis key: value}, in a fixed order."""
        keys = [axis.key for axis in self.axes]
        values = [axis.values for axis in self.axes]
        rows = itertools.product(*values) if self.combine == "product" else zip(*values)
        return [dict(zip(keys, row)) for row in rows]


@dataclass(frozen=True)
class RunSpec:
    """Everything one run needs, picklable for a worker process or a Dask worker."""

    run_id: str
    parameters: dict
    blade_document: dict      # the blade case TOML, modified, with absolute file paths
    flight_document: dict     # the flight case TOML, modified, with absolute file paths
    formulation: str
    max_revolutions: int
    tolerance: float
    periodic: str = "march"

    def write_cases(self, folder: Path) -> tuple[Path, Path]:
        """The run's two case files in ``folder`` (loadable from anywhere: paths are absolute)."""
        folder.mkdir(parents=True, exist_ok=True)
        blade, flight = folder / "blade.toml", folder / "flight.toml"
        blade.write_text(tomli_w.dumps(self.blade_document))
        flight.write_text(tomli_w.dumps(self.flight_document))
        return blade, flight


class SweepError(CaseError):
    """A bad sweep file or axis value (a ``CaseError``: one line, exit code 2)."""


def load_sweep(path: str | Path, formulations: tuple[str, ...]) -> SweepSpec:
    """Read and check a sweep file (module doc); the axes' values are checked by ``run_specs``."""
    source = Path(path).resolve()
    document = read_toml(source, "sweep")
    top = TomlTable(source, "sweep", {k: v for k, v in document.items()})
    top.reject_unknown_keys(SWEEP_KEYS)
    blade = _existing(top, "blade")
    flight = _existing(top, "flight")
    formulation = top.string("formulation", default="multibody")
    if formulation not in formulations:
        raise top.fail("formulation", f"must be one of {', '.join(formulations)}", formulation)
    combine = top.string("combine", default="product")
    if combine not in COMBINE:
        raise top.fail("combine", f"must be one of {', '.join(COMBINE)}", combine)
    max_revolutions = top.integer("max_revolutions", default=40)
    if max_revolutions < 1:
        raise top.fail("max_revolutions", "must be >= 1", max_revolutions)
    tolerance = top.real("tolerance", default=2e-3)
    if tolerance <= 0.0:
        raise top.fail("tolerance", "must be > 0", tolerance)
    periodic = top.string("periodic", default="march")
    if periodic not in PERIODIC_METHODS:
        raise top.fail("periodic", f"must be one of {', '.join(PERIODIC_METHODS)}", periodic)
    if periodic == "newton-picard" and formulation != "multibody":
        raise top.fail("periodic", f"newton-picard corrects the multibody formulation, not {formulation}", periodic)
    axes = _axes(TomlTable.from_document(source, document, "axes"), combine)
    return SweepSpec(source, top.string("name", default=source.stem), blade, flight, formulation, combine,
                     max_revolutions, tolerance, axes, periodic)


def _existing(table: TomlTable, key: str) -> Path:
    path = (table.source.parent / table.non_empty_string(key)).resolve()
    if not path.is_file():
        raise table.fail(key, f"file not found: {path}", table.table[key])
    return path


def _axes(table: TomlTable, combine: str) -> tuple[Axis, ...]:
    if not table.table:
        raise SweepError(table.source, "[axes]", "needs at least one axis")
    axes = []
    for key, values in table.table.items():
        if not isinstance(values, list) or not values:
            raise table.fail(key, "must be a non-empty array of values", values)
        if key == FLIGHT_FILE_AXIS:
            files = []
            for value in values:
                if not isinstance(value, str) or not (table.source.parent / value).is_file():
                    raise table.fail(key, "every entry must name an existing flight-case file", value)
                files.append(str((table.source.parent / value).resolve()))
            axes.append(Axis(key, tuple(files)))
            continue
        _target(table, key)
        for value in values:
            if isinstance(value, (dict, list)) or (isinstance(value, float) and not math.isfinite(value)):
                raise table.fail(key, "every entry must be a finite scalar", value)
        axes.append(Axis(key, tuple(values)))
    if combine == "zip" and len({len(axis.values) for axis in axes}) > 1:
        raise SweepError(table.source, "[axes]", "combine = \"zip\" needs axes of equal length",
                         {axis.key: len(axis.values) for axis in axes})
    return tuple(axes)


def _target(table: TomlTable, key: str) -> tuple[str, list[str]]:
    """(which file, path of keys) of a dotted axis key."""
    parts = key.split(".")
    if parts[0] in ("flight_case", "blade_case") and len(parts) == 3:
        return parts[0], parts[1:]
    if len(parts) == 2 and parts[0] in FLIGHT_TABLES:
        return "flight_case", parts
    if len(parts) == 2 and parts[0] in BLADE_TABLES:
        return "blade_case", parts
    raise table.fail(key, f"must be TABLE.KEY with a table of the flight case ({', '.join(FLIGHT_TABLES)}) or of the blade "
                     f"case ({', '.join(BLADE_TABLES)}), flight_case.rotor.KEY, blade_case.rotor.KEY, or {FLIGHT_FILE_AXIS}", key)


def run_specs(sweep: SweepSpec) -> list[RunSpec]:
    """Every run's case documents, each loaded once by the ordinary readers (``SweepError`` names
    the axis and the value that a reader refused)."""
    blade_base = _document(sweep.blade, BLADE_FILE_KEYS)
    flight_bases = {}
    specs = []
    axes_table = TomlTable(sweep.source, "axes", {axis.key: list(axis.values) for axis in sweep.axes})
    width = len(str(len(sweep.runs())))
    for index, parameters in enumerate(sweep.runs()):
        flight_path = Path(parameters.get(FLIGHT_FILE_AXIS, sweep.flight))
        if flight_path not in flight_bases:
            flight_bases[flight_path] = _document(flight_path, FLIGHT_FILE_KEYS)
        documents = {"blade_case": copy.deepcopy(blade_base), "flight_case": copy.deepcopy(flight_bases[flight_path])}
        for key, value in parameters.items():
            if key == FLIGHT_FILE_AXIS:
                continue
            which, (table_name, name) = _target(axes_table, key)
            documents[which].setdefault(table_name, {})[name] = value
        run = RunSpec(f"run{index:0{width}d}", parameters, documents["blade_case"], documents["flight_case"],
                      sweep.formulation, sweep.max_revolutions, sweep.tolerance, sweep.periodic)
        _check_loads(sweep, run)
        specs.append(run)
    return specs


def _check_loads(sweep: SweepSpec, run: RunSpec) -> None:
    with tempfile.TemporaryDirectory() as folder:
        blade, flight = run.write_cases(Path(folder))
        try:
            load_case(blade)
            load_flight_case(flight)
        except CaseError as error:
            varied = ", ".join(f"{key} = {value!r}" for key, value in run.parameters.items())
            raise SweepError(sweep.source, "[axes]", f"{run.run_id} ({varied}): {error.where or 'file'}: {error.problem}",
                             error.value if error.has_value else varied) from None


def _document(path: Path, file_keys) -> dict:
    with path.open("rb") as stream:
        document = tomllib.load(stream)
    for table, key in file_keys:
        if table in document and key in document[table]:
            document[table][key] = str((path.parent / document[table][key]).resolve())
    return document

