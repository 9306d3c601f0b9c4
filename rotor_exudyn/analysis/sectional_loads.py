"""Section stress resultants of a beam at given radii: one type for every structural formulation."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class SectionalLoads:
    """Stress resultants in the deformed section frame, signs of docs/conventions.md.

    Arrays have shape (k,) for one state or (nt, k) for a history.

    Fields
    ------
    radius_m : (k,) radius of each section in the reference geometry [m]
    axial_N : tension [N]
    flap_moment_Nm, chord_moment_Nm, torsion_Nm : moments [N m]
    shear_lag_N, shear_flap_N : shears along the section y and z axes [N], or None where a
        formulation does not compute them (the classical FEM's curvature method)
    """

    radius_m: np.ndarray
    axial_N: np.ndarray
    flap_moment_Nm: np.ndarray
    chord_moment_Nm: np.ndarray
    torsion_Nm: np.ndarray
    shear_lag_N: np.ndarray | None = None
    shear_flap_N: np.ndarray | None = None
