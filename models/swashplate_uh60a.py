"""UH-60A swashplate-servo model: static control stiffness, servo loads vs swashplate mass,
natural frequencies, and the 7-DOF blade-swashplate trim of the servo displacements.

Problem
    A rigid swashplate (heave z, nose-up tilt alpha_x, roll-left tilt alpha_y) on three servo
    springs (forward, lateral, aft) carries four rotating pitch links. We compute

    1. the individual blade stiffness (root moment / root twist) around the azimuth for the
       collective, reactionless and cyclic static tests (paper Fig. 19), pitch link included;
    2. the periodic servo loads under the blade-1 pitch-link load phase-shifted to the four
       blades, for swashplate masses 0 (pure force transfer), 50, 75 and 85 kg (Fig. 20), with
       their 4, 8 and 12/rev harmonics;
    3. the swashplate natural frequencies against the paper's nine quoted values, after
       identifying the one unknown inertia parameter from them;
    4. the steady servo displacements that give the flights' root pitch controls in the 7-DOF
       model (four rigid torsion blades coupled to the swashplate, Fig. 22).

Source
    The seed paper, "Swashplate Dynamics" (eqs. 3-27, Figs. 18-22) and "Seven-Degree-of-Freedom
    Blade-Swashplate Coupled Model"; derivation and differences from the print in
    docs/swashplate.md.

Inputs (SI; provenance of every number in the files)
    data/uh60a/swashplate.toml: servo stiffnesses 1.5e7, 0.45e7, 0.58e7 N/m (paper), servo damping
    (estimated), servo radius r_s = r (estimated), mass 75 kg (paper), tilt gyration ratio kappa
    (identified); the pitch links from the rotor case it names, data/uh60a/blade.toml: stiffness
    2.745e6 N/m and root spring 1090 ft lb/deg (paper, giving the horn arm h = 0.1756 m), phase
    33 deg 56' (paper), foot radius r = 0.4142 m (estimated), Omega = 27 rad/s (paper).
    data/uh60a/synthetic_pitch_link_load_9017.csv: a SYNTHETIC pitch-link load (Fourier series,
    not flight data; the measured loads are not public).
    data/uh60a/c8534, c9017: the flight cases; their airloads (SYNTHETIC stand-ins, as their files
    say) give the root aerodynamic pitching moment of the 7-DOF trim, M(psi) = int m_qc dr (the
    quarter chord lies on the pitch axis in the UH-60A data: data/uh60a/README.md, "Blade").

Run: ``python -m rotor_exudyn.models.swashplate_uh60a --out DIR``.
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from rotor_exudyn import swashplate as sp
from rotor_exudyn.conventions import DEG, FT_LBF_PER_DEG
from rotor_exudyn.plots import figure_and_axes, figure_and_panels

DATA = Path(__file__).resolve().parent.parent / "data" / "uh60a"
PITCH_LINK_CSV = DATA / "synthetic_pitch_link_load_9017.csv"
FLIGHT_CASES = {"8534": DATA / "c8534" / "case.toml", "9017": DATA / "c9017" / "case.toml"}
MASSES_KG = (0.0, 50.0, 75.0, 85.0)
SERVO_HARMONICS = (4, 8, 12)
# Root pitch controls (theta_0, theta_1c, theta_1s) [deg] and the paper's servo displacements
# (y_f, y_l, y_a) [% R], paper "Introduction" and "Seven-Degree-of-Freedom ..." section.
FLIGHTS = {"8534": ((14.31, 4.5, -10.5), (0.3, 0.07, 0.3)), "9017": ((12.0, 7.0, -7.0), (0.3, 0.045, 0.25))}


def airload_root_moment(flight_case: Path, azimuth_points: int = 360):
    """Root aerodynamic pitching moment of a flight case's airloads, + nose up [N m], vs azimuth.

    M(psi) = int over the span of the pitching moment per unit span about the quarter chord, taken
    as the pitch axis. Returns ``sp.periodic_interpolant`` of it and the airloads' provenance text.
    """
    from rotor_exudyn.airloads import MOMENT, AirloadField, load_flight_case, span_quadrature

    flight = load_flight_case(flight_case)
    field = AirloadField.from_grid(flight.airloads, flight.spec.rotor, flight.spec.moment_axis)
    r, w = span_quadrature(field, flight.spec.rotor)
    psi_deg = np.arange(azimuth_points) * 360.0 / azimuth_points
    moment = np.array([w @ field.evaluate(r, np.radians(p))[MOMENT] for p in psi_deg])
    return sp.periodic_interpolant(psi_deg, moment), flight.airloads.provenance.text


@dataclass(frozen=True, eq=False)
class FrequencyTable:
    """Natural frequencies [per rev], rows = masses, columns = modes 1-3.

    Fields
    ------
    masses_kg : (3,) the paper's masses
    paper : quoted; paper_form : the paper's equations with the identified kappa
    derived : our equations (gyroscopic coupling of the rotating ring)
    with_pitch_links : paper form plus pitch links to rigid, fixed blades (hypothesis rejected)
    """

    masses_kg: tuple[float, ...]
    paper: np.ndarray
    paper_form: np.ndarray
    derived: np.ndarray
    with_pitch_links: np.ndarray


@dataclass(frozen=True, eq=False)
class FlightTrim:
    """7-DOF trim of one flight under the root moment of its airloads."""

    flight: str
    trim: sp.TrimResult
    paper_percent_R: tuple[float, float, float]
    moment_provenance: str


@dataclass(frozen=True, eq=False)
class Result:
    """Everything the script computes (SI inside)."""

    params: sp.SwashplateParameters
    static: tuple[sp.StaticResponse, ...]
    pitch_link_provenance: str | None
    servo_loads: tuple[sp.ServoLoadSolution, ...]
    identification_paper_form: sp.GyrationFit
    identification_derived: sp.GyrationFit
    frequencies: FrequencyTable
    trims: tuple[FlightTrim, ...]


def frequency_table(params: sp.SwashplateParameters) -> FrequencyTable:
    masses = tuple(sp.PAPER_FREQUENCIES_PER_REV)

    def table(rotation_terms: sp.RotationTerms, with_pitch_links: bool = False) -> np.ndarray:
        return np.array([sp.natural_frequencies_per_rev(sp.build_dynamics(params, m, rotation_terms, with_pitch_links))
                         for m in masses])

    return FrequencyTable(masses, np.array([sp.PAPER_FREQUENCIES_PER_REV[m] for m in masses]),
                          table(sp.RotationTerms.PAPER), table(sp.RotationTerms.GYROSCOPIC),
                          table(sp.RotationTerms.PAPER, with_pitch_links=True))


def run(parameters: Path = sp.DEFAULT_PARAMETERS, pitch_link_csv: Path = PITCH_LINK_CSV, masses_kg=MASSES_KG,
        n_points: int = 91) -> Result:
    """Static cases, servo loads for each mass, frequency identification and table, 7-DOF trims."""
    params = sp.load_parameters(parameters)
    psi = np.arange(0.0, 360.0, 2.0) * DEG
    static = tuple(sp.static_response(case, psi, params) for case in sp.STATIC_CASES)
    table = sp.load_pitch_link_loads(pitch_link_csv)
    loads = tuple(sp.solve_servo_loads(sp.build_dynamics(params, m), params, table.load_N) for m in masses_kg)
    model = sp.build_coupled_model(params)
    trims = []
    for name, (target, paper) in FLIGHTS.items():
        moment, provenance = airload_root_moment(FLIGHT_CASES[name])
        trims.append(FlightTrim(name, sp.trim_servo_extensions(model, np.array(target) * DEG, moment, n_points), paper, provenance))
    trims = tuple(trims)
    return Result(params, static, table.provenance, loads, sp.identify_gyration_ratio(params, "paper"),
                  sp.identify_gyration_ratio(params, "gyroscopic"), frequency_table(params), trims)


# --- report -----------------------------------------------------------------------------------------

def report(result: Result) -> None:
    """Print the identification, the frequency table, static stiffness and trim results."""
    p = result.params
    print(f"horn arm h = {p.pitch_horn_arm_m:.4f} m, Tischenko mass = {p.tischenko_mass_kg:.1f} kg, "
          f"rigid-blade torsion inertia = {p.blade_torsion_inertia_kgm2():.3f} kg m^2")
    for fit in (result.identification_paper_form, result.identification_derived):
        print(f"identified kappa ({fit.rotation_terms} form) = {fit.gyration_ratio:.4f}, "
              f"max error {100 * fit.max_relative_error:.2f} %")
    f = result.frequencies
    print("mass [kg] | paper [/rev] | paper form, TOML kappa | derived (gyroscopic) | + pitch links")
    for i, m in enumerate(f.masses_kg):
        row = [" ".join(f"{v:6.2f}" for v in table[i]) for table in (f.paper, f.paper_form, f.derived, f.with_pitch_links)]
        print(f"{m:8.0f}  | " + " | ".join(row))
    for response in result.static:
        stiffness = response.stiffness_Nm_per_rad / FT_LBF_PER_DEG
        print(f"{response.case.name:17s}: stiffness {stiffness.min():7.1f} - {stiffness.max():7.1f} ft lb/deg "
              f"(max at {np.degrees(response.blade_azimuth_rad[np.argmax(stiffness)]):5.1f} deg), "
              f"max |servo deflection| {np.abs(response.servo_deflection_m).max():.2e} m")
    print("servo-load harmonics (SYNTHETIC pitch-link load) [N]: mass, (R_f, R_l, R_a) at 4/8/12 per rev")
    for solution in result.servo_loads:
        amplitudes = [" ".join(f"{h.amplitude[n]:6.0f}" for n in SERVO_HARMONICS) for h in solution.servo_harmonics(16)]
        print(f"  {solution.mass_kg:4.0f} kg: " + " | ".join(amplitudes))
    for flight in result.trims:
        y = flight.trim.servo_extension_m
        print(f"trim {flight.flight} (moment of the SYNTHETIC flight-case airloads): y = {np.round(y, 4)} m = {np.round(100 * y / p.rotor_radius_m, 3)} %R "
              f"(paper {flight.paper_percent_R} %R); achieved {np.round(np.degrees(flight.trim.achieved_rad), 3)} deg")


# --- plots -----------------------------------------------------------------------------------------

def plot_static_stiffness(result: Result, axes=None) -> Figure:
    """Blade stiffness vs the measured blade's azimuth for the three static tests (Fig. 19)."""
    figure, axes = figure_and_panels(axes, 3, (13, 4), layout=None, sharey=True)
    groups = (("collective",), ("reactionless",), ("cyclic loading 1", "cyclic loading 2"))
    for ax, names in zip(axes, groups):
        for response in result.static:
            if response.case.name in names:
                order = np.argsort(response.blade_azimuth_rad)
                style = "--" if response.case.name.endswith("2") else "-"
                ax.plot(np.degrees(response.blade_azimuth_rad[order]),
                        response.stiffness_Nm_per_rad[order] / FT_LBF_PER_DEG, style, label=response.case.name)
        ax.axhline(result.params.root_spring_Nm_per_rad / FT_LBF_PER_DEG, color="0.6", lw=0.8, label="pitch link alone")
        ax.set_xlabel("azimuth of the loaded blade [deg]")
        ax.set_xticks(range(0, 361, 90))
        ax.set_title(" / ".join(names))
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.18), ncols=3)
    axes[0].set_ylabel("blade stiffness [ft lb/deg]")
    figure.suptitle("UH-60A individual blade stiffness, servos + pitch link (model)")
    figure.tight_layout()
    return figure


def plot_servo_loads(result: Result, axes=None) -> Figure:
    """Massless servo-load waveforms and the 4/8/12/rev harmonics vs mass (Fig. 20)."""
    figure, axes = figure_and_panels(axes, 2, (12, 4.5), layout=None)
    massless = result.servo_loads[0]
    for s, name in enumerate(sp.SERVOS):
        load = massless.servo_loads_N[:, s] / 1e3
        axes[0].plot(np.degrees(massless.psi_rad), load, label=f"{name}, steady {load.mean():.2f} kN")
    axes[0].set_xlabel("azimuth psi [deg]")
    axes[0].set_ylabel("servo load, + tension [kN]")
    axes[0].set_title(f"servo loads, {massless.mass_kg:g} kg (SYNTHETIC pitch-link load)")
    axes[0].legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncols=3)
    width = 0.8 / len(result.servo_loads)
    labels = [f"{name[0].upper()} {n}/rev" for name in sp.SERVOS for n in SERVO_HARMONICS]
    for i, solution in enumerate(result.servo_loads):
        amplitudes = [h.amplitude[n] / 1e3 for h in solution.servo_harmonics(16) for n in SERVO_HARMONICS]
        axes[1].bar(np.arange(len(labels)) + i * width, amplitudes, width, label=f"{solution.mass_kg:g} kg")
    axes[1].set_xticks(np.arange(len(labels)) + 0.4 - width / 2, labels, rotation=45)
    axes[1].set_ylabel("harmonic amplitude [kN]")
    axes[1].set_title("harmonics vs swashplate mass (SYNTHETIC pitch-link load)")
    axes[1].legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.3), ncols=4)
    figure.tight_layout()
    return figure


def plot_frequency_table(result: Result, ax=None) -> Figure:
    """The nine quoted frequencies beside ours, as a table figure."""
    f = result.frequencies
    figure, ax = figure_and_axes(ax, (10, 2.4), layout=None)
    ax.axis("off")
    rows = [[f"{m:g}"] + [f"{f.paper[i, k]:g} / {f.paper_form[i, k]:.2f} / {f.derived[i, k]:.2f}" for k in range(3)]
            for i, m in enumerate(f.masses_kg)]
    ax.table(cellText=rows, colLabels=["mass [kg]", "mode 1 [/rev]", "mode 2 [/rev]", "mode 3 [/rev]"], loc="center")
    ax.set_title(f"swashplate natural frequencies: paper / paper form (kappa = {result.params.gyration_ratio:.4f}) / "
                 "derived gyroscopic form", fontsize=9)
    figure.tight_layout()
    return figure


def plot_trim(result: Result, ax=None) -> Figure:
    """Blade-1 root pitch over the revolution with the trimmed servo extensions."""
    figure, ax = figure_and_axes(ax, (7, 4.5), layout=None)
    for flight in result.trims:
        solution = flight.trim.solution
        target = np.radians(FLIGHTS[flight.flight][0])
        ideal = target[0] + target[1] * np.cos(solution.psi_rad) + target[2] * np.sin(solution.psi_rad)
        line, = ax.plot(np.degrees(solution.psi_rad), np.degrees(solution.root_pitch_rad[:, 0]), label=f"{flight.flight} 7-DOF")
        ax.plot(np.degrees(solution.psi_rad), np.degrees(ideal), ":", color=line.get_color(),
                label=f"{flight.flight} target controls")
    ax.set_xlabel("azimuth psi [deg]")
    ax.set_ylabel("blade-1 root pitch [deg]")
    ax.set_title("7-DOF root pitch with trimmed servos (moment of the SYNTHETIC flight-case airloads)")
    ax.legend(fontsize=8)
    figure.tight_layout()
    return figure


def write_plots(result: Result, out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, plot in (("swashplate_static_stiffness", plot_static_stiffness), ("swashplate_servo_loads", plot_servo_loads),
                       ("swashplate_frequencies", plot_frequency_table), ("swashplate_trim", plot_trim)):
        figure = plot(result)
        path = out / f"{name}.png"
        figure.savefig(path, dpi=120)
        paths.append(path)
    return paths


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/swashplate"), help="folder for plots")
    arguments = parser.parse_args()
    outcome = run()
    report(outcome)
    for written in write_plots(outcome, arguments.out):
        print(f"wrote {written}")
