"""Experiment: variants of the Newton-Picard periodic solution of the multibody blade, against a
reference march, revolution by revolution (docs/periodic_solution.md).

The pipeline's method (``rotor_exudyn.flight.newton_picard``, ``--periodic newton-picard``) with
what can be varied: the multipliers solved for (``--slow``), the settling revolutions, the modal
FEM's mode count, secant (Broyden) updates of the FEM's Jacobian from the blade's own revolutions,
writing only corrections above a size, the blade's generalized-alpha spectral radius and Newton
tolerance, a restart of the integrator with accelerations consistent with the corrected state,
per-mode secant multipliers, the trim started from the modal FEM's control angles, and the settling
damping ratio. Every
revolution is compared with a reference march at the same spectral radius (periodicity tolerance
1e-6, trimmed to 1e-3 deg), read from ``--reference`` or computed and written there (about 2.5
minutes).

    .venv/bin/python bench/newton_picard_experiment.py 8534 [--slow 0.5] [--revolutions 16] [--settle 3]
"""
from __future__ import annotations

import argparse
import pickle
import time
from pathlib import Path

import numpy as np

from bench_periodic import errors, reference_march
from rotor_exudyn.airloads.files import load_flight_case
from rotor_exudyn.fem.formulation import FemFormulation, FemInputs, FemSolverSettings
from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.flight.newton_picard import BladeCorrector, NewtonPicard
from rotor_exudyn.flight.periodicity import PeriodicityMonitor
from rotor_exudyn.flight.section_loads import damper_force, flight_airloads
from rotor_exudyn.flight.trim import TrimTarget, pitch_harmonics
from rotor_exudyn.inputs import load_case
from rotor_exudyn.multibody.formulation import MultibodySolverSettings
from rotor_exudyn.run import build_formulation

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
MARCH_SPECTRAL_RADIUS = MultibodySolverSettings().spectral_radius


class BroydenCorrector(BladeCorrector):
    """A blade corrector whose Jacobian (A - I) starts as the FEM's and takes a rank-one secant
    update from every revolution of the blade itself."""

    def __init__(self, *args):
        super().__init__(*args)
        self._jacobian = self.map.monodromy - np.eye(self.map.monodromy.shape[0])
        self._last = None   # (residual, correction written, control effect) of the last revolution
        self.last_correction = None

    def solve_slow(self, change):
        return np.linalg.solve(self._jacobian, -change)

    def to_fixed_point(self):
        residual, _ = super().to_fixed_point()
        if self._last is not None:
            last_residual, written, control_effect = self._last
            moved = last_residual + written            # start of this revolution minus start of the last
            seen = residual - last_residual - control_effect
            self._jacobian += np.outer(seen - self._jacobian @ moved, moved) / (moved @ moved)
        return residual, self.solve_slow(residual)

    def fixed_point_shift(self, control_angles_rad):
        self._control_effect = self.map.control @ control_angles_rad
        return super().fixed_point_shift(control_angles_rad)

    def correct(self, residual, to_fixed_point, shift):
        correction = super().correct(residual, to_fixed_point, shift)
        self._last = (residual, correction, self._control_effect)
        self.last_correction = correction
        return correction


class SecantCorrector(BladeCorrector):
    """A blade corrector that re-estimates each slow multiplier of the FEM's map from the blade's
    own revolutions (a secant in every eigen-coordinate): the change of the residual between two
    revolutions over the move of the start state, (mu_j - 1) = dy_j / dx_j, where the move is large
    enough (``significant`` of the largest)."""

    significant = 0.3

    def __init__(self, *args):
        super().__init__(*args)
        self._fem_mu = self._mu.copy()
        self._last = None
        self.last_correction = None

    def to_fixed_point(self):
        residual, _ = super().to_fixed_point()
        y = self._left @ residual
        if self._last is not None:
            last_y, moved, control_effect = self._last
            dy = y - last_y - control_effect
            ok = np.abs(moved) > self.significant * np.abs(moved).max()
            estimate = 1.0 + dy[ok] / moved[ok]
            # keep estimates inside the unit circle and near the FEM's (a leak is not a multiplier)
            keep = (np.abs(estimate) < 0.97) & (np.abs(estimate - self._fem_mu[ok]) < 0.4)
            mu = self._mu.copy()
            mu[np.flatnonzero(ok)[keep]] = estimate[keep]
            self._mu = mu
        return residual, self.solve_slow(residual)

    def fixed_point_shift(self, control_angles_rad):
        self._control_effect = self.map.control @ control_angles_rad
        return super().fixed_point_shift(control_angles_rad)

    def correct(self, residual, to_fixed_point, shift):
        correction = super().correct(residual, to_fixed_point, shift)
        y = self._left @ residual
        self._last = (y, y + self._left @ correction, self._left @ self._control_effect)
        self.last_correction = correction
        return correction


class ThresholdCorrector(BladeCorrector):
    """A blade corrector that writes only corrections larger than ``write_above``."""

    write_above = 0.0

    def write(self, correction):
        self.last_correction = correction if np.linalg.norm(correction) > self.write_above else 0.0 * correction
        if np.linalg.norm(correction) > self.write_above:
            super().write(correction)


def variant(broyden: bool, write_above: float, secant: bool = False):
    """A NewtonPicard class with the experiment's blade corrector."""
    corrector = (BroydenCorrector if broyden else SecantCorrector if secant
                 else type("Threshold", (ThresholdCorrector,), {"write_above": write_above}))
    return type("VariantNewtonPicard", (NewtonPicard,), {"corrector": corrector})


def reference_loads(counter: str, spectral_radius: float, path: Path | None):
    if path is not None and path.exists():
        return pickle.loads(path.read_bytes())
    loads = reference_march(DATA / f"c{counter}" / "case.toml", spectral_radius).loads[0]
    if path is not None:
        path.write_bytes(pickle.dumps(loads))
    return loads


def single_blade(counter: str, reference_path: Path | None):
    """(flight's trim target, reference loads, settings, the modal FEM's map, the multibody blade at
    the march's spectral radius) for one of the bundled flights."""
    rotor, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / f"c{counter}" / "case.toml")
    target = TrimTarget.from_controls(flight.spec.controls)
    reference = reference_loads(counter, MARCH_SPECTRAL_RADIUS, reference_path)
    settings = FlightSettings(progress=False)
    fem = FemFormulation(rotor, FemInputs(airloads=flight_airloads(flight), damper_force_N=damper_force(flight)),
                         flight.spec.damping, settings, FemSolverSettings(modes=10))
    blade = build_formulation("multibody", rotor, flight, settings, 1,
                              multibody_solver=MultibodySolverSettings(spectral_radius=MARCH_SPECTRAL_RADIUS))
    return target, reference, settings, fem.revolution_map(target), blade


def worst_group(loads, reference) -> str:
    """The signal group with the largest peak-to-peak difference (of its group's largest)."""
    groups = reference.signal_groups()
    ours, theirs = np.ptp(loads.monitored(), axis=1), np.ptp(reference.monitored(), axis=1)
    error = {g: max(abs(ours[i] - theirs[i]) for i in range(len(groups)) if groups[i] == g)
             / max(theirs[i] for i in range(len(groups)) if groups[i] == g) for g in set(groups)}
    return max(error, key=error.get)


def revolution_line(revolution: int, label: str, loads, monitor, goal, reference) -> tuple[str, np.ndarray]:
    """The revolution's report (change, trim error, error against the reference) and its root pitch harmonics."""
    change = monitor.update(loads)
    pitch = pitch_harmonics(loads.root_pitch_rad)
    pp, harmonics = errors(loads, reference)
    line = (f"revolution {revolution:2d} [{label}]: change {change:.2e}, "
            f"trim error {np.degrees(np.abs(goal - pitch)).max():.4f} deg, against the reference: peak to peak "
            f"{100 * pp:.3f} % ({worst_group(loads, reference)}), harmonics {harmonics:.1e}")
    return line, pitch


def advance(blade, accelerator, revolution: int, nominal: bool, controls, settings, target, monitor, reference):
    """One revolution of the experiment: settling (trimmed on the measured pitch) or nominal with
    the accelerator's correction; the next controls and the revolution's report."""
    goal = target.as_array()
    if nominal:
        accelerator.begin_revolution()
    loads = blade.advance_revolution(controls, None if nominal else settings.settling_damping_ratio)[0]
    line, pitch = revolution_line(revolution, "nominal" if nominal else "settle", loads, monitor, goal, reference)
    jacobian = blade.trim_jacobian(loads)
    if nominal:
        step = accelerator.finish_revolution(loads, target, jacobian)
        controls = controls + step.control_step
        written = getattr(accelerator.lead, "last_correction", step.correction)   # the variants record what they wrote
        line += f"; correction {np.linalg.norm(written):.2e}"
    elif revolution >= settings.ramp_revolutions:
        controls = controls + np.linalg.solve(jacobian, goal - pitch)
    return controls, line


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("counter", choices=("8534", "9017"))
    parser.add_argument("--slow", type=float, default=0.5, help="multipliers above this are solved for")
    parser.add_argument("--revolutions", type=int, default=16)
    parser.add_argument("--settle", type=int, default=3, help="revolutions of settling damping first")
    parser.add_argument("--modes", type=int, default=10, help="modes of the modal FEM (plus its 2 static corrections)")
    parser.add_argument("--broyden", action="store_true", help="secant updates of the FEM's Jacobian")
    parser.add_argument("--settling-ratio", type=float, default=FlightSettings.settling_damping_ratio,
                        help=f"the settling damping ratio [{FlightSettings.settling_damping_ratio}]")
    parser.add_argument("--fem-first-guess", action="store_true",
                        help="start the trim from the modal FEM's trimmed control angles")
    parser.add_argument("--secant", action="store_true", help="re-estimate each slow multiplier from the blade's revolutions")
    parser.add_argument("--write-above", type=float, default=0.0, help="write only corrections larger than this")
    parser.add_argument("--spectral-radius", type=float, default=MARCH_SPECTRAL_RADIUS,
                        help=f"generalized-alpha rho_infinity of the blade and of the reference [{MARCH_SPECTRAL_RADIUS}]")
    parser.add_argument("--newton-tolerance", type=float, default=MultibodySolverSettings.newton_relative_tolerance,
                        help="Exudyn's relative Newton tolerance of the blade (the reference keeps the default) "
                             f"[{MultibodySolverSettings.newton_relative_tolerance:g}]")
    parser.add_argument("--consistent-accelerations", action="store_true",
                        help="restart the integrator with consistent accelerations after every correction")
    parser.add_argument("--reference", type=Path, default=None, help="pickle of the reference loads (read or written)")
    args = parser.parse_args(argv)
    rotor, flight = load_case(DATA / "blade.toml"), load_flight_case(DATA / f"c{args.counter}" / "case.toml")
    target = TrimTarget.from_controls(flight.spec.controls)
    reference = reference_loads(args.counter, args.spectral_radius, args.reference)
    settings = FlightSettings(progress=False, settling_damping_ratio=args.settling_ratio)

    fem = FemFormulation(rotor, FemInputs(airloads=flight_airloads(flight), damper_force_N=damper_force(flight)),
                         flight.spec.damping, settings, FemSolverSettings(modes=args.modes))
    revolution_map = fem.revolution_map(target)
    blade = build_formulation("multibody", rotor, flight, settings, 1,
                              multibody_solver=MultibodySolverSettings(spectral_radius=args.spectral_radius,
                                                                       newton_relative_tolerance=args.newton_tolerance))
    accelerator = variant(args.broyden, args.write_above, args.secant)(blade, revolution_map, args.slow)
    pairs = [m for m in accelerator.multipliers if m.imag >= 0.0][:6]
    print(f"modal FEM's one-revolution map in {revolution_map.wall_s:.1f} s; multipliers |mu| (cycles/rev): "
          + ", ".join(f"{abs(m):.3f} ({np.angle(m) / (2 * np.pi):+.3f})" for m in pairs))

    controls = np.array(blade.initial_controls(target), dtype=float)
    if args.fem_first_guess:
        # The FEM's trimmed control angles (at the control spring's base) through the horn kinematics.
        fem_controls = fem.harmonic_balance(target).controls
        controls = np.array(blade.initial_controls(TrimTarget(*fem_controls)), dtype=float)
    monitor = PeriodicityMonitor(settings.harmonics)
    start = time.perf_counter()
    for revolution in range(1, args.revolutions + 1):
        nominal = revolution > args.settle
        controls, line = advance(blade, accelerator, revolution, nominal, controls, settings, target, monitor, reference)
        if nominal and args.consistent_accelerations:
            blade.restart_with_consistent_accelerations()
        print(line, flush=True)
    print(f"multibody: {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
