"""Flap and lag damping distributed along the span, described once for every formulation.

Why not a dashpot at the hinge. The seed paper adds 4-5 % of critical damping "in flap" because
prescribed airloads carry no aerodynamic damping; it "primarily affects the first flap mode" and
leaves the bending loads unaffected. A rotational dashpot at the flap hinge does something else:
it resists the *relative rotation* of the root, which includes the pitch rate about a feathering
axis that the 7 deg steady lag angle has turned away from the hinge axes, so part of its moment
(about 7 kN m at 1/rev on counter 8534) lands on the feathering axis, where only the pitch link
can react it, and it shows up in the pitch-link load and the root flap moment.

What is applied instead acts like the missing aerodynamic damping: viscous forces per unit span
on the *translational* velocity of the elastic axis relative to the rotating hub frame,

    f_flap(r) = -c_flap r w_dot(r)        (w_dot: velocity along the shaft axis z_R)
    f_lag(r)  = -c_lag  r v_dot(r)        (v_dot: in-plane velocity along the hub-fixed tangent
                                           of the undeformed blade, relative to the rotation)

weighted by r like blade-element flap damping (the lift change -rho a c Omega r w_dot / 2, so
f ~ r^2 beta_dot for rigid flapping). Points on the elastic axis do not move when the blade
pitches, so these forces see no pitch rate and put no moment on the feathering axis (outboard of
the swept-tip kink the elastic axis lies behind the pitch axis, as the airloads there do too).

Calibration. c_flap is chosen so that the *rigid* flap mode about the hinge gets the damping ratio
``flap_ratio`` of the flight case: with w_dot = (r - e) beta_dot,

    C_beta = sum_j c_flap r_j L_j (r_j - e)^2 = 2 zeta_beta nu_beta Omega I_beta,
    nu_beta^2 = 1 + e S_beta / I_beta + K_beta / (I_beta Omega^2),

and the same for lag with nu_zeta^2 = e S / I + K_zeta / (I Omega^2); (r_j, L_j) are the points
and lengths over which a formulation lumps the dampers, so each discretisation gets exactly the
stated ratio for its own rigid mode. The elastic modes get the damping that the same distribution
gives them, less as their frequency rises (zeta_n = phi_n' C phi_n / (2 omega_n m_n)).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RigidHingeModes:
    """The rigid flap and lag modes of a blade about coincident hinges at e.

    Fields
    ------
    inertia_kgm2 : I = sum m_i (r_i - e)^2 about the hinge [kg m^2]
    first_moment_kgm : S = sum m_i (r_i - e) [kg m]
    flap_per_rev, lag_per_rev : nu_beta, nu_zeta [per rev] (module doc)
    """

    inertia_kgm2: float
    first_moment_kgm: float
    flap_per_rev: float
    lag_per_rev: float


def rigid_hinge_modes(radius_m, mass_kg, hinge_m: float, omega_rad_s: float,
                      flap_spring_Nm_per_rad: float = 0.0, lag_spring_Nm_per_rad: float = 0.0) -> RigidHingeModes:
    """Rigid-blade flap and lag frequencies from lumped masses ``mass_kg`` at ``radius_m``."""
    arm = np.asarray(radius_m, dtype=float) - hinge_m
    mass = np.asarray(mass_kg, dtype=float)
    inertia = float((mass * arm**2).sum())
    first = float((mass * arm).sum())
    centrifugal = hinge_m * first / inertia
    spring = 1.0 / (inertia * omega_rad_s**2)
    return RigidHingeModes(inertia, first, float(np.sqrt(1.0 + centrifugal + flap_spring_Nm_per_rad * spring)),
                           float(np.sqrt(centrifugal + lag_spring_Nm_per_rad * spring)))


def distributed_dampers(point_radius_m, point_length_m, hinge_m: float, inertia_kgm2: float, frequency_per_rev: float,
                        omega_rad_s: float, ratio: float) -> np.ndarray:
    """Lumped damper coefficients c_j = c r_j L_j [N s/m] giving the rigid hinge mode ``ratio`` (module doc)."""
    r = np.asarray(point_radius_m, dtype=float)
    weights = r * np.asarray(point_length_m, dtype=float)
    modal = float((weights * (r - hinge_m) ** 2).sum())
    target = 2.0 * ratio * frequency_per_rev * omega_rad_s * inertia_kgm2
    return weights * (target / modal)
