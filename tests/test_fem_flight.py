"""The full FEM on the UH-60A flights: the march gets through every settling phase to the
periodic, trimmed answer (the damping changes at the phase boundaries once stalled its Newton
iteration on counter 8534, which the one-revolution CLI tests could not see)."""
from pathlib import Path

import pytest

from rotor_exudyn.flight import FlightSettings
from rotor_exudyn.run import run_flight

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"


@pytest.mark.parametrize("counter", ["c8534", "c9017"])
def test_the_full_fem_reaches_the_periodic_trimmed_answer(counter):
    run = run_flight(DATA / "blade.toml", DATA / counter / "case.toml", "fem", FlightSettings(progress=False))
    solution = run.solution
    assert solution.converged
    # Modified Newton with the extrapolated first guess: about 2 corrections a step over the whole
    # march (2.0 on both flights); 2.5 would mean the first guess or the iteration matrix went stale.
    assert solution.newton_iterations_per_step < 2.5
