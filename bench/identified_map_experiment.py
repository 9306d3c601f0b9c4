"""Experiment: Newton-Picard with the multibody blade's own one-revolution map instead of the modal
FEM's (docs/periodic_solution.md, "The multibody blade's own map").

After ``--identify-after`` revolutions (3 of settling, then Newton-Picard with the FEM's map), the
map of the next revolution is differenced on the multibody blade itself: 24 + 1 revolutions from
the same state, each perturbed along one of the FEM's modal coordinates (z = (eta, eta_dot)), read
back in those coordinates. The corrections then use its slow eigenvectors; the FEM's map still
gives the control and pitch sensitivities. The identifying revolutions are not counted: the
experiment asks how many revolutions an exact slow Jacobian would need, not what it costs.

Each identifying revolution restarts Exudyn's integrator with accelerations consistent with its
start state, and the base revolution does the same, so that the differences are those of the
perturbations alone. Newton's tolerance is tightened to ``--newton-tolerance`` for them: at the
march's 1e-5 the differences are noise (multipliers of 5.8 measured).

    .venv/bin/python bench/identified_map_experiment.py 8534 --reference /tmp/ref_8534.pkl
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import exudyn as exu
import numpy as np

from newton_picard_experiment import advance, single_blade
from rotor_exudyn.flight.newton_picard import NewtonPicard, write_modal_change
from rotor_exudyn.flight.periodicity import PeriodicityMonitor
from rotor_exudyn.multibody.state import node_change, read_node_states

CURRENT, START_OF_STEP = exu.ConfigurationType.Current, exu.ConfigurationType.StartOfStep


def run_revolution(blade, k: int) -> None:
    solver = blade._solver
    solver.it.startTime, solver.it.endTime = k * blade.period_s, (k + 1) * blade.period_s
    if not solver.SolveSteps(blade.model.mbs, blade._simulation):
        raise RuntimeError(f"Newton failed at t = {solver.it.currentTime} s: {solver.GetErrorString()}")


def perturbation(revolution_map, j: int, size: float, omega_rad_s: float) -> np.ndarray:
    """Modal coordinate j, scaled so that its largest nodal DOF moves by ``size`` (a rate: size * Omega)."""
    n2 = revolution_map.monodromy.shape[0]
    change = np.zeros(n2)
    shape = np.abs(revolution_map.basis[:, j % (n2 // 2)]).max()
    change[j] = size / shape * (1.0 if j < n2 // 2 else omega_rad_s)
    return change


def identify(blade, corrector, k: int, size: float, newton_tolerance: float, keep_static: bool) -> np.ndarray:
    """The multibody blade's map A (2n, 2n) of revolution k from its present state, in the FEM's
    modal coordinates; the present state is restored afterwards."""
    model, mbs = blade.model, blade.model.mbs
    lead, data, omega = model.blades[0], mbs.systemData, model.case.rotor.omega_rad_s
    revolution_map = corrector.map
    n2 = revolution_map.monodromy.shape[0]
    newton = blade._simulation.timeIntegration.newton
    tolerance, newton.relativeTolerance = newton.relativeTolerance, newton_tolerance
    blade._simulation.solution.sensors.active = False   # the sensors keep the march's revolutions only
    saved, t0 = data.GetSystemState(CURRENT), k * blade.period_s

    def read():
        return read_node_states(mbs, model.hub_node, lead.beam.nodes, lead.azimuth_offset_rad)

    starts, residuals = [], []
    for j in range(-1, n2):
        data.SetSystemState(saved, CURRENT)
        data.SetSystemState(saved, START_OF_STEP)
        base = read()
        if j >= 0:
            write_modal_change(mbs, model.hub_node, lead.beam.nodes, lead.azimuth_offset_rad, revolution_map.basis,
                               perturbation(revolution_map, j, size, omega), base.axes, omega)
        blade.restart_with_consistent_accelerations(t0)
        start = read()
        run_revolution(blade, k)
        starts.append(corrector.modal(node_change(start, base, omega), base.axes))
        residuals.append(corrector.modal(node_change(read(), start, omega), start.axes))
    dz = np.array(starts[1:]).T - starts[0][:, None]
    dr = np.array(residuals[1:]).T - residuals[0][:, None]
    jacobian = dr @ np.linalg.inv(dz)                      # A - I
    if keep_static:
        # The FEM's two static corrections (the last of each half) are stiff: keep their columns.
        n = n2 // 2
        static = [n - 2, n - 1, n2 - 2, n2 - 1]
        free = [j for j in range(n2) if j not in static]
        fem = revolution_map.monodromy - np.eye(n2)
        jacobian = np.zeros((n2, n2))
        jacobian[:, static] = fem[:, static]
        jacobian[:, free] = (dr - fem[:, static] @ dz[static]) @ np.linalg.pinv(dz[free])
    newton.relativeTolerance = tolerance
    blade._simulation.solution.sensors.active = True
    data.SetSystemState(saved, CURRENT)
    data.SetSystemState(saved, START_OF_STEP)
    blade.restart_with_consistent_accelerations(t0)
    return jacobian + np.eye(n2)


def describe(multipliers) -> str:
    order = np.argsort(-np.abs(multipliers))[:14]
    return " ".join(f"{abs(m):.3f} ({np.angle(m) / 2 / np.pi:+.3f})" for m in multipliers[order])


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("counter", choices=("8534", "9017"))
    parser.add_argument("--reference", type=Path, default=None, help="pickle of the reference loads (read or written)")
    parser.add_argument("--revolutions", type=int, default=12)
    parser.add_argument("--identify-after", type=int, default=4, help="revolutions before the map is identified (> 3)")
    parser.add_argument("--size", type=float, default=1e-3, help="largest nodal DOF of a perturbation [m or rad]")
    parser.add_argument("--newton-tolerance", type=float, default=1e-6, help="Exudyn's relative tolerance while identifying")
    parser.add_argument("--keep-static", action="store_true", help="keep the FEM's columns of its two static corrections")
    parser.add_argument("--fem-map", action="store_true", help="keep the FEM's map throughout (the pipeline's method)")
    args = parser.parse_args(argv)
    if args.identify_after <= NewtonPicard.settling_revolutions:
        parser.error("identify after the settling revolutions (at the rotor's own damping)")
    target, reference, settings, revolution_map, blade = single_blade(args.counter, args.reference)
    accelerator = NewtonPicard(blade, revolution_map)
    lead = accelerator.lead
    print("FEM's multipliers |mu| (cycles/rev):      ", describe(np.linalg.eigvals(revolution_map.monodromy)))
    controls = np.array(blade.initial_controls(target), dtype=float)
    monitor = PeriodicityMonitor(settings.harmonics)
    for revolution in range(1, args.revolutions + 1):
        nominal = revolution > accelerator.settling_revolutions
        if revolution == args.identify_after + 1 and not args.fem_map:
            start = time.perf_counter()
            identified = identify(blade, lead, revolution - 1, args.size, args.newton_tolerance, args.keep_static)
            mu, vectors = np.linalg.eig(identified)
            print(f"multibody's multipliers (identified in {time.perf_counter() - start:.1f} s):", describe(mu))
            slow = np.abs(mu) > 0.5
            lead._right, lead._left, lead._mu = vectors[:, slow], np.linalg.inv(vectors)[slow], mu[slow]
        controls, line = advance(blade, accelerator, revolution, nominal, controls, settings, target, monitor, reference)
        print(line, flush=True)


if __name__ == "__main__":
    main()
