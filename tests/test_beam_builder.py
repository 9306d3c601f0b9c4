"""The Exudyn beam builder against linear beam theory, equilibrium and frame checks."""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import exudyn as exu
import exudyn.itemInterface as eii

from rotor_exudyn.inputs import Section, load_case
from rotor_exudyn.multibody.beam import (
    add_beam,
    clamp_node_to_ground,
    exudyn_section,
    read_node_frames,
    read_sectional_loads,
    straight_beam_geometry,
    uniform_beam_geometry,
)
from rotor_exudyn.multibody.static import absolute_tolerance_for, solve_static

DATA = Path(__file__).parent / "data"
L = 2.0
SECTION = Section(
    r_m=0.0, mass_kg_per_m=5.0, EI_flap_Nm2=1.0e4, EI_lag_Nm2=2.0e5, GJ_Nm2=5.0e3, EA_N=1.0e8,
    twist_rad=0.0, cg_offset_m=0.0, tc_offset_m=0.0, I_flap_kgm=1e-4, I_lag_kgm=1e-2, I_polar_kgm=1.01e-2,
)
SHEAR = (3.0e7, 3.0e7)


def _solve_cantilever(section, elements, force=(0, 0, 0), torque=(0, 0, 0)):
    mbs = exu.SystemContainer().AddSystem()
    beam = add_beam(mbs, uniform_beam_geometry(L, section, elements, SHEAR))
    clamp_node_to_ground(mbs, beam.nodes[0])
    tip = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=beam.nodes[-1]))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=tip, loadVector=list(force)))
    mbs.AddLoad(eii.LoadTorqueVector(markerNumber=tip, loadVector=list(torque)))
    mbs.Assemble()
    solve_static(mbs, load_steps=1, absolute_tolerance=absolute_tolerance_for(section.EA_N))
    return mbs, beam


@pytest.mark.parametrize("direction, stiffness", [(2, "EI_flap_Nm2"), (1, "EI_lag_Nm2")])
def test_small_tip_force_matches_timoshenko_cantilever(direction, stiffness):
    # Linear theory: delta = P L^3 / (3 EI) + P L / (k G A). Load small enough (delta/L ~ 1e-5)
    # that geometric nonlinearity is O(1e-10); 20 elements: discretisation error ~ 0.06 %.
    ei = getattr(SECTION, stiffness)
    force = 3 * ei / L**2 * 1e-5
    load = [0.0, 0.0, 0.0]
    load[direction] = force
    mbs, beam = _solve_cantilever(SECTION, 20, force=load)
    tip = read_node_frames(mbs, beam).positions_m[-1]
    expected = force * L**3 / (3 * ei) + force * L / SHEAR[0]
    assert tip[direction] == pytest.approx(expected, rel=1e-3)


def test_tip_torque_and_axial_force_match_linear_theory():
    torque, axial = 1.0, 1.0e3
    mbs, beam = _solve_cantilever(SECTION, 10, force=(axial, 0, 0), torque=(torque, 0, 0))
    frames = read_node_frames(mbs, beam)
    twist = np.arctan2(frames.rotations[-1][2, 1], frames.rotations[-1][1, 1])
    assert twist == pytest.approx(torque * L / SECTION.GJ_Nm2, rel=1e-6)
    assert frames.positions_m[-1][0] - L == pytest.approx(axial * L / SECTION.EA_N, rel=1e-6)


def test_sectional_loads_follow_the_sign_conventions():
    # Tip force up (+z) and towards the leading edge (+y), torque nose up (+x): by statics the
    # flap and chord moments at arc length s are P (L - s) (positive: tip-up / towards-LE
    # curvature), the torsion moment is T. Loads are small so the deformed frame ~ reference.
    p_flap, p_lag, t = 1.0e-2, 2.0e-1, 1.0e-2
    mbs, beam = _solve_cantilever(SECTION, 8, force=(0, p_lag, p_flap), torque=(t, 0, 0))
    loads = read_sectional_loads(mbs, beam)
    assert np.allclose(loads.flap_moment_Nm, p_flap * (L - loads.radius_m), rtol=1e-4)
    assert np.allclose(loads.chord_moment_Nm, p_lag * (L - loads.radius_m), rtol=1e-4)
    assert np.allclose(loads.torsion_Nm, t, rtol=1e-4)
    assert np.allclose(loads.shear_flap_N, p_flap, rtol=1e-4)
    assert np.allclose(loads.shear_lag_N, p_lag, rtol=1e-4)
    assert np.allclose(loads.axial_N, 0.0, atol=1e-6)


@pytest.mark.parametrize("pitch_deg", [0.0, 30.0, 60.0, 90.0])
def test_pitched_beam_deflects_along_its_principal_axes(pitch_deg):
    # A vertical tip load on a beam pitched by theta splits into P cos(theta) along the section's
    # flap axis and P sin(theta) along its chord axis; each bends with its own stiffness.
    theta = np.radians(pitch_deg)
    force = 1e-3
    mbs, beam = _solve_cantilever(replace(SECTION, twist_rad=theta), 20, force=(0, 0, force))
    frames = read_node_frames(mbs, beam)
    tip = frames.positions_m[-1]
    root = beam.geometry.node_rotations[0]
    flap_expected = force * np.cos(theta) * (L**3 / (3 * SECTION.EI_flap_Nm2) + L / SHEAR[0])
    lag_expected = force * np.sin(theta) * (L**3 / (3 * SECTION.EI_lag_Nm2) + L / SHEAR[0])
    assert tip @ root[:, 2] == pytest.approx(flap_expected, rel=1e-3, abs=1e-12)
    assert tip @ root[:, 1] == pytest.approx(lag_expected, rel=1e-3, abs=1e-12)
    for rotation in frames.rotations:
        assert np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-12)


def test_pretwist_is_stress_free():
    # A beam whose nodes carry a linear built-in twist stays in its reference pose without load.
    case = load_case(DATA / "uniform_beam.toml")
    sections = case.blade.sections
    twist = np.radians([10.0, -8.0])
    twisted = replace(sections, twist_rad=twist)
    geometry = straight_beam_geometry(twisted, 12)
    mbs = exu.SystemContainer().AddSystem()
    beam = add_beam(mbs, geometry)
    clamp_node_to_ground(mbs, beam.nodes[0])
    mbs.Assemble()
    solve_static(mbs, load_steps=1, absolute_tolerance=absolute_tolerance_for(sections.EA_N.max()))
    frames = read_node_frames(mbs, beam)
    loads = read_sectional_loads(mbs, beam)
    assert np.allclose(frames.positions_m, geometry.node_positions_m, atol=1e-12)
    assert np.allclose(frames.rotations, geometry.node_rotations, atol=1e-12)
    assert np.allclose(loads.torsion_Nm, 0.0, atol=1e-6)
    assert np.allclose(loads.flap_moment_Nm, 0.0, atol=1e-6)


def test_straight_geometry_from_case_file():
    case = load_case(DATA / "uniform_beam.toml")
    geometry = straight_beam_geometry(case.blade.sections, case.blade.elements, origin_m=(0.5, 0.0, 0.0))
    assert geometry.element_count == case.blade.elements
    assert geometry.node_positions_m[0] == pytest.approx([0.5, 0.0, 0.0])
    assert geometry.element_lengths_m.sum() == pytest.approx(case.blade.sections.length_m, rel=1e-14)
    total_mass = sum(s.mass_kg_per_m * l for s, l in zip(geometry.element_sections, geometry.element_lengths_m))
    assert total_mass == pytest.approx(case.blade.sections.total_mass_kg(), rel=1e-12)


def test_offsets_are_refused_not_dropped():
    with pytest.raises(ValueError, match="c.g. offset"):
        exudyn_section(replace(SECTION, cg_offset_m=0.01), SHEAR)


def test_cg_offset_as_offset_rigid_bodies_on_beam_nodes():
    # The planned representation of chordwise c.g. offsets for the blade (docs/exudyn_beam_element.md):
    # the section mass sits in rigid bodies that share the beam nodes, with their centre of mass
    # a distance e ahead of the elastic axis. Under gravity the torsion moment in each element is
    # then -g e times the mass outboard of it (nose down for a c.g. ahead of the axis).
    n, mass_per_length, e, g = 10, 5.0, 0.05, 9.81
    mbs = exu.SystemContainer().AddSystem()
    beam = add_beam(mbs, uniform_beam_geometry(L, replace(SECTION, mass_kg_per_m=1e-9), n, SHEAR))
    clamp_node_to_ground(mbs, beam.nodes[0])
    lumped = np.full(n + 1, mass_per_length * L / n)
    lumped[[0, -1]] *= 0.5
    for node, m in zip(beam.nodes, lumped):
        body = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=node, mass=m, inertia=[1e-6] * 3 + [0.0] * 3, centerOfMass=[0.0, e, 0.0]))
        marker = mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=body))
        mbs.AddLoad(eii.LoadMassProportional(markerNumber=marker, loadVector=[0.0, 0.0, -g]))
    mbs.Assemble()
    solve_static(mbs, load_steps=1, absolute_tolerance=absolute_tolerance_for(SECTION.EA_N))
    loads = read_sectional_loads(mbs, beam)
    outboard_mass = np.array([lumped[k + 1:].sum() for k in range(n)])
    assert np.allclose(loads.torsion_Nm, -g * e * outboard_mass, rtol=2e-3)
