"""Speed of the FEM flight formulations on UH-60A counter 8534 (1 deg steps); prints, never asserts.

Targets: full FEM at most 0.5 s per revolution, modal HHT at most 0.03 s per revolution, the modal
harmonic balance at most 50 ms, a ``compare`` of one flight (three formulations) under a minute.
Each of 7 revolutions is timed after two revolutions of start-up, under the settling damping, with
the controls at the trim's first guess (the cost per revolution does not depend on the trim); the
median is printed, with the range (this VM's timings scatter by up to 40 %).

    .venv/bin/python bench/bench_fem_flight.py [--compare]
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from rotor_exudyn.airloads import load_flight_case
from rotor_exudyn.fem.formulation import FemFormulation
from rotor_exudyn.flight import FlightSettings, TrimTarget
from rotor_exudyn.inputs import load_case
from rotor_exudyn.run import MODAL_MODES, build_formulation

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"


def formulation(name: str) -> tuple[FemFormulation, TrimTarget]:
    """The named formulation of counter 8534 ("fem", "modal", or "multibody" for
    ``bench_periodic``), as ``rotor-exudyn run`` builds it."""
    case = load_case(DATA / "blade.toml")
    flight = load_flight_case(DATA / "c8534" / "case.toml")
    model = build_formulation(name, case, flight, FlightSettings(progress=False), blades=1)
    return model, TrimTarget.from_controls(flight.spec.controls)


def seconds_per_revolution(name: str, revolutions: int = 7) -> tuple[float, float, float, float]:
    """(median, min, max) wall time of one revolution [s], and the Newton corrections per step."""
    model, target = formulation(name)
    return time_revolutions(model, model.initial_controls(target), revolutions)


def time_revolutions(model, controls, revolutions: int, timed_settling: float | None = 0.9) -> tuple[float, float, float, float]:
    """Two untimed revolutions under the settling damping, then ``revolutions`` timed ones under
    ``timed_settling`` (None: the rotor's own damping): (median, min, max) [s] and the Newton
    iterations per step of the timed ones."""
    for _ in range(2):
        model.advance_revolution(controls, 0.9)
    before = model.newton_iterations_per_step
    times = []
    for _ in range(revolutions):
        start = time.perf_counter()
        model.advance_revolution(controls, timed_settling)
        times.append(time.perf_counter() - start)
    timed_iterations = (model.newton_iterations_per_step * (revolutions + 2) - before * 2) / revolutions
    return float(np.median(times)), min(times), max(times), timed_iterations


def harmonic_balance_seconds(repeats: int = 5) -> tuple[float, int]:
    model, target = formulation("modal")
    model.harmonic_balance(target)          # builds the steady state and the modal model once
    times = []
    for _ in range(repeats):
        result = model.harmonic_balance(target)
        times.append(result.wall_s)
    return min(times), result.iterations


def compare_seconds() -> float:
    from rotor_exudyn.compare import compare_formulations

    start = time.perf_counter()
    compare_formulations(DATA / "blade.toml", DATA / "c8534" / "case.toml", settings=FlightSettings(progress=False))
    return time.perf_counter() - start


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--compare", action="store_true", help="also time a whole compare of counter 8534")
    args = parser.parse_args(argv)
    full, fastest, slowest, iterations = seconds_per_revolution("fem")
    print(f"full FEM: {full:.3f} s/rev median of 7 ({fastest:.3f}-{slowest:.3f}; {iterations:.2f} Newton corrections "
          f"per step)   target 0.5")
    modal, fastest, slowest, _ = seconds_per_revolution("modal")
    print(f"modal FEM ({MODAL_MODES} modes), HHT: {modal:.4f} s/rev median of 7 ({fastest:.4f}-{slowest:.4f})   target 0.03")
    balance, passes = harmonic_balance_seconds()
    print(f"modal FEM, harmonic balance 0-10/rev: {1e3 * balance:.1f} ms ({passes} passes)   target 50")
    if args.compare:
        print(f"compare counter 8534, three formulations: {compare_seconds():.1f} s   target 60")


if __name__ == "__main__":
    main()
