"""Experiment: Newton-Picard with the single blade's own one-revolution map, linearised along the
k-th corrected revolution (``--linearised-revolution``; the pipeline uses
``flight.newton_picard.LINEARISED_REVOLUTION``), revolution by revolution against a reference
march (docs/periodic_solution.md, "The blade's own map, linearised").

    .venv/bin/python bench/linearised_map_experiment.py 8534 --reference /tmp/ref_8534.pkl
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from identified_map_experiment import describe
from newton_picard_experiment import advance, single_blade
from rotor_exudyn.flight.newton_picard import LINEARISED_REVOLUTION, NewtonPicard
from rotor_exudyn.flight.periodicity import PeriodicityMonitor


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("counter", choices=("8534", "9017"))
    parser.add_argument("--reference", type=Path, default=None, help="pickle of the reference loads (read or written)")
    parser.add_argument("--revolutions", type=int, default=12)
    parser.add_argument("--linearised-revolution", type=int, default=LINEARISED_REVOLUTION,
                        help="the corrected revolution whose tangent gives the map (0: the FEM's map throughout)")
    args = parser.parse_args(argv)
    target, reference, settings, revolution_map, blade = single_blade(args.counter, args.reference)
    accelerator = NewtonPicard(blade, revolution_map, linearised_revolution=args.linearised_revolution or None)
    print("FEM's multipliers |mu| (cycles/rev):", describe(accelerator.multipliers))
    controls = np.array(blade.initial_controls(target), dtype=float)
    monitor = PeriodicityMonitor(settings.harmonics)
    linearised = accelerator.settling_revolutions + args.linearised_revolution
    for revolution in range(1, args.revolutions + 1):
        nominal = revolution > accelerator.settling_revolutions
        start = time.perf_counter()
        controls, line = advance(blade, accelerator, revolution, nominal, controls, settings, target, monitor, reference)
        print(line + (f"; linearised in {time.perf_counter() - start:.1f} s" if revolution == linearised else ""), flush=True)
        if revolution == linearised:
            print("the blade's own multipliers |mu| (cycles/rev):", describe(accelerator.multipliers))


if __name__ == "__main__":
    main()
