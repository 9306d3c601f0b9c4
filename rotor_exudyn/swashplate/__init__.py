"""Swashplate-servo model of the UH-60A: load and displacement transfer, static control-system
stiffness, 3-DOF dynamics under prescribed pitch-link loads, and the 7-DOF blade-swashplate model.

Modules: ``parameters`` (the data), ``kinematics`` (disk rows and load transfer), ``static``
(Fig. 19), ``dynamics`` (3-DOF plate, Fig. 20), ``identification`` (tilt inertia from the
paper's frequencies), ``seven_dof`` (Fig. 22), ``geometry`` (the pitch-link geometry shared
with the blade). The input files are read by :mod:`rotor_exudyn.inputs.swashplate`.

Source: the seed paper, section "Swashplate Dynamics", eqs. (3)-(27), Figs. 18-22, and section
"Seven-Degree-of-Freedom Blade-Swashplate Coupled Model". The equations are re-derived in
``docs/swashplate.md``, which also lists where they differ from the paper's print (eq. 24).

The swashplate is one rigid thin disk (rotating and stationary rings lumped, as in the paper)
with generalised coordinates q = (z, alpha_x, alpha_y) in the hub frame H (x aft, y starboard,
z up; docs/conventions.md):

* z       heave, + up [m]
* alpha_x longitudinal tilt, + nose up: a rotation about +y_H [rad]
* alpha_y lateral tilt, + roll left: a rotation about +x_H [rad]

A point of the disk at azimuth a (from x_H, counter-clockwise seen from above) and radius rho
then moves up by w = z - alpha_x rho cos a + alpha_y rho sin a = g(a, rho) . q, and by virtual
work a vertical force F at that point contributes F g(a, rho) to the generalised force. Every
transfer below follows from this one row vector g (``disk_rows``).

Glossary (SI): psi azimuth of blade 1 [rad]; phi pitch-link phase (link of a blade at psi sits
at psi + phi) [rad]; r, r_s pitch-link and servo radii [m]; h pitch-horn arm [m]; P_k pitch-link
load of blade k, + tension (pulls the horn down, the swashplate up) [N]; R_f, R_l, R_a servo
loads, + tension (pulls the swashplate down) [N]; y_f, y_l, y_a commanded servo extensions,
+ up [m]; theta_k root pitch of blade k, + nose up [rad]; Omega rotor speed [rad/s].
"""
from rotor_exudyn.analysis.harmonics import fourier_differentiation_matrix, periodic_interpolant
from rotor_exudyn.swashplate.parameters import BLADES, DEFAULT_PARAMETERS, SERVOS, SwashplateParameters, tischenko_mass_kg
from rotor_exudyn.swashplate.geometry import PitchLinkGeometry, pitch_link_geometry
from rotor_exudyn.swashplate.kinematics import (
    NetPitchLinkLoad, disk_rows, generalised_pitch_link_force, net_pitch_link_load, phase_shifted_blade_loads,
    pitch_link_azimuths, servo_deflections, servo_loads_from_reactions, servo_rows,
)
from rotor_exudyn.swashplate.static import (
    STATIC_CASES, StaticLoadCase, StaticResponse, collective_stiffness_share, root_compliance, servo_stiffness_matrix,
    static_response,
)
from rotor_exudyn.swashplate.dynamics import (
    RotationTerms, ServoLoadSolution, SwashplateDynamics, build_dynamics, gyroscopic_matrix, natural_frequencies_per_rev,
    pitch_link_support_stiffness, servo_loads_from_motion, solve_servo_loads,
)
from rotor_exudyn.swashplate.identification import PAPER_FREQUENCIES_PER_REV, GyrationFit, identify_gyration_ratio
from rotor_exudyn.swashplate.seven_dof import (
    CoupledModel, CoupledSolution, RootMoment, TrimResult, build_coupled_model, servo_pitch_jacobian,
    solve_coupled_periodic, trim_servo_extensions,
)

__all__ = [
    "BLADES",
    "build_coupled_model",
    "build_dynamics",
    "collective_stiffness_share",
    "CoupledModel",
    "CoupledSolution",
    "DEFAULT_PARAMETERS",
    "disk_rows",
    "fourier_differentiation_matrix",
    "generalised_pitch_link_force",
    "GyrationFit",
    "gyroscopic_matrix",
    "identify_gyration_ratio",
    "load_parameters",
    "load_pitch_link_loads",
    "natural_frequencies_per_rev",
    "net_pitch_link_load",
    "NetPitchLinkLoad",
    "PAPER_FREQUENCIES_PER_REV",
    "periodic_interpolant",
    "phase_shifted_blade_loads",
    "pitch_link_azimuths",
    "pitch_link_geometry",
    "pitch_link_support_stiffness",
    "PitchLinkGeometry",
    "PitchLinkLoadTable",
    "root_compliance",
    "RootMoment",
    "RotationTerms",
    "servo_deflections",
    "servo_loads_from_motion",
    "servo_loads_from_reactions",
    "servo_pitch_jacobian",
    "servo_rows",
    "servo_stiffness_matrix",
    "ServoLoadSolution",
    "SERVOS",
    "solve_coupled_periodic",
    "solve_servo_loads",
    "STATIC_CASES",
    "static_response",
    "StaticLoadCase",
    "StaticResponse",
    "SwashplateDynamics",
    "SwashplateParameters",
    "tischenko_mass_kg",
    "trim_servo_extensions",
    "TrimResult",
]

_READERS = ("PitchLinkLoadTable", "load_parameters", "load_pitch_link_loads")


def __getattr__(name: str):
    # The input readers live in rotor_exudyn.inputs.swashplate, which imports this package's
    # modules: they are fetched on first use, not at import, so either side may be imported first.
    if name in _READERS:
        from rotor_exudyn.inputs import swashplate as readers
        return getattr(readers, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
