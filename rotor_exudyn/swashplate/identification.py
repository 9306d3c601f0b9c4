"""Identification of the plate's tilt inertia from the paper's natural frequencies."""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from rotor_exudyn.swashplate.dynamics import RotationTerms, build_dynamics, natural_frequencies_per_rev
from rotor_exudyn.swashplate.parameters import SwashplateParameters

# Paper, "Dynamic Loading": swashplate natural frequencies at psi = 0 [per rev] by mass [kg].
PAPER_FREQUENCIES_PER_REV = {50.0: (11.6, 22.4, 33.4), 75.0: (9.48, 18.3, 27.24), 85.0: (8.9, 17.2, 25.6)}


@dataclass(frozen=True, eq=False)
class GyrationFit:
    """Tilt inertia identified from the paper's natural frequencies.

    Fields
    ------
    gyration_ratio : kappa = radius of gyration / r_s [-]
    rotation_terms : model form used
    masses_kg : masses of the quoted frequencies
    paper_per_rev, model_per_rev : (len(masses), 3) [per rev]
    """

    gyration_ratio: float
    rotation_terms: RotationTerms
    masses_kg: tuple[float, ...]
    paper_per_rev: np.ndarray
    model_per_rev: np.ndarray

    @property
    def max_relative_error(self) -> float:
        return float(np.max(np.abs(self.model_per_rev / self.paper_per_rev - 1.0)))


def identify_gyration_ratio(params: SwashplateParameters, rotation_terms: RotationTerms | str = RotationTerms.PAPER,
                            paper=PAPER_FREQUENCIES_PER_REV) -> GyrationFit:
    """Least-squares kappa (one parameter) reproducing all quoted frequencies (relative errors).

    Servo stiffnesses and geometry are fixed; kappa is the only unknown once I_xx = I_yy = m
    (kappa r_s)^2, since the frequencies depend on r_s only through kappa.
    """
    rotation_terms = RotationTerms(rotation_terms)
    masses = tuple(paper)
    quoted = np.array([paper[m] for m in masses])

    def model(kappa: float) -> np.ndarray:
        trial = _with_gyration(params, kappa)
        return np.array([natural_frequencies_per_rev(build_dynamics(trial, m, rotation_terms)) for m in masses])

    import scipy.optimize   # here, not at import: it costs a third of a second of every start-up

    fit = scipy.optimize.least_squares(lambda p: (model(p[0]) / quoted - 1.0).ravel(), [params.gyration_ratio],
                                       bounds=(1e-3, 10.0), xtol=1e-12, ftol=1e-12)
    kappa = float(fit.x[0])
    return GyrationFit(kappa, rotation_terms, masses, quoted, model(kappa))


def _with_gyration(params: SwashplateParameters, kappa: float) -> SwashplateParameters:
    return replace(params, gyration_ratio=kappa)
