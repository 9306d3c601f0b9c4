"""In-house classical FEM of the rotor blade: second-order (moderate deflection) nonlinear beam,
full and modal. Never imports Exudyn.

Layers: shapes, jet -> energy -> element -> mesh/assembly/root -> model -> static, modes,
reduction, integrate -> loads, fanplot -> cli. The formulation is in docs/fem_formulation.md.

Typical use::

    from rotor_exudyn.inputs import load_case
    from rotor_exudyn.fem import build_model, steady_state, modes
    model = build_model(load_case("data/uh60a/blade.toml"))
    steady = steady_state(model, collective_rad=np.radians(14.5))
    result = modes(model, steady, n=10)
"""
from rotor_exudyn.fem.integrate import FullSystem, TimeHistory, integrate_hht
from rotor_exudyn.analysis.sectional_loads import SectionalLoads
from rotor_exudyn.fem.loads import concentrated_load, distributed_loads, pitch_link_load_N, sectional_loads
from rotor_exudyn.fem.model import FemModel, build_model, state_arrays
from rotor_exudyn.fem.modes import LinearSystem, Modes, linearise, modes
from rotor_exudyn.fem.reduction import ModalModel, modal_model
from rotor_exudyn.fem.static import SteadyState, SteadyStateError, steady_state

__all__ = [
    "FemModel", "build_model", "state_arrays", "SteadyState", "SteadyStateError", "steady_state",
    "LinearSystem", "Modes", "linearise", "modes", "ModalModel", "modal_model", "FullSystem", "TimeHistory",
    "integrate_hht", "SectionalLoads", "concentrated_load", "distributed_loads", "pitch_link_load_N",
    "sectional_loads",
]
