"""Strain and kinetic energy densities of the moderate-deflection rotating beam.

Both are written once, as formulas of the local field values at a Gauss point, and evaluated on
:class:`rotor_exudyn.fem.jet.Jet` objects so that the element forces and matrices are their exact
derivatives. The derivation, the ordering scheme and the list of kept terms are in
``docs/fem_formulation.md``; symbols:

    u, v, w      axial, lag (+ leading edge), flap (+ up) displacement of the elastic axis [m]
    phi          pitch rotation of the section beyond the built-in twist (control + elastic) [rad]
    theta_1      = theta_tw(x) + phi, the section angle
    ' and .      d/dx along the undeformed blade axis and d/dt in the rotating frame

Strain energy per unit length (Hodges-Dowell moderate deflection, isotropic section):

    eps_0   = u' + (u'^2 + v'^2 + w'^2) / 2                axial (Green) strain of the elastic axis
    k_chord = v'' cos(theta_1) + w'' sin(theta_1)          curvature towards the leading edge
    k_flap  = w'' cos(theta_1) - v'' sin(theta_1)          tip-up curvature
    k_tors  = phi' + v'' w'                                 elastic torsion rate
    U' = 1/2 [EA (eps_0 - e_A k_chord)^2 + EI_lag k_chord^2 + EI_flap k_flap^2 + GJ k_tors^2]

with e_A the tension-centre offset (+ towards the leading edge) and EI_lag about the tension centre.
The u'^2/2 term, beyond the usual Hodges-Dowell ordering, makes a rigid rotation of the centrifugally
stretched blade strain-free; without it the rigid lag mode gains a spurious stiffness of relative
order T/EA (about 1e-3 on the UH-60A, i.e. 0.5 % on the first lag frequency).

Kinetic energy per unit length, blade frame B (origin at the rotor centre, x along the preconed
blade axis), rotor speed Omega about z_R, i.e. Omega_B = Omega (sin beta_p, 0, cos beta_p):

    p   = (x + u, v, w) + eta_cg e_y'          c.g. of the section, eta_cg incl. the sweep offset
    V   = dp/dt + Omega_B x p                  absolute velocity of the c.g.
    T'  = m/2 |V|^2 + 1/2 sum_i J_i (Omega_S,i + omega_i)^2

where e_x', e_y', e_z' are the columns of R_z(v') R_-y(w') R_x(theta_1) to second order, Omega_S the
rotor speed in section components, omega = (phi. + v.' w', -w.' cos + v.' sin, w.' sin + v.' cos)
the angular velocity of the section relative to the rotating frame, and J = (I_polar about the
c.g., I_flap, I_lag) the section mass moments of inertia about its c.g.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotor_exudyn.fem.jet import Jet, cos, sin


@dataclass(frozen=True)
class PointProperties:
    """Sectional data at the P = n x g Gauss points, flattened element by element (all (P,), SI)."""

    x_m: np.ndarray            # position along the blade axis from the rotor centre [m]
    weight_m: np.ndarray       # quadrature weight x element length [m]
    twist_rad: np.ndarray      # built-in twist [rad]
    mass_kg_per_m: np.ndarray  # [kg/m]
    cg_offset_m: np.ndarray    # c.g. ahead of the elastic axis, sweep included [m]
    EA_N: np.ndarray
    EI_flap_Nm2: np.ndarray
    EI_lag_Nm2: np.ndarray
    GJ_Nm2: np.ndarray
    tc_offset_m: np.ndarray    # tension centre ahead of the elastic axis [m]
    J_polar_kgm: np.ndarray    # about the c.g. [kg m]
    J_flap_kgm: np.ndarray     # about the chordwise axis through the c.g. [kg m]
    J_lag_kgm: np.ndarray      # about the normal axis through the c.g. [kg m]


@dataclass(frozen=True)
class SectionKinematics:
    """Section frame and c.g. position/velocity as jets (components in the blade frame B)."""

    e_x: tuple
    e_y: tuple
    e_z: tuple
    position: tuple
    velocity: tuple
    angular_velocity: tuple  # relative to the rotating frame, section components


def strain_energy_density(du, dv, dw, ddv, ddw, phi, dphi, p: PointProperties) -> Jet:
    """U' [J/m] of the module doc, from the jets of u', v', w', v'', w'', phi, phi'."""
    theta = phi + p.twist_rad
    c, s = cos(theta), sin(theta)
    eps = du + 0.5 * (du.square() + dv.square() + dw.square())
    k_chord = ddv * c + ddw * s
    k_flap = ddw * c - ddv * s
    k_tors = dphi + ddv * dw
    axial = eps - k_chord * p.tc_offset_m
    return 0.5 * (p.EA_N * axial.square() + p.EI_lag_Nm2 * k_chord.square()
                  + p.EI_flap_Nm2 * k_flap.square() + p.GJ_Nm2 * k_tors.square())


def section_kinematics(u, v, w, dv, dw, phi, u_t, v_t, w_t, dv_t, dw_t, phi_t, p: PointProperties) -> SectionKinematics:
    """Second-order section frame, c.g. position and velocity (rotating frame) from the field jets."""
    theta = phi + p.twist_rad
    c, s = cos(theta), sin(theta)
    half_dv2, half_dw2 = 0.5 * dv.square(), 0.5 * dw.square()
    e_x = (1.0 - half_dv2 - half_dw2, dv, dw)
    e_y = (-(dv * c) - dw * s, c - half_dv2 * c - dv * dw * s, s - half_dw2 * s)
    e_z = (dv * s - dw * c, half_dv2 * s - s - dv * dw * c, c - half_dw2 * c)
    # d e_y / dt by the chain rule through v', w' and theta_1 (theta_tw is constant in time).
    e_y_t = (-(dv_t * c) - dw_t * s + (dv * s - dw * c) * phi_t,
             (half_dv2 - 1.0) * s * phi_t - dv * dv_t * c - (dv_t * dw + dv * dw_t) * s - dv * dw * c * phi_t,
             (1.0 - half_dw2) * c * phi_t - dw * dw_t * s)
    eta = p.cg_offset_m
    position = (u + p.x_m + e_y[0] * eta, v + e_y[1] * eta, w + e_y[2] * eta)
    velocity = (u_t + e_y_t[0] * eta, v_t + e_y_t[1] * eta, w_t + e_y_t[2] * eta)
    angular = (phi_t + dv_t * dw, dv_t * s - dw_t * c, dw_t * s + dv_t * c)
    return SectionKinematics(e_x, e_y, e_z, position, velocity, angular)


def kinetic_energy_density(u, v, w, dv, dw, phi, u_t, v_t, w_t, dv_t, dw_t, phi_t, p: PointProperties,
                           omega_rad_s: float, precone_rad: float) -> Jet:
    """T' [J/m] of the module doc (translation of the c.g. plus rotation of the section)."""
    k = section_kinematics(u, v, w, dv, dw, phi, u_t, v_t, w_t, dv_t, dw_t, phi_t, p)
    om_x, om_z = omega_rad_s * np.sin(precone_rad), omega_rad_s * np.cos(precone_rad)
    px, py, pz = k.position
    vx, vy, vz = k.velocity
    # V = dp/dt + Omega x p with Omega = (om_x, 0, om_z)
    abs_x = vx - py * om_z
    abs_y = vy + px * om_z - pz * om_x
    abs_z = vz + py * om_x
    translation = 0.5 * p.mass_kg_per_m * (abs_x.square() + abs_y.square() + abs_z.square())
    spin = [k.e_x[0] * om_x + k.e_x[2] * om_z, k.e_y[0] * om_x + k.e_y[2] * om_z, k.e_z[0] * om_x + k.e_z[2] * om_z]
    rotation = 0.5 * (p.J_polar_kgm * (spin[0] + k.angular_velocity[0]).square()
                      + p.J_flap_kgm * (spin[1] + k.angular_velocity[1]).square()
                      + p.J_lag_kgm * (spin[2] + k.angular_velocity[2]).square())
    return translation + rotation


def centrifugal_potential_density(u, v, w, dv, dw, phi, p: PointProperties, omega_rad_s: float, precone_rad: float) -> Jet:
    """T_0' [J/m]: the kinetic energy density at zero rates relative to the rotating frame (its
    q-gradient is the centrifugal force), written out without the rate terms."""
    theta = phi + p.twist_rad
    c, s = cos(theta), sin(theta)
    half_dv2, half_dw2 = 0.5 * dv.square(), 0.5 * dw.square()
    e_y = (-(dv * c) - dw * s, c - half_dv2 * c - dv * dw * s, s - half_dw2 * s)
    e_z = (dv * s - dw * c, half_dv2 * s - s - dv * dw * c, c - half_dw2 * c)
    e_x = (1.0 - half_dv2 - half_dw2, dv, dw)
    eta = p.cg_offset_m
    px, py, pz = u + p.x_m + e_y[0] * eta, v + e_y[1] * eta, w + e_y[2] * eta
    om_x, om_z = omega_rad_s * np.sin(precone_rad), omega_rad_s * np.cos(precone_rad)
    translation = 0.5 * p.mass_kg_per_m * ((py * om_z).square() + (px * om_z - pz * om_x).square() + (py * om_x).square())
    spin = [axis[0] * om_x + axis[2] * om_z for axis in (e_x, e_y, e_z)]
    return translation + 0.5 * (p.J_polar_kgm * spin[0].square() + p.J_flap_kgm * spin[1].square() + p.J_lag_kgm * spin[2].square())


# --- closed-form gradients for the residual path -------------------------------------------------
#
# The jets above are the single definition of the energies and give every tangent. Residual
# evaluations, several per time step, need only the gradients (and the strain rate); written out
# here by hand they cost a few dozen array operations instead of a few hundred jet operations.
# tests/test_fem_element.py checks them against the jets to round-off.

def strain_energy_gradient(z: np.ndarray, z_dot: np.ndarray, p: PointProperties) -> tuple[np.ndarray, np.ndarray]:
    """(dU'/dz, d2U'/dz2 z.) at every point, each (P, 7), for z = (u', v', w', v'', w'', phi, phi').

    With the stress resultants of the strain measures of ``strain_energy_density``, N = EA a
    (a = eps - e_A k_chord), M_c = EI_lag k_chord - e_A N, M_f = EI_flap k_flap, T = GJ k_tors:
    dU'/dz = N grad eps + M_c grad k_chord + M_f grad k_flap + T grad k_tors, and the strain rate
    d2U'/dz2 z. is its time derivative along z. (product rule, the measures' rates g. = grad g . z.).
    """
    du, dv, dw, ddv, ddw, phi, dphi = z.T
    du_t, dv_t, dw_t, ddv_t, ddw_t, phi_t, dphi_t = z_dot.T
    theta = phi + p.twist_rad
    c, s = np.cos(theta), np.sin(theta)
    k_chord = ddv * c + ddw * s
    k_flap = ddw * c - ddv * s
    k_tors = dphi + ddv * dw
    e_a = p.tc_offset_m
    normal = p.EA_N * (du + 0.5 * (du * du + dv * dv + dw * dw) - e_a * k_chord)
    chord = p.EI_lag_Nm2 * k_chord - e_a * normal
    flap = p.EI_flap_Nm2 * k_flap
    torsion = p.GJ_Nm2 * k_tors
    gradient = np.empty_like(z)
    gradient[:, 0] = normal * (1.0 + du)
    gradient[:, 1] = normal * dv
    gradient[:, 2] = normal * dw + torsion * ddv
    gradient[:, 3] = chord * c - flap * s + torsion * dw
    gradient[:, 4] = chord * s + flap * c
    gradient[:, 5] = chord * k_flap - flap * k_chord
    gradient[:, 6] = torsion
    # rates along z.
    c_t, s_t = -s * phi_t, c * phi_t
    k_chord_t = c * ddv_t + s * ddw_t + k_flap * phi_t
    k_flap_t = c * ddw_t - s * ddv_t - k_chord * phi_t
    normal_t = p.EA_N * ((1.0 + du) * du_t + dv * dv_t + dw * dw_t - e_a * k_chord_t)
    chord_t = p.EI_lag_Nm2 * k_chord_t - e_a * normal_t
    flap_t = p.EI_flap_Nm2 * k_flap_t
    torsion_t = p.GJ_Nm2 * (dphi_t + ddv_t * dw + ddv * dw_t)
    rate = np.empty_like(z)
    rate[:, 0] = normal_t * (1.0 + du) + normal * du_t
    rate[:, 1] = normal_t * dv + normal * dv_t
    rate[:, 2] = normal_t * dw + normal * dw_t + torsion_t * ddv + torsion * ddv_t
    rate[:, 3] = chord_t * c + chord * c_t - flap_t * s - flap * s_t + torsion_t * dw + torsion * dw_t
    rate[:, 4] = chord_t * s + chord * s_t + flap_t * c + flap * c_t
    rate[:, 5] = chord_t * k_flap + chord * k_flap_t - flap_t * k_chord - flap * k_chord_t
    rate[:, 6] = torsion_t
    return gradient, rate


def centrifugal_potential_gradient(z: np.ndarray, p: PointProperties, omega_rad_s: float, precone_rad: float) -> np.ndarray:
    """dT_0'/dz (P, 6) of ``centrifugal_potential_density`` for z = (u, v, w, v', w', phi).

    Translation m/2 [Omega^2 p_y^2 + (om_z p_x - om_x p_z)^2] through the c.g. position p(z), and
    rotation 1/2 sum J_i spin_i^2, spin_i = e_i . Omega in the section axes. The terms of the shaft
    component along the blade, om_x = Omega sin(precone), are skipped without precone.
    """
    u, v, w, dv, dw, phi = z.T
    theta = phi + p.twist_rad
    c, s = np.cos(theta), np.sin(theta)
    om_x, om_z = omega_rad_s * np.sin(precone_rad), omega_rad_s * np.cos(precone_rad)
    eta, m = p.cg_offset_m, p.mass_kg_per_m
    half_dw2 = 0.5 * dw * dw
    dv_c_dw_s = dv * c + dw * s
    e_y1 = c - 0.5 * dv * dv * c - dv * dw * s      # e_y . y_B
    e_y2 = s - half_dw2 * s                          # e_y . z_B
    e_z2 = c - half_dw2 * c                          # e_z . z_B
    px = u + p.x_m - eta * dv_c_dw_s
    py = v + eta * e_y1
    f_y = m * (om_x**2 + om_z**2) * py               # dT/dp_y
    spin_y = p.J_flap_kgm * e_y2 * om_z
    spin_z = p.J_lag_kgm * e_z2 * om_z
    spin_x = p.J_polar_kgm * dw * om_z
    gradient = np.empty_like(z)
    if om_x:
        pz = w + eta * e_y2
        axial = om_z * px - om_x * pz
        f_x, f_z = m * om_z * axial, -m * om_x * axial   # dT/dp_x, dT/dp_z
        spin_x = spin_x + p.J_polar_kgm * (1.0 - 0.5 * dv * dv - half_dw2) * om_x
        spin_y = spin_y - p.J_flap_kgm * dv_c_dw_s * om_x
        spin_z = spin_z + p.J_lag_kgm * (dv * s - dw * c) * om_x
    else:
        f_x, f_z = m * om_z * om_z * px, np.zeros_like(px)
    gradient[:, 0] = f_x
    gradient[:, 1] = f_y
    gradient[:, 2] = f_z
    gradient[:, 3] = -eta * (c * f_x + dv_c_dw_s * f_y)
    gradient[:, 4] = -eta * s * (f_x + dv * f_y + dw * f_z) + spin_x * om_z - (spin_y * s + spin_z * c) * dw * om_z
    gradient[:, 5] = (eta * ((dv * s - dw * c) * f_x - (s - 0.5 * dv * dv * s + dv * dw * c) * f_y + e_z2 * f_z)
                      + (spin_y * e_z2 - spin_z * e_y2) * om_z)
    if om_x:
        gradient[:, 3] += (-spin_x * dv - spin_y * c + spin_z * s) * om_x
        gradient[:, 4] += (-spin_x * dw - spin_y * s - spin_z * c) * om_x
        gradient[:, 5] += (spin_y * (dv * s - dw * c) + spin_z * dv_c_dw_s) * om_x
    return gradient
