"""UH-60A blade frequencies (classical FEM) against the seed paper's Table 2, and the fan plot.

Table 2: the first ten coupled frequencies at 100 % rotor speed, collective 14.5 deg, equivalent
root torsion spring 1090 ft lb/deg, computed by the paper's authors with their classical FEM (a
computed reference, not a measurement). Tolerance: 5 % and the same mode type. The tenth mode (the
second torsion, 14.29/rev against 12.93/rev) is a known failure: the public property table's root
region lacks the pitch inertia of the cuff, horn and damper bracket (docs/uh60a_frequencies.md).

    rotor-exudyn validate uh60a_frequencies [--out DIR] [--json PATH]
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rotor_exudyn.conventions import DEG
from rotor_exudyn.fem import build_model, modes, steady_state
from rotor_exudyn.fem.fanplot import FanPlot, fan_plot, load_reference_fan_plot, plot_fan
from rotor_exudyn.inputs import load_case

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
CASE = DATA / "blade.toml"
COLLECTIVE_RAD = 14.5 * DEG
# Seed paper, Table 2: UH-60A blade frequencies [/rev] at 100 % speed, collective 14.5 deg, 1090 ft lb/deg.
TABLE_2 = (("lag", 0.27), ("flap", 1.04), ("flap", 2.87), ("torsion", 4.38), ("lag", 4.76), ("flap", 5.22),
           ("flap", 7.81), ("flap", 11.44), ("lag", 12.52), ("torsion", 12.93))
TOLERANCE = 0.05
KNOWN_FAILURES = (10,)   # mode numbers, 1-based


@dataclass(frozen=True)
class ModeRow:
    mode: int
    paper_type: str
    paper_per_rev: float
    fem_type: str
    fem_per_rev: float

    @property
    def relative_error(self) -> float:
        return self.fem_per_rev / self.paper_per_rev - 1.0

    @property
    def passed(self) -> bool:
        return self.fem_type == self.paper_type and abs(self.relative_error) <= TOLERANCE


@dataclass(frozen=True)
class Uh60aFrequencyResult:
    rows: tuple[ModeRow, ...]
    fan: FanPlot

    @property
    def passed(self) -> bool:
        """Every mode within tolerance but the known failures (which must still fail: a pass
        there means the data changed and the documentation is out of date)."""
        return all(row.passed != (row.mode in KNOWN_FAILURES) for row in self.rows)


def run() -> Uh60aFrequencyResult:
    model = build_model(load_case(CASE))
    result = modes(model, steady_state(model, COLLECTIVE_RAD), len(TABLE_2))
    rows = tuple(ModeRow(k + 1, kind, per_rev, result.types[k], float(result.per_rev[k]))
                 for k, (kind, per_rev) in enumerate(TABLE_2))
    return Uh60aFrequencyResult(rows, fan_plot(model, COLLECTIVE_RAD))


def to_json(result: Uh60aFrequencyResult) -> dict:
    return {
        "collective_deg": COLLECTIVE_RAD / DEG,
        "modes": [{"mode": row.mode, "paper_type": row.paper_type, "paper_per_rev": row.paper_per_rev,
                   "fem_type": row.fem_type, "fem_per_rev": row.fem_per_rev, "relative_error": row.relative_error,
                   "passed": row.passed, "known_failure": row.mode in KNOWN_FAILURES} for row in result.rows],
        "tolerance_relative": TOLERANCE,
        "passed": result.passed,
    }


def report(result: Uh60aFrequencyResult) -> None:
    print("UH-60A frequencies at 100 % speed, collective 14.5 deg [/rev]: FEM against the paper's Table 2")
    for row in result.rows:
        known = "  (known failure)" if row.mode in KNOWN_FAILURES else ""
        print(f"  {row.mode:2d} {row.paper_type:8s} {row.paper_per_rev:6.2f}  FEM {row.fem_type:8s} "
              f"{row.fem_per_rev:7.3f}  {100 * row.relative_error:+6.1f} %{known}")
    print("PASSED" if result.passed else "FAILED", f"(tolerance {100 * TOLERANCE:.0f} %, mode type must match)")


def plot_fan_with_reference(result: Uh60aFrequencyResult):
    """The fan plot with the digitized reference fan plot (another code's, computed) and Table 2."""
    return plot_fan(result.fan, load_reference_fan_plot(DATA / "fanplot_reference.csv"),
                    table_per_rev=[per_rev for _, per_rev in TABLE_2], table_label="seed paper Table 2 (computed)")


def plot(result: Uh60aFrequencyResult, out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "uh60a_fan_plot.png"
    plot_fan_with_reference(result).savefig(path, dpi=100)
    return [path]
