"""Experiment: Newton-Picard on the multibody blade with the modal FEM's one-revolution map.

Not part of the pipeline (docs/periodic_solution.md, "Newton-Picard with the modal FEM's
monodromy"). It reaches into private state of both formulations (the FEM's HHT stepper, Exudyn's
solver and coordinates), which is why it lives here and not in the package.

1. The modal FEM is marched to its trimmed periodic state; central differences of its
   one-revolution map from there give the monodromy A (24 x 24: 12 modal coordinates and their
   rates), the end state's sensitivity to the controls B, and the root-pitch harmonics'
   sensitivities to the start state G and to the controls G_c.
2. The multibody blade starts with ``--settle`` revolutions of settling damping (trimmed on the
   measured root pitch), then runs at its own damping. After each revolution its change of state
   is read at the 21 beam nodes, turned into FEM degrees of freedom (same nodes) and projected on
   the FEM's modes (eta = Phi^T M x). In the subspace of A's eigenvalues above ``--slow``, the
   fixed point follows from (I - A)^-1 times the change; the trim steps on the root pitch
   predicted for that fixed point, and the fixed point moves by (I - A)^-1 B of the control step.
   The difference between the predicted fixed point and the current state is written into
   Exudyn's node coordinates and velocities (current and start-of-step configurations).
3. Every revolution is compared with a reference march (periodicity tolerance 1e-6, trimmed to
   1e-3 deg), read from ``--reference`` or computed and written there (about 2.5 minutes).

    .venv/bin/python bench/newton_picard_experiment.py 8534 [--slow 0.5] [--revolutions 12] [--settle 3]
"""
from __future__ import annotations

import argparse
import pickle
import time
from pathlib import Path

import numpy as np
import exudyn as exu
from exudyn.rigidBodyUtilities import (AngularVelocity2EulerParameters_t, EulerParameters2RotationMatrix,
                                       RotationMatrix2EulerParameters)
from scipy.spatial.transform import Rotation

from bench_periodic import errors
from rotor_exudyn.airloads.files import load_flight_case
from rotor_exudyn.fem.model import build_model
from rotor_exudyn.fem.modes import linearise
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.flight.periodicity import PeriodicityMonitor
from rotor_exudyn.flight.pipeline import solve_flight
from rotor_exudyn.flight.trim import TrimTarget, pitch_harmonics
from rotor_exudyn.inputs import load_case
from rotor_exudyn.fem.formulation import FemFormulation, FemInputs, FemSolverSettings
from rotor_exudyn.flight.section_loads import damper_force, flight_airloads
from rotor_exudyn.run import build_formulation

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
OUTPUT = exu.OutputVariableType
CONFIGURATION = exu.ConfigurationType


def fem_one_revolution_map(fem, controls):
    """(A, B, G, G_c, basis, mass) of the modal FEM about its current (periodic) stepper state."""
    stepper = fem._stepper
    t, y0, v0 = stepper.t, stepper.y.copy(), stepper.v.copy()

    def run(y, v, c):
        stepper.t, stepper.y, stepper.v = t, y.copy(), v.copy()
        stepper.imbalance = stepper.system.force(stepper.y, stepper.v) - stepper.load_fn(t, stepper.y)
        stepper.a = np.linalg.solve(stepper.mass, -stepper.imbalance)
        stepper._trend = []
        loads = fem.advance_revolution(c, None)[0]
        return np.concatenate([stepper.y, stepper.v]), pitch_harmonics(loads.root_pitch_rad)

    n = y0.size
    state0 = np.concatenate([y0, v0])
    steps = np.maximum(np.abs(state0), 1e-3 * np.array([np.abs(y0).max()] * n + [np.abs(v0).max()] * n)) * 1e-3
    A, G = np.zeros((2 * n, 2 * n)), np.zeros((3, 2 * n))
    for j in range(2 * n):
        plus, minus = state0.copy(), state0.copy()
        plus[j] += steps[j]
        minus[j] -= steps[j]
        (sp, pp), (sm, pm) = run(plus[:n], plus[n:], controls), run(minus[:n], minus[n:], controls)
        A[:, j], G[:, j] = (sp - sm) / (2 * steps[j]), (pp - pm) / (2 * steps[j])
    B, G_c = np.zeros((2 * n, 3)), np.zeros((3, 3))
    for j in range(3):
        dc = np.zeros(3)
        dc[j] = 1e-4
        (sp, pp), (sm, pm) = run(y0, v0, controls + dc), run(y0, v0, controls - dc)
        B[:, j], G_c[:, j] = (sp - sm) / 2e-4, (pp - pm) / 2e-4
    return A, B, G, G_c, fem._modal.basis, linearise(fem.model, fem.steady).mass


def node_states(formulation):
    """Blade 1's node positions, rotations, velocities and angular velocities in the hub frame."""
    mbs, hub_node = formulation.model.mbs, formulation.model.hub_node
    hub = np.asarray(mbs.GetNodeOutput(hub_node, OUTPUT.RotationMatrix)).reshape(3, 3)
    nodes = formulation.model.blades[0].beam.nodes
    position = np.array([mbs.GetNodeOutput(n, OUTPUT.Position) for n in nodes]) @ hub
    rotation = np.array([hub.T @ np.asarray(mbs.GetNodeOutput(n, OUTPUT.RotationMatrix)).reshape(3, 3) for n in nodes])
    velocity = np.array([mbs.GetNodeOutput(n, OUTPUT.Velocity) for n in nodes]) @ hub
    angular = np.array([mbs.GetNodeOutput(n, OUTPUT.AngularVelocity) for n in nodes]) @ hub
    return position, rotation, velocity, angular


def fem_dofs(dof_count, translation, rotation_vector):
    """FEM node DOFs (u, v, v', w, w', phi) from node translations and hub-frame rotation vectors;
    the element-internal DOFs interpolated."""
    n = translation.shape[0]
    x = np.zeros(dof_count)
    x[0:6 * n:6], x[1:6 * n:6], x[3:6 * n:6] = translation.T
    x[2:6 * n:6], x[4:6 * n:6], x[5:6 * n:6] = rotation_vector[:, 2], -rotation_vector[:, 1], rotation_vector[:, 0]
    u, phi = translation[:, 0], rotation_vector[:, 0]
    internal = 6 * n + 3 * np.arange(n - 1)
    x[internal] = 0.5 * (phi[:-1] + phi[1:])
    x[internal + 1] = u[:-1] + (u[1:] - u[:-1]) / 3.0
    x[internal + 2] = u[:-1] + 2.0 * (u[1:] - u[:-1]) / 3.0
    return x


def node_changes(x):
    """Inverse of ``fem_dofs`` at the nodes: (translations, hub-frame rotation vectors)."""
    n = (x.size + 3) // 9
    translation = np.column_stack([x[0:6 * n:6], x[1:6 * n:6], x[3:6 * n:6]])
    rotation = np.column_stack([x[5:6 * n:6], -x[4:6 * n:6], x[2:6 * n:6]])
    return translation, rotation


def state_change(dof_count, new, old, omega):
    """FEM DOFs (x, x_dot) of the change between two node states at the same azimuth.

    The FEM's phi turns the section about its own (deformed) axis e_1, its slopes turn the axis:
    a node's small rotation is dtheta = dphi e_1 + (0, -dw', dv') in the hub frame, and so back.
    """
    dp = new[0] - old[0]
    axes = old[1][:, :, 0]
    turn = Rotation.from_matrix(np.einsum("nij,nkj->nik", new[1], old[1])).as_rotvec()
    relative = (new[2] - old[2]) - np.cross([0.0, 0.0, omega], dp)
    return fem_dofs(dof_count, dp, fem_rotations(turn, axes)), fem_dofs(dof_count, relative, fem_rotations(new[3] - old[3], axes))


def fem_rotations(turn, axes):
    """(dphi, -dw', dv') of small hub-frame rotations ``turn`` of sections with axes ``axes`` (inverse of ``hub_rotations``)."""
    phi = turn[:, 0] / axes[:, 0]
    return np.column_stack([phi, turn[:, 1] - phi * axes[:, 1], turn[:, 2] - phi * axes[:, 2]])


def hub_rotations(rotations, axes):
    """Small hub-frame rotation vectors from (dphi, -dw', dv') of sections with axes ``axes``."""
    return rotations[:, :1] * axes + np.column_stack([np.zeros(len(axes)), rotations[:, 1], rotations[:, 2]])


def write_change(formulation, dx, dx_dot, configurations=(CONFIGURATION.Current, CONFIGURATION.StartOfStep)):
    """Add FEM-DOF changes to blade 1's Exudyn node coordinates and velocities.

    Only the FEM's rotations are taken: each node turns by its rotation change, and the node
    positions follow by turning every element's chord by the mean of its end nodes' changes,
    from the root outwards, so that no element is stretched. Moving the nodes by the FEM's
    displacements instead stretches the swept tip elements (the FEM's tip is straight) and the
    axial stiffness rings in the chord moment afterwards.
    """
    mbs = formulation.model.mbs
    data = mbs.systemData
    q = np.array(data.GetODE2Coordinates(configurations[0]))
    q_t = np.array(data.GetODE2Coordinates_t(configurations[0]))
    hub = np.asarray(mbs.GetNodeOutput(formulation.model.hub_node, OUTPUT.RotationMatrix)).reshape(3, 3)
    spin = hub @ np.array([0.0, 0.0, formulation.model.case.rotor.omega_rad_s])
    nodes = formulation.model.blades[0].beam.nodes
    axes = np.array([hub.T @ np.asarray(mbs.GetNodeOutput(n, OUTPUT.RotationMatrix)).reshape(3, 3)[:, 0] for n in nodes])
    theta = hub_rotations(node_changes(dx)[1], axes) @ hub.T            # global components
    omega_change = hub_rotations(node_changes(dx_dot)[1], axes) @ hub.T
    positions = np.array([mbs.GetNodeOutput(n, OUTPUT.Position) for n in nodes])
    moved, moving = np.zeros_like(positions), np.zeros_like(positions)
    for i in range(len(nodes) - 1):
        chord = positions[i + 1] - positions[i]
        mean_turn, mean_rate = 0.5 * (theta[i] + theta[i + 1]), 0.5 * (omega_change[i] + omega_change[i + 1])
        moved[i + 1] = moved[i] + Rotation.from_rotvec(mean_turn).as_matrix() @ chord - chord
        moving[i + 1] = moving[i] + np.cross(mean_rate, chord)
    for i, node in enumerate(nodes):
        k = mbs.GetNodeODE2Index(node)
        reference = np.asarray(mbs.GetNodeParameter(node, "referenceCoordinates"))
        ep_old = reference[3:] + q[k + 3:k + 7]
        rotated = Rotation.from_rotvec(theta[i]).as_matrix() @ EulerParameters2RotationMatrix(ep_old)
        ep_new = np.asarray(RotationMatrix2EulerParameters(rotated))
        ep_new = ep_new if ep_new @ ep_old >= 0.0 else -ep_new
        angular = np.asarray(mbs.GetNodeOutput(node, OUTPUT.AngularVelocity)) + omega_change[i]
        q[k:k + 3] += moved[i]
        q[k + 3:k + 7] = ep_new - reference[3:]
        q_t[k:k + 3] += moving[i] + np.cross(spin, moved[i])
        q_t[k + 3:k + 7] = AngularVelocity2EulerParameters_t(angular, ep_new)
    for configuration in configurations:
        data.SetODE2Coordinates(list(q), configuration)
        data.SetODE2Coordinates_t(list(q_t), configuration)


def worst_group(loads, reference) -> str:
    """The signal group with the largest peak-to-peak difference (of its group's largest)."""
    groups = reference.signal_groups()
    ours, theirs = np.ptp(loads.monitored(), axis=1), np.ptp(reference.monitored(), axis=1)
    error = {g: max(abs(ours[i] - theirs[i]) for i in range(len(groups)) if groups[i] == g)
             / max(theirs[i] for i in range(len(groups)) if groups[i] == g) for g in set(groups)}
    return max(error, key=error.get)


def reference_loads(counter, rotor, flight, target, path: Path | None):
    if path is not None and path.exists():
        return pickle.loads(path.read_bytes())
    # Trimmed far inside the default 0.05 deg: a 0.03 deg collective error moves the harmonics by 2.5e-3.
    settings = FlightSettings(progress=False, periodic_tolerance=1e-6, max_revolutions=200, trim_tolerance_rad=np.radians(1e-3))
    loads = solve_flight(build_formulation("multibody", rotor, flight, settings, 1), target, settings).loads[0]
    if path is not None:
        path.write_bytes(pickle.dumps(loads))
    return loads


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("counter", choices=("8534", "9017"))
    parser.add_argument("--slow", type=float, default=0.5, help="multipliers above this are Newton-corrected")
    parser.add_argument("--revolutions", type=int, default=12)
    parser.add_argument("--settle", type=int, default=3, help="revolutions of settling damping first")
    parser.add_argument("--modes", type=int, default=10, help="modes of the modal FEM (plus its 2 static corrections)")
    parser.add_argument("--broyden", action="store_true", help="secant updates of the FEM's Jacobian from the blade's own revolutions")
    parser.add_argument("--write-above", type=float, default=0.0, help="write only corrections larger than this")
    parser.add_argument("--spectral-radius", type=float, default=None, help="generalized-alpha rho_infinity of the blade")
    parser.add_argument("--save", type=Path, default=None, help="pickle the last revolution's loads here")
    parser.add_argument("--reference", type=Path, default=None, help="pickle of the reference loads (read or written)")
    args = parser.parse_args(argv)
    rotor, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / f"c{args.counter}" / "case.toml")
    target = TrimTarget.from_controls(flight.spec.controls)
    reference = reference_loads(args.counter, rotor, flight, target, args.reference)
    settings = FlightSettings(progress=False)

    start = time.perf_counter()
    fem = FemFormulation(rotor, FemInputs(airloads=flight_airloads(flight), damper_force_N=damper_force(flight)),
                         flight.spec.damping, settings, FemSolverSettings(modes=args.modes))
    fem_solution = solve_flight(fem, target, settings)
    A, B, G, G_c, basis, mass = fem_one_revolution_map(fem, fem_solution.trim.controls)
    multipliers, right = np.linalg.eig(A)
    slow = np.abs(multipliers) > args.slow
    V, W, mu = right[:, slow], np.linalg.inv(right)[slow], multipliers[slow]
    print(f"modal FEM: {fem_solution.revolutions} revolutions and its one-revolution map in {time.perf_counter() - start:.1f} s; "
          f"multipliers |mu| (cycles/rev): " + ", ".join(f"{abs(m):.3f} ({np.angle(m) / (2 * np.pi):+.3f})"
                                                        for m in sorted(multipliers, key=abs, reverse=True)[:12:2]))

    blade = build_formulation("multibody", rotor, flight, settings, 1)
    if args.spectral_radius is not None:
        blade._simulation.timeIntegration.generalizedAlpha.spectralRadius = args.spectral_radius
    dof_count = build_model(rotor).dof_count
    project = basis.T @ mass
    n, omega = basis.shape[1], blade.model.case.rotor.omega_rad_s
    goal = target.as_array()
    controls = np.array(blade.initial_controls(target), dtype=float)
    monitor = PeriodicityMonitor(settings.harmonics)
    jacobian_G, previous, applied = A - np.eye(2 * n), None, None
    start = time.perf_counter()
    for revolution in range(1, args.revolutions + 1):
        nominal = revolution > args.settle
        before = node_states(blade)
        loads = blade.advance_revolution(controls, None if nominal else settings.settling_damping_ratio)[0]
        change = monitor.update(loads)
        pitch = pitch_harmonics(loads.root_pitch_rad)
        pp, harmonics = errors(loads, reference)
        jacobian = blade.trim_jacobian(loads)
        line = (f"revolution {revolution:2d} [{'nominal' if nominal else 'settle'}]: change {change:.2e}, "
                f"trim error {np.degrees(np.abs(goal - pitch)).max():.3f} deg, against the reference: peak to peak "
                f"{100 * pp:.3f} % ({worst_group(loads, reference)}), harmonics {harmonics:.1e}")
        if not nominal:
            if revolution > settings.ramp_revolutions:
                controls = controls + np.linalg.solve(jacobian, goal - pitch)
            print(line, flush=True)
            continue
        x, x_dot = state_change(dof_count, node_states(blade), before, omega)
        residual = np.concatenate([project @ x, project @ x_dot])
        if args.broyden:
            if previous is not None:
                last_residual, last_step, last_jacobian = previous
                moved = last_residual + applied                     # start of this revolution - start of the last
                seen = residual - last_residual - B @ np.linalg.solve(G_c, last_jacobian @ last_step)
                jacobian_G += np.outer(seen - jacobian_G @ moved, moved) / (moved @ moved)
            to_fixed_point = np.linalg.solve(jacobian_G, -residual)
        else:
            to_fixed_point = (V @ ((W @ residual) / (1.0 - mu))).real
        step = np.linalg.solve(jacobian, goal - (pitch + G @ to_fixed_point))
        control_effect = B @ np.linalg.solve(G_c, jacobian @ step)
        if args.broyden:
            shift = np.linalg.solve(jacobian_G, -control_effect)
        else:
            shift = (V @ ((W @ control_effect) / (1.0 - mu))).real
        correction = (V @ (W @ (to_fixed_point - residual + shift))).real
        if np.linalg.norm(correction) > args.write_above:
            write_change(blade, basis @ correction[:n], basis @ correction[n:])
        else:
            correction = np.zeros_like(correction)
        previous, applied = (residual, step, jacobian), correction
        controls = controls + step
        print(line + f"; correction {np.linalg.norm(correction):.2e}", flush=True)
    print(f"multibody: {time.perf_counter() - start:.1f} s")
    if args.save is not None:
        args.save.write_bytes(pickle.dumps(loads))


if __name__ == "__main__":
    main()
