"""Rotating uniform cantilever: the classical FEM's flap frequencies against an independent solution.

The blade: uniform, clamped at the rotor centre, L = 6 m, m = 10 kg/m, EI_flap = 2e5 N m^2
(synthetic numbers), spun at lambda = Omega sqrt(m L^4 / EI) = 0 .. 12, 20 elements.

Reference: a Rayleigh-Ritz solution of EI w'''' - (T w')' + m w.. = 0 with T = m Omega^2 (L^2 -
x^2) / 2, w'' expanded in 18 Legendre polynomials (converged to 1e-9). At lambda = 12 it gives
13.1702, 37.6031, 79.6145, the values tabulated by Wright et al. (1982) and Hodges and Rutkowski
(1981) as quoted in the literature (the original tables were not available to check).

Tolerances: 1e-5, 1e-5, 3e-5 relative for modes 1-3, the discretisation error of 20 Hermite
elements ((beta h)^4 / 1440: 6e-8, 2e-6, 1.7e-5), with the stretch and the eigenvalue round-off
below 5e-6 each.

    rotor-exudyn validate rotating_beam [--out DIR] [--json PATH]
"""
from __future__ import annotations

import dataclasses
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg
from matplotlib.figure import Figure

from rotor_exudyn.fem import build_model, modes, steady_state
from rotor_exudyn.inputs import load_case
from rotor_exudyn.plots import figure_and_axes
from rotor_exudyn.validation.uniform_blade import uniform_case

LENGTH_M, MASS_KG_PER_M, EI_NM2 = 6.0, 10.0, 2.0e5
LAMBDAS = (0.0, 1.0, 3.0, 6.0, 9.0, 12.0)
TOLERANCES = (1e-5, 1e-5, 3e-5)
PUBLISHED_AT_12 = (13.1702, 37.6031, 79.6145)   # Wright et al. (1982), Hodges and Rutkowski (1981)
PUBLISHED_DIGITS = 6e-5                          # half a unit of their last printed digit, and some


def ritz_frequencies(lam: float, hub_ratio: float = 0.0, terms: int = 18, quad: int = 80) -> np.ndarray:
    """Nondimensional flap frequencies omega sqrt(m L^4/EI) of a uniform rotating cantilever.

    Rayleigh-Ritz on xi = x/L in [0, 1] with w''(xi) = sum a_k P_k(2 xi - 1); w' and w are the
    integrals from 0, so the clamped conditions hold for every a. Tension T/(m Omega^2 L^2) =
    (1 - xi^2)/2 + hub_ratio (1 - xi).
    """
    x, w = np.polynomial.legendre.leggauss(quad)
    xi, w = 0.5 * (x + 1.0), 0.5 * w
    shifted = np.polynomial.Polynomial([-1.0, 2.0])
    curv, slope, disp = [], [], []
    for k in range(terms):
        p = np.polynomial.Polynomial(np.polynomial.legendre.leg2poly(np.eye(terms)[k][:k + 1]))(shifted)
        d1 = p.integ(lbnd=0.0)
        curv.append(p(xi)), slope.append(d1(xi)), disp.append(d1.integ(lbnd=0.0)(xi))
    curv, slope, disp = map(np.array, (curv, slope, disp))
    tension = 0.5 * (1.0 - xi**2) + hub_ratio * (1.0 - xi)
    stiffness = (curv * w) @ curv.T + lam**2 * (slope * w * tension) @ slope.T
    mass = (disp * w) @ disp.T
    return np.sqrt(scipy.linalg.eigh(stiffness, mass, eigvals_only=True))


@dataclass(frozen=True)
class RotatingBeamRow:
    """One rotor speed: the first three flap frequencies, omega sqrt(m L^4 / EI) [-]."""

    lam: float
    fem: np.ndarray
    ritz: np.ndarray

    @property
    def relative_errors(self) -> np.ndarray:
        return np.abs(self.fem / self.ritz - 1.0)


@dataclass(frozen=True)
class RotatingBeamResult:
    rows: tuple[RotatingBeamRow, ...]
    elements: int

    @property
    def published_errors(self) -> np.ndarray:
        """|Ritz - published| at lambda = 12 (absolute, nondimensional)."""
        return np.abs(ritz_frequencies(12.0)[:3] - np.array(PUBLISHED_AT_12))

    @property
    def passed(self) -> bool:
        return (all(np.all(row.relative_errors <= TOLERANCES) for row in self.rows)
                and bool(np.all(self.published_errors <= PUBLISHED_DIGITS)))


def fem_flap_frequencies(case_path: Path, lam: float) -> np.ndarray:
    """The FEM's first three flap frequencies at lambda, nondimensional."""
    model = build_model(load_case(case_path))
    scale = np.sqrt(EI_NM2 / (MASS_KG_PER_M * LENGTH_M**4))
    model = dataclasses.replace(model, omega_rad_s=lam * scale)
    result = modes(model, steady_state(model, 0.0), 12)
    return result.frequency_rad_s[np.array(result.types) == "flap"][:3] / scale


def run(elements: int = 20) -> RotatingBeamResult:
    # EA large: the reference is inextensible. Section inertia all in I_lag (= I_polar): no flap
    # rotary inertia, as in the Euler-Bernoulli reference.
    with tempfile.TemporaryDirectory() as folder:
        path = uniform_case(Path(folder), length=LENGTH_M, mass=MASS_KG_PER_M, ei_flap=EI_NM2, ei_lag=50 * EI_NM2,
                            gj=1.0e5, ea=1e11, i_lag=0.1, i_polar=0.1, elements=elements)
        rows = tuple(RotatingBeamRow(lam, fem_flap_frequencies(path, lam), ritz_frequencies(lam)[:3]) for lam in LAMBDAS)
    return RotatingBeamResult(rows, elements)


def to_json(result: RotatingBeamResult) -> dict:
    return {
        "elements": result.elements,
        "rows": [{"lambda": row.lam, "fem": row.fem.tolist(), "ritz": row.ritz.tolist(),
                  "relative_error": row.relative_errors.tolist()} for row in result.rows],
        "published_at_lambda_12": list(PUBLISHED_AT_12),
        "ritz_minus_published_at_lambda_12": result.published_errors.tolist(),
        "tolerances_relative": list(TOLERANCES),
        "passed": result.passed,
    }


def report(result: RotatingBeamResult) -> None:
    print("rotating uniform cantilever, flap frequencies omega sqrt(m L^4/EI): FEM / Ritz (relative error)")
    for row in result.rows:
        cells = "  ".join(f"{f:9.4f} / {r:9.4f} ({e:.1e})" for f, r, e in zip(row.fem, row.ritz, row.relative_errors))
        print(f"  lambda {row.lam:4.1f}: {cells}")
    print(f"  Ritz - published at lambda 12: {np.array2string(result.published_errors, precision=1)}")
    print("PASSED" if result.passed else "FAILED", f"(tolerances {', '.join(f'{t:g}' for t in TOLERANCES)} relative)")


def plot_frequencies(result: RotatingBeamResult, ax=None) -> Figure:
    """FEM and Ritz flap frequencies against the rotor speed parameter lambda."""
    _, ax = figure_and_axes(ax, (6, 4))
    lam = [row.lam for row in result.rows]
    for mode in range(3):
        line, = ax.plot(lam, [row.ritz[mode] for row in result.rows], "-", lw=1, label=f"Ritz, flap {mode + 1}")
        ax.plot(lam, [row.fem[mode] for row in result.rows], "o", ms=4, color=line.get_color(),
                label=f"FEM ({result.elements} elements), flap {mode + 1}")
    ax.plot([12.0] * 3, PUBLISHED_AT_12, "k+", ms=10, label="published (lambda = 12)")
    ax.set_xlabel("rotor speed lambda = Omega sqrt(m L^4 / EI) [-]")
    ax.set_ylabel("frequency omega sqrt(m L^4 / EI) [-]")
    ax.grid(alpha=0.3)
    ax.figure.legend(loc="outside right center", fontsize=7)
    ax.set_title("rotating uniform cantilever: flap frequencies", fontsize=9)
    return ax.figure


def plot(result: RotatingBeamResult, out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "rotating_beam.png"
    plot_frequencies(result).savefig(path, dpi=110)
    return [path]
