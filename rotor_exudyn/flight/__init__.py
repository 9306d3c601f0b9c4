"""The flight pipeline, shared by every structural formulation.

Modules
-------
section_loads
    The flight case's airloads as section loads about the elastic axis, and the damper force.
trim
    Trim of the controls to the measured root pitch.
periodicity
    The periodicity test and its remaining-error estimate.
stations
    The output stations.
damping
    The flap and lag damping distributed along the span, described once for every formulation.
solution
    ``FlightSettings``, ``FlightSolution``, ``FlightSolutionError``.
pipeline
    The ``Formulation`` protocol and ``solve_flight``, the march to the trimmed periodic state.
"""
from rotor_exudyn.flight.pipeline import FlightInputsInfo, Formulation, solve_flight
from rotor_exudyn.flight.section_loads import ConstantAirloads, FlightAirloads, SectionAirloads, damper_force, flight_airloads
from rotor_exudyn.flight.solution import (
    FlightInterrupted, FlightSettings, FlightSolution, FlightSolutionError, FormulationFailure, TrimResult,
)
from rotor_exudyn.flight.stations import DEFAULT_STATIONS_R_OVER_R
from rotor_exudyn.flight.trim import TrimTarget

__all__ = [
    "FlightInputsInfo", "Formulation", "solve_flight",
    "ConstantAirloads", "FlightAirloads", "SectionAirloads", "damper_force", "flight_airloads",
    "FlightInterrupted", "FlightSettings", "FlightSolution", "FlightSolutionError", "FormulationFailure", "TrimResult",
    "DEFAULT_STATIONS_R_OVER_R", "TrimTarget",
]
