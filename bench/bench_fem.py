"""Speed of the classical FEM on the UH-60A blade (20 elements, 186 DOFs); prints, never asserts.

Targets: the eigen analysis takes well under a second; the modal time response of one revolution at
1 deg steps is at least 20x faster than the full FEM one.

    .venv/bin/python bench/bench_fem.py
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from rotor_exudyn.conventions import DEG
from rotor_exudyn.fem import FullSystem, build_model, distributed_loads, integrate_hht, modal_model, modes, steady_state
from rotor_exudyn.inputs import load_case

CASE = Path(__file__).resolve().parent.parent / "data" / "uh60a" / "blade.toml"


def best_of(repeats, fn):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return min(times), result


def main() -> None:
    model = build_model(load_case(CASE))
    t_steady, steady = best_of(3, lambda: steady_state(model, 14.5 * DEG))
    t_modes, _ = best_of(5, lambda: modes(model, steady, 10))
    print(f"UH-60A, {model.mesh.elements} elements, {model.dof_count} DOFs ({model.free_dofs().size} free)")
    print(f"steady state (Newton, {steady.iterations} iterations): {t_steady * 1e3:.1f} ms")
    print(f"eigen analysis, 10 modes (linearise + eigh + classify): {t_modes * 1e3:.1f} ms")

    omega = model.omega_rad_s
    t = np.arange(361) * (np.radians(1.0) / omega)          # one revolution at 1 deg steps
    unit_lift = distributed_loads(model, steady.q, 0.0, 1.0, 0.0)
    load = lambda time_s, q: 300.0 * np.cos(3 * omega * time_s) * unit_lift  # noqa: E731 - 300 N/m at 3/rev
    reduced = modal_model(model, steady, 10)
    t_modal, _ = best_of(3, lambda: integrate_hht(reduced, load, t, alpha=-0.1))
    t_full, history = best_of(1, lambda: integrate_hht(FullSystem(model, steady), load, t, alpha=-0.1))
    print(f"one revolution, 360 steps, HHT alpha = -0.1: full FEM {t_full:.2f} s "
          f"({history.newton_iterations[1:].mean():.2f} Newton iterations/step), modal (10 modes) {t_modal * 1e3:.1f} ms, "
          f"ratio {t_full / t_modal:.0f}x")


if __name__ == "__main__":
    main()
