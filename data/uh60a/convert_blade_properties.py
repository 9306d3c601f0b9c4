"""Build ``blade_properties.csv`` (SI, docs/input_files.md) from the public UH-60A property tables.

Sources (data/uh60a/sources/, copied from the shared reference data; see its README):

* Yeo's UH-60A property file (US Army AFDD; as used in a Dymore UH-60A blade model, W. Garre, TUM,
  2017, found in the SONATA project): EA, EI_flap, EI_lag, GJ, mass, polar inertia I11 and c.g.
  offset at 46 stations from r = 0.818 m to the tip. This is the primary set (data/uh60a/README.md,
  section "Blade", says why).
* Davis, S. J., "Predesign Study for a Modern 4-Bladed Rotor for the RSRA", NASA CR-166155, 1981
  (stepwise tables, as tabulated in SONATA): the hinge-to-0.818 m root region, which Yeo's file does
  not cover, the built-in twist, and the quarter-chord line that gives the tip sweep.

Run from the repository root:  python data/uh60a/convert_blade_properties.py [--source DIR]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

MM = 1e-3
R_HINGE_M = 0.381            # flap/lag hinge, 4.66 % R; first station of the beam
R_TIP_M = 8.178              # rotor radius 26.83 ft
YEO_ROOT_M = 0.81786984      # Yeo's s = 0 lies at r = 8.178 - 7.36082856 m (his span is s = 0..7.36083 m)
STEP_WIDTH_M = 1e-3          # a step of a stepwise Davis table becomes a linear ramp over 1 mm
MERGE_M = 1.5e-3             # Davis jumps of different tables closer than this are put at one radius
SWEEP_START_M = 7.60554      # Davis quarter-chord line turns aft here ...
SWEEP_TIP_OFFSET_M = -0.19579  # ... and lies this far aft of the straight line at the tip
THICKNESS_RATIO = 0.095      # SC1095 / SC1094R8 aerofoils: I_flap / I_lag ~ (t/c)^2 for a thin section
HINGE_GAP_MASS_KG_PER_M = 1e-3  # Davis: zero mass from the hinge (381 mm) to 382.9 mm; the CSV needs m > 0
ROOT_LUMP_M = (0.3829, 0.3855)  # Davis 1338 kg/m lump (hinge/horn fitting); cg.dat's 184.2 mm belongs to it

DAVIS_STEPWISE = {
    "mass_kg_per_m": "mass.dat",
    "EI_flap_Nm2": "flapping_stiffness.dat",
    "EI_lag_Nm2": "edgewise_stiffness2.dat",
    "GJ_Nm2": "torsional_stiffness.dat",
    "I_cg_kgm": "torsional_inertia.dat",
}
COLUMNS = ["r_m", "mass_kg_per_m", "EI_flap_Nm2", "EI_lag_Nm2", "GJ_Nm2", "EA_N", "twist_deg",
           "cg_offset_m", "I_flap_kgm", "I_lag_kgm", "I_polar_kgm"]


def read_dat(path: Path) -> np.ndarray:
    """Two-column numeric table (mm or m, value), comments '#' skipped; radius converted mm -> m."""
    rows = [[float(f) for f in line.replace(",", " ").split()[:2]]
            for line in path.read_text().splitlines() if line.strip() and not line.lstrip().startswith("#")]
    table = np.array(rows)
    table[:, 0] *= MM
    return table


def segments(table: np.ndarray) -> list[tuple[float, float, float]]:
    """(r_a, r_b, value) pieces of a stepwise table written as pairs of points of equal value."""
    return [(r_a, r_b, f_a) for (r_a, f_a), (r_b, f_b) in zip(table[:-1], table[1:])
            if r_b > r_a and np.isclose(f_a, f_b, rtol=1e-9, atol=0.0)]


def merged_jumps(tables, low: float, high: float) -> np.ndarray:
    """Breakpoints of all stepwise tables inside (low, high), merged when closer than MERGE_M."""
    radii = sorted({r for segs in tables for seg in segs for r in seg[:2]})
    groups: list[list[float]] = []
    for r in radii:
        if groups and r - groups[-1][-1] < MERGE_M:
            groups[-1].append(r)
        else:
            groups.append([r])
    centres = np.array([np.mean(g) for g in groups])
    return centres[(centres > low + STEP_WIDTH_M) & (centres < high - STEP_WIDTH_M)]


def stepwise_value(segs, r: float, jumps: np.ndarray, gap_value: float | None = None) -> float:
    """Value of a stepwise table at r (breakpoints snapped to the merged jumps). Zero pieces (the
    1.9 mm hinge gap, zero inertia inboard of 0.59 m) take ``gap_value``, or the first nonzero value."""
    def snap(x):
        near = jumps[np.abs(jumps - x) < MERGE_M]
        return float(near[0]) if near.size else x
    pieces = [(snap(a), snap(b), f) for a, b, f in segs if f > 0.0]
    for a, b, f in pieces:
        if a <= r <= b:
            return f
    if r < pieces[0][0]:
        return pieces[0][2] if gap_value is None else gap_value
    return pieces[-1][2]


def sweep_offset_m(r: np.ndarray) -> np.ndarray:
    """Chordwise position of the swept quarter-chord line relative to the straight one (aft < 0)."""
    tan_sweep = -SWEEP_TIP_OFFSET_M / (R_TIP_M - SWEEP_START_M)
    return -np.clip(r - SWEEP_START_M, 0.0, None) * tan_sweep


def davis_root_rows(davis: Path, yeo_ea_root: float) -> np.ndarray:
    """Stations from the hinge to just inboard of Yeo's first station, from the Davis tables."""
    tables = {name: segments(read_dat(davis / f)) for name, f in DAVIS_STEPWISE.items()}
    end = YEO_ROOT_M - 0.5 * STEP_WIDTH_M
    jumps = merged_jumps(tables.values(), R_HINGE_M, end)
    half = 0.5 * STEP_WIDTH_M
    r = np.unique(np.concatenate([[R_HINGE_M, end], jumps - half, jumps + half]))
    # The hinge gap keeps (almost) no mass, so the 1338 kg/m lump keeps its 3.5 kg; the CSV needs m > 0.
    gap = {"mass_kg_per_m": HINGE_GAP_MASS_KG_PER_M}
    value = {name: np.array([stepwise_value(segs, x, jumps, gap.get(name)) for x in r]) for name, segs in tables.items()}
    cg = read_dat(davis / "cg.dat")
    lump = (cg[:, 0] > ROOT_LUMP_M[0]) & (cg[:, 0] < ROOT_LUMP_M[1])
    cg_m = np.interp(r, cg[~lump, 0], cg[~lump, 1]) * MM
    cg_m[(r > ROOT_LUMP_M[0]) & (r < ROOT_LUMP_M[1])] = cg[lump, 1][0] * MM
    return assemble(r, value["mass_kg_per_m"], value["EI_flap_Nm2"], value["EI_lag_Nm2"], value["GJ_Nm2"],
                    np.full_like(r, yeo_ea_root), cg_m, value["I_cg_kgm"])


def yeo_rows(yeo_csv: Path) -> np.ndarray:
    yeo = np.genfromtxt(yeo_csv, delimiter=",", names=True)
    r = yeo["s_m"] + YEO_ROOT_M
    r[-1] = R_TIP_M  # 8.17869840 m: round-off of the tip station
    mass = yeo["m_kg_per_m"]
    # Yeo's I11 is about the reference (elastic) axis: I11 = Davis's c.g. inertia + m xcg^2 (0.1459 =
    # 0.1413 + 10.27 * 0.0209^2 at mid-span); xcg includes the swept tip, like Davis's cg.dat.
    i_cg = yeo["I11"] - mass * yeo["xcg_m"] ** 2
    return assemble(r, mass, yeo["EI22_Nm2"], yeo["EI33_Nm2"], yeo["GJ_Nm2"], yeo["EA_N"], yeo["xcg_m"], i_cg)


def assemble(r, mass, ei_flap, ei_lag, gj, ea, cg_straight_m, i_cg) -> np.ndarray:
    """Rows in COLUMNS order (twist filled in later). The CSV's c.g. is measured from the swept
    elastic axis (the FEM adds the sweep from [tip]); I_polar is about the elastic axis."""
    cg = cg_straight_m - sweep_offset_m(r)
    i_flap = THICKNESS_RATIO**2 / (1.0 + THICKNESS_RATIO**2) * i_cg
    return np.column_stack([r, mass, ei_flap, ei_lag, gj, ea, np.zeros_like(r), cg, i_flap, i_cg - i_flap,
                            i_cg + mass * cg**2])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    here = Path(__file__).resolve().parent
    parser.add_argument("--source", type=Path, default=here / "sources")
    parser.add_argument("--out", type=Path, default=here / "blade_properties.csv")
    args = parser.parse_args()
    davis = args.source / "uh60a_davis1981"
    outboard = yeo_rows(args.source / "uh60a_yeo_section_properties.csv")
    rows = np.vstack([davis_root_rows(davis, outboard[0, 5]), outboard])
    twist = read_dat(davis / "twist.dat")
    rows[:, 6] = np.interp(rows[:, 0], twist[:, 0], twist[:, 1])  # held at 9.80 deg inboard of 1.22 m
    header = (
        "# UH-60A blade. Published model data: Yeo's UH-60A property file (US Army AFDD; Dymore model of\n"
        "# W. Garre, TUM, 2017, via the SONATA project) from r = 0.818 m to the tip; published design data,\n"
        "# Davis 1981 NASA CR-166155 (via SONATA), for the hinge-to-0.818 m root, the twist and the sweep.\n"
        "# Converted by data/uh60a/convert_blade_properties.py (data/uh60a/README.md, 'Blade'): SI; Davis steps\n"
        "# as 1 mm ramps centred on each breakpoint; reference line = straight elastic axis = pitch axis =\n"
        "# quarter chord; cg_offset_m from the swept elastic axis (the FEM adds the [tip] sweep);\n"
        "# I_polar_kgm about the elastic axis; I_flap/I_lag split estimated from t/c = 0.095.\n")
    lines = [header + ",".join(COLUMNS)] + [",".join(f"{v:.8g}" for v in row) for row in rows]
    args.out.write_text("\n".join(lines) + "\n")
    mass = np.trapezoid(rows[:, 1], rows[:, 0])
    print(f"wrote {args.out}: {len(rows)} stations, blade mass {mass:.2f} kg")


if __name__ == "__main__":
    main()
