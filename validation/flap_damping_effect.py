"""What the flap damping changes: the root flap response, and (it should not) the structural loads.

Problem
    Prescribed airloads carry no aerodynamic damping, so the rigid flap mode (about 1.04/rev) is
    resonant with 1/rev; the seed paper adds 4 % (counter 8534) and 5 % (9017) of critical damping
    "in flap". It reports that this damping "primarily affects the first flap mode": the 1/rev root
    flap angle changes (about 20 % between no damping and 4 %, its Fig. 7b), while "the structural
    loads due to bending remain unaffected". This script runs one flight case at several flap
    damping ratios (the rest of its ``[damping]`` table unchanged) and tabulates the 1/rev root flap
    angle against the peak to peak and 1-5/rev of the pitch-link load and of the flap, chord and
    torsion moments at 11.3, 50 and 90 % R.

Source
    Seed paper, "High-Speed Flight" (Fig. 7) and "High Altitude Stall Flight" (Fig. 14). The bundled
    airloads and damper force are SYNTHETIC stand-ins (their files say so): the table shows the
    model's sensitivity, not a comparison with flight data.

Run: ``python -m rotor_exudyn.validation.flap_damping_effect [CASE] [--ratios 0.01,0.04] [--json PATH]``
(two UH-60A runs: about a minute).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import numpy as np

from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.analysis.blade_loads import BladeLoads
from rotor_exudyn.analysis.harmonics import harmonics
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.run import run_flight

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
DEFAULT_CASE = DATA / "c8534" / "case.toml"
DEFAULT_BLADE = DATA / "blade.toml"
REPORT_STATIONS = (0.113, 0.50, 0.90)
QUANTITIES = ("flap_moment_Nm", "chord_moment_Nm", "torsion_Nm")


@dataclasses.dataclass(frozen=True)
class DampingRun:
    """One flap damping ratio: the last revolution's loads and how the march went."""

    flap_ratio: float
    loads: BladeLoads
    converged: bool
    revolutions: int


@dataclasses.dataclass(frozen=True)
class DampingEffect:
    case: str
    synthetic_inputs: bool
    runs: tuple[DampingRun, ...]


def run(case: Path = DEFAULT_CASE, ratios=(0.01, 0.04), blade: Path = DEFAULT_BLADE,
        settings: FlightSettings = FlightSettings(max_revolutions=100, progress=False)) -> DampingEffect:
    flight = load_flight_case(case)
    runs = []
    for ratio in ratios:
        spec = dataclasses.replace(flight.spec, damping=dataclasses.replace(flight.spec.damping, flap_ratio=ratio))
        solution = run_flight(blade, dataclasses.replace(flight, spec=spec), "multibody", settings).solution
        runs.append(DampingRun(ratio, solution.loads[0], solution.converged, solution.revolutions))
    return DampingEffect(flight.spec.name, solution.synthetic_inputs, tuple(runs))


def signals(loads: BladeLoads) -> dict[str, np.ndarray]:
    """The reported outputs of one run, by name."""
    out = {"pitch_link_N": loads.pitch_link_N}
    for quantity in QUANTITIES:
        rows = getattr(loads, quantity)
        for r in REPORT_STATIONS:
            out[f"{quantity} {100 * r:.1f}%R"] = rows[int(np.argmin(np.abs(loads.station_r_over_R - r)))]
    return out


def table(effect: DampingEffect) -> list[dict]:
    """Per run and output: peak to peak and 1-5/rev amplitudes, and the 1/rev root flap [deg]."""
    rows = []
    for item in effect.runs:
        flap = harmonics(item.loads.root_flap_rad, 1).amplitude[1]
        for name, values in signals(item.loads).items():
            h = harmonics(values, 5)
            rows.append({"flap_ratio": item.flap_ratio, "root_flap_1rev_deg": float(np.degrees(flap)), "output": name,
                         "peak_to_peak": float(np.ptp(values)), "harmonics_1_5": h.amplitude[1:].tolist(),
                         "converged": item.converged, "revolutions": item.revolutions})
    return rows


def report(effect: DampingEffect) -> None:
    label = " (SYNTHETIC inputs)" if effect.synthetic_inputs else ""
    print(f"{effect.case}{label}: flap damping effect")
    for item in effect.runs:
        flap = np.degrees(harmonics(item.loads.root_flap_rad, 1).amplitude[1])
        print(f"  flap_ratio {item.flap_ratio:.3f}: 1/rev root flap {flap:.3f} deg, {item.revolutions} revolutions, "
              f"converged {item.converged}")
    print(f"  {'output':28s} " + " ".join(f"{'pp @' + format(i.flap_ratio, '.2f'):>12s}" for i in effect.runs) + "  1-5/rev per run")
    per_run = [signals(i.loads) for i in effect.runs]
    for name in per_run[0]:
        pp = " ".join(f"{np.ptp(s[name]):12.1f}" for s in per_run)
        hs = " | ".join(" ".join(f"{a:7.1f}" for a in harmonics(s[name], 5).amplitude[1:]) for s in per_run)
        print(f"  {name:28s} {pp}  {hs}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", nargs="?", type=Path, default=DEFAULT_CASE)
    parser.add_argument("--blade", type=Path, default=DEFAULT_BLADE)
    parser.add_argument("--ratios", default="0.01,0.04", help="flap damping ratios, comma separated")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    effect = run(args.case, tuple(float(x) for x in args.ratios.split(",")), args.blade)
    report(effect)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"case": effect.case, "synthetic_inputs": effect.synthetic_inputs, "rows": table(effect)}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
