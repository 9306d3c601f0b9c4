"""UH-60A torsion modes: an independent torsion-only check and the evidence on the second torsion.

Problem
    The classical FEM (``rotor_exudyn.fem``) gives the UH-60A blade's second torsion at 14.22/rev
    against 12.93/rev in the seed paper's Table 2 (+10 %), while the first torsion (4.47 vs 4.38) and
    all bending modes are within 2.1 %. This script checks the FEM's torsion modes with a model that
    shares no code with it, and measures what the second torsion depends on
    (docs/uh60a_frequencies.md, section "Second torsion: evidence").

Independent model (torsion only, straight pitch axis, articulated blade, free tip)
    Linearised about the rigidly pitched blade (root pitch theta_0, built-in twist theta_tw):

        I_p(r) phi.. - (GJ phi')' + Omega^2 P(r) cos 2(theta_0 + theta_tw) phi = 0,
        GJ phi'(e) = K_c phi(e),  phi'(R) = 0,

    I_p = I_cg + m eta^2 the polar inertia about the pitch axis, P = I_lag - I_flap + m eta^2 the
    propeller-moment coefficient, eta = cg_offset_m - (r - r_s) tan(Lambda) the c.g. ahead of the
    axis (swept tip as a c.g. offset, as in the FEM), all taken point by point from the CSV's
    piecewise-linear table; K_c the control stiffness. Linear finite elements on the table stations
    refined to ~2 mm, 3-point Gauss, consistent mass: no element means, no bending, no coupling.

    Uniform-blade estimate: constant GJ, I_p, P over L = R - e gives phi = cos k(L - x) with
    kL tan kL = K_c L / GJ and omega^2 = (GJ / I_p) k^2 + Omega^2 (P / I_p) cos 2 theta_0.

Run: ``python -m rotor_exudyn.validation.uh60a_torsion [--case data/uh60a/blade.toml] [--json PATH]``
(about 8 s, with the FEM sensitivities quoted in docs/uh60a_frequencies.md; --no-fem skips them).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse
import scipy.sparse.linalg
from scipy.optimize import brentq

from rotor_exudyn.conventions import DEG
from rotor_exudyn.inputs import RotorCase, SectionTable, TipSweep, load_case

DEFAULT_CASE = Path(__file__).resolve().parent.parent / "data" / "uh60a" / "blade.toml"
TABLE_2_TORSION = (4.38, 12.93)   # seed paper, Table 2: first and second torsion [/rev]
COLLECTIVE_DEG = 14.5


def sweep_offset_m(r: np.ndarray, tip: TipSweep) -> np.ndarray:
    """Chordwise c.g. shift of the swept tip, -(r - r_s) tan(Lambda) (aft < 0) [m]."""
    return -np.clip(r - tip.start_m, 0.0, None) * np.tan(tip.sweep_rad) if tip.sweep_rad else np.zeros_like(r)


def torsion_properties(sections: SectionTable, tip: TipSweep, r: np.ndarray) -> dict[str, np.ndarray]:
    """I_p (about the straight pitch axis), propeller coefficient P, GJ and twist at radii r, point by point."""
    at = lambda column: np.interp(r, sections.r_m, getattr(sections, column))
    mass, cg = at("mass_kg_per_m"), at("cg_offset_m")
    eta = cg + sweep_offset_m(r, tip)
    i_cg = at("I_polar_kgm") - mass * cg**2          # the CSV's I_polar is about the (swept) elastic axis
    return {"I_p": i_cg + mass * eta**2, "P": at("I_lag_kgm") - at("I_flap_kgm") + mass * eta**2,
            "GJ": at("GJ_Nm2"), "twist": at("twist_rad")}


def torsion_only_frequencies(sections: SectionTable, tip: TipSweep, omega_rad_s: float, control_stiffness: float,
                             root_pitch_rad: float, n_modes: int = 2, max_element_m: float = 2e-3,
                             root_inertia_kgm2: float = 0.0) -> np.ndarray:
    """First ``n_modes`` torsion frequencies [/rev] of the torsion-only blade (module doc)."""
    grid = np.linspace(sections.r_m[0], sections.r_m[-1], int(np.ceil(sections.length_m / max_element_m)) + 1)
    x = np.unique(np.concatenate([grid, sections.r_m]))
    h = np.diff(x)
    g, w = np.polynomial.legendre.leggauss(3)
    xi = 0.5 * (g + 1.0)                                   # (3,)
    xg = x[:-1, None] + h[:, None] * xi[None, :]            # (n, 3)
    p = torsion_properties(sections, tip, xg.ravel())
    p = {k: v.reshape(xg.shape) for k, v in p.items()}
    wg = 0.5 * w[None, :] * h[:, None]
    n1, n2 = 1.0 - xi, xi                                    # linear shape functions
    c2 = np.cos(2.0 * (root_pitch_rad + p["twist"]))
    stiff = omega_rad_s**2 * p["P"] * c2
    k_gj = np.sum(wg * p["GJ"], axis=1) / h**2               # element GJ / h^2 (dN/dx = -+1/h)
    moment = lambda f, a, b: np.sum(wg * f * a * b, axis=1)
    # element matrices [[a11, a12], [a12, a22]] of K (GJ + propeller moment) and M (I_p)
    k_el = (k_gj + moment(stiff, n1, n1), k_gj + moment(stiff, n2, n2), -k_gj + moment(stiff, n1, n2))
    m_el = (moment(p["I_p"], n1, n1), moment(p["I_p"], n2, n2), moment(p["I_p"], n1, n2))
    k_mat, m_mat = (_tridiagonal(*el, x.size) for el in (k_el, m_el))
    k_mat[0, 0] += control_stiffness
    m_mat[0, 0] += root_inertia_kgm2
    values = scipy.sparse.linalg.eigsh(k_mat.tocsc(), k=n_modes, M=m_mat.tocsc(), sigma=0.0, which="LM",
                                       return_eigenvectors=False)
    return np.sqrt(np.sort(values)) / omega_rad_s


def _tridiagonal(a11: np.ndarray, a22: np.ndarray, a12: np.ndarray, size: int) -> scipy.sparse.lil_matrix:
    """Assembled symmetric tridiagonal matrix of linear two-node elements."""
    diagonal = np.zeros(size)
    diagonal[:-1] += a11
    diagonal[1:] += a22
    return scipy.sparse.diags([a12, diagonal, a12], [-1, 0, 1], format="lil")


def uniform_blade_torsion(gj: float, inertia: float, propeller: float, length_m: float, control_stiffness: float,
                          omega_rad_s: float, cos2theta: float) -> tuple[float, float]:
    """First and second torsion [/rev] of the uniform blade on the root spring (module doc)."""
    f = lambda z: z * np.tan(z) - control_stiffness * length_m / gj
    roots = (brentq(f, 1e-9, 0.5 * np.pi - 1e-12), brentq(f, np.pi + 1e-12, 1.5 * np.pi - 1e-12))
    return tuple(float(np.sqrt(gj / inertia * (z / length_m) ** 2 + omega_rad_s**2 * propeller / inertia * cos2theta)
                       / omega_rad_s) for z in roots)


def span_means(sections: SectionTable, tip: TipSweep) -> dict[str, float]:
    """Exact-ish span integrals of the torsion properties (0.5 mm quadrature) [SI]."""
    r = np.linspace(sections.r_m[0], sections.r_m[-1], int(sections.length_m / 5e-4) + 1)
    p = torsion_properties(sections, tip, r)
    total = lambda v, lo=-np.inf, hi=np.inf: float(np.trapezoid(np.where((r >= lo) & (r <= hi), v, 0.0), r))
    return {"length_m": sections.length_m, "I_p_total_kgm2": total(p["I_p"]),
            "I_p_outboard_of_0.818_kgm2": total(p["I_p"], lo=0.8178),
            "I_p_tip_7.6_kgm2": total(p["I_p"], lo=7.6),
            "I_p_mean_kgm": total(p["I_p"]) / sections.length_m, "P_mean_kgm": total(p["P"]) / sections.length_m}


def _fem_torsion(case: RotorCase, elements: int | None = None) -> tuple[float, float]:
    from rotor_exudyn.fem import build_model, modes, steady_state
    model = build_model(case, elements=elements)
    result = modes(model, steady_state(model, COLLECTIVE_DEG * DEG), 10)
    torsion = [p for p, t in zip(result.per_rev, result.types) if t == "torsion"]
    return float(torsion[0]), float(torsion[-1])


def root_twist_ratios(case: RotorCase) -> tuple[float, float]:
    """|phi(root)| / max|phi| of the FEM's first and second torsion modes (how much the root twists)."""
    from rotor_exudyn.fem import build_model, modes, steady_state
    model = build_model(case)
    result = modes(model, steady_state(model, COLLECTIVE_DEG * DEG), 10)
    phi = result.shapes[model.mesh.dofs_of("phi")]
    columns = [i for i, t in enumerate(result.types) if t == "torsion"]
    ratio = lambda c: float(abs(phi[0, c]) / np.abs(phi[:, c]).max())
    return ratio(columns[0]), ratio(columns[-1])


def lag_torsion_veering(case: RotorCase, gj_scales=(1.0, 0.8, 0.75, 0.7)) -> list[dict]:
    """Third chord and second torsion as GJ is lowered: frequencies and energy shares (flap, lag, torsion)."""
    from rotor_exudyn.fem import build_model, modes, steady_state
    rows = []
    for scale in gj_scales:
        model = build_model(_with(case, GJ_Nm2=np.asarray(case.blade.sections.GJ_Nm2) * scale))
        result = modes(model, steady_state(model, COLLECTIVE_DEG * DEG), 10)
        rows.append({"GJ_scale": scale, **{f"mode{i + 1}": (float(result.per_rev[i]), result.types[i],
                                                             [round(float(e), 3) for e in result.energy_fractions[i, :3]])
                                           for i in (8, 9)}})
    return rows


def _with(case: RotorCase, **columns) -> RotorCase:
    sections = dataclasses.replace(case.blade.sections, **columns)
    return dataclasses.replace(case, blade=dataclasses.replace(case.blade, sections=sections))


def fem_sensitivities(case: RotorCase) -> dict[str, tuple[float, float]]:
    """(first, second) torsion [/rev] of the coupled FEM for the variations quoted in the docs."""
    s = case.blade.sections
    r, ip, gj = np.asarray(s.r_m), np.asarray(s.I_polar_kgm), np.asarray(s.GJ_Nm2)
    lump = (r > 0.383) & (r < 0.3855)             # the two 1338 kg/m rows of the hinge/horn fitting
    lump_width = 0.0026                            # their weight in the piecewise-linear integral [m]
    root_j = lambda j: _with(case, I_polar_kgm=np.where(lump, ip + j / lump_width, ip))
    tip = r > 8.01
    out = {"baseline (20 elements)": _fem_torsion(case)}
    for n in (40, 80):
        out[f"{n} elements"] = _fem_torsion(case, n)
    # Davis's torsional_inertia.dat (about the c.g.) at Yeo's four tip stations instead of Yeo's I11 - m xcg^2
    davis_tip = {7.6879704: 0.2543, 7.8515566: 0.1691, 8.0151122: 0.1691, 8.178: 0.1691}
    m, cg = np.asarray(s.mass_kg_per_m), np.asarray(s.cg_offset_m)
    ip_davis = ip.copy()
    for radius, i_cg in davis_tip.items():
        row = int(np.argmin(np.abs(r - radius)))
        ip_davis[row] = i_cg + m[row] * cg[row] ** 2
    out["tip I_cg from Davis (7.69-8.18 m)"] = _fem_torsion(_with(case, I_polar_kgm=ip_davis))
    # Davis gives no torsional inertia at 0.381-0.592 m (the CSV holds 0.0213 kg m): a cuff of radius of gyration k
    gap = (r > 0.3855) & (r < 0.5914)
    for k in (0.05, 0.10):
        out[f"cuff inertia m k^2 at 0.386-0.591 m, k = {k} m"] = _fem_torsion(
            _with(case, I_polar_kgm=np.where(gap, m * k**2 + m * cg**2, ip)))
    out["root GJ 1.43e5 (Yeo's second station) inboard of 0.9 m"] = _fem_torsion(
        _with(case, GJ_Nm2=np.where(r < 0.9, 142910.795, gj)))
    out["GJ x 0.8"] = _fem_torsion(_with(case, GJ_Nm2=gj * 0.8))
    out["all inertia x 1.19"] = _fem_torsion(_with(case, I_polar_kgm=ip * 1.19))
    out["K_c x 0.5"] = _fem_torsion(dataclasses.replace(case, root=dataclasses.replace(
        case.root, control_stiffness_Nm_per_rad=0.5 * case.root.control_stiffness_Nm_per_rad)))
    out["+0.10 kg m^2 at the tip (last 0.16 m)"] = _fem_torsion(_with(case, I_polar_kgm=np.where(tip, ip + 0.1 / 0.1629, ip)))
    for j in (0.1, 0.2, 0.35):
        out[f"+{j} kg m^2 pitch inertia at the root"] = _fem_torsion(root_j(j))
    return out


@dataclass(frozen=True)
class RootHardwareEstimate:
    """Pitch inertia of the root hardware (cuff, horn fitting, damper bracket) from its geometry.

    The property table carries the hardware's mass (Davis 1981: 47.92 kg/m from the hinge, 0.381 m,
    to 0.818 m, where Yeo's blade data begin) but almost none of its pitch inertia (0.021-0.082 kg m:
    radii of gyration of 21-41 mm). Assumed: that mass lies on a thin-walled elliptical shell about
    the pitch axis, semi-axes a (chordwise) and b (thickness), polar radius of gyration
    k^2 = (a^2 + b^2) / 2. The dimensions come from the blade's own envelope: chord c = 0.527 m
    (20.76 in, Davis 1981) and thickness t = 0.095 c (SC1095, as for the I_flap/I_lag split):
    ``estimate`` a shell round the spar, a = c/4, b = t/2; ``bound`` a shell as wide as the blade,
    a = c/2, b = t/2 (no root fitting is wider than the blade it carries).
    """

    name: str
    semi_chord_m: float
    semi_thickness_m: float
    start_m: float = 0.3855     # outboard of the hinge/horn lump (Davis's 3.5 kg horn, already in the table)
    end_m: float = 0.8176       # the last Davis root station

    @property
    def gyration_m(self) -> float:
        return float(np.sqrt((self.semi_chord_m**2 + self.semi_thickness_m**2) / 2.0))


CHORD_M, THICKNESS_RATIO = 0.527, 0.095
ROOT_HARDWARE = (
    RootHardwareEstimate("estimate: shell round the spar (a = c/4)", CHORD_M / 4, THICKNESS_RATIO * CHORD_M / 2),
    RootHardwareEstimate("bound: shell as wide as the blade (a = c/2)", CHORD_M / 2, THICKNESS_RATIO * CHORD_M / 2),
)


def with_root_hardware(case: RotorCase, estimate: RootHardwareEstimate) -> tuple[RotorCase, float]:
    """The case with I_polar = m k^2 (+ m cg^2) between the estimate's radii, and the pitch inertia added [kg m^2]."""
    s = case.blade.sections
    r, ip, m, cg = (np.asarray(v) for v in (s.r_m, s.I_polar_kgm, s.mass_kg_per_m, s.cg_offset_m))
    region = (r > estimate.start_m) & (r < estimate.end_m)
    updated = np.where(region, np.maximum(ip, m * estimate.gyration_m**2 + m * cg**2), ip)
    added = float(np.trapezoid(updated - ip, r))
    return _with(case, I_polar_kgm=updated), added


def root_hardware_modes(case: RotorCase) -> dict:
    """All ten FEM modes [/rev, type] of the table and of each root-hardware estimate."""
    from rotor_exudyn.fem import build_model, modes, steady_state

    def ten(variant):
        model = build_model(variant)
        result = modes(model, steady_state(model, COLLECTIVE_DEG * DEG), 10)
        return [(round(float(p), 3), t) for p, t in zip(result.per_rev, result.types)]

    out = {"table": {"added_kgm2": 0.0, "gyration_m": None, "modes": ten(case)}}
    for estimate in ROOT_HARDWARE:
        variant, added = with_root_hardware(case, estimate)
        out[estimate.name] = {"added_kgm2": added, "gyration_m": estimate.gyration_m, "modes": ten(variant)}
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", type=Path, default=DEFAULT_CASE)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--no-fem", action="store_true", help="skip the FEM sensitivities")
    parser.add_argument("--root-hardware", action="store_true", help="only the root-hardware pitch-inertia estimate")
    args = parser.parse_args(argv)
    case = load_case(args.case)
    if args.root_hardware:
        for name, entry in root_hardware_modes(case).items():
            print(f"{name}: +{entry['added_kgm2']:.3f} kg m^2 pitch inertia; modes [/rev]: "
                  + ", ".join(f"{p:.3f} {t}" for p, t in entry["modes"]))
        return 0
    s, tip, omega = case.blade.sections, case.tip, case.rotor.omega_rad_s
    k_c = case.root.control_stiffness_Nm_per_rad
    theta = COLLECTIVE_DEG * DEG
    report: dict = {"table_2_torsion_per_rev": TABLE_2_TORSION}
    report["torsion_only"] = torsion_only_frequencies(s, tip, omega, k_c, theta).tolist()
    no_cg = dataclasses.replace(s, cg_offset_m=np.zeros(s.n_stations))
    report["torsion_only_no_cg_no_sweep"] = torsion_only_frequencies(no_cg, TipSweep(), omega, k_c, theta).tolist()
    means = span_means(s, tip)
    report["span_integrals"] = means
    # uniform GJ: the span mean outboard of the stiff root (r >= 0.25 R; 6.98e4-7.11e4 N m^2 there)
    r_fine = np.linspace(0.25 * case.rotor.radius_m, s.r_m[-1], 20001)
    gj_mid = float(np.mean(np.interp(r_fine, s.r_m, s.GJ_Nm2)))
    uniform = lambda gj: uniform_blade_torsion(gj, means["I_p_mean_kgm"], means["P_mean_kgm"], means["length_m"],
                                               k_c, omega, np.cos(2 * theta))
    report["uniform_blade"] = {"GJ_Nm2": gj_mid, "torsion_per_rev": uniform(gj_mid)}
    gj_fit = brentq(lambda gj: uniform(gj)[1] - TABLE_2_TORSION[1], 0.5 * gj_mid, 1.5 * gj_mid)
    report["uniform_blade_GJ_for_12.93"] = {"GJ_Nm2": gj_fit, "torsion_per_rev": uniform(gj_fit)}
    flat = lambda value: np.full(s.n_stations, value)
    report["torsion_only_GJ_uniform"] = torsion_only_frequencies(
        dataclasses.replace(s, GJ_Nm2=flat(gj_mid)), tip, omega, k_c, theta).tolist()
    if not args.no_fem:
        fem_case = dataclasses.replace(_with(case, cg_offset_m=np.zeros(s.n_stations)), tip=TipSweep())
        report["fem_no_cg_no_sweep"] = _fem_torsion(fem_case)
        report["fem_root_twist_over_peak"] = root_twist_ratios(case)
        report["fem"] = fem_sensitivities(case)
        report["fem_lag_torsion_veering"] = lag_torsion_veering(case)
    for key, value in report.items():
        print(f"{key}: {value}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
