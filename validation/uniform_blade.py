"""Synthetic uniform-blade cases (TOML + CSV written into a folder) for the classical-FEM tests and
the rotating-beam validation."""
from __future__ import annotations

from pathlib import Path

COLUMNS = "r_m,mass_kg_per_m,EI_flap_Nm2,EI_lag_Nm2,GJ_Nm2,EA_N,twist_deg,cg_offset_m,tc_offset_m,I_flap_kgm,I_lag_kgm,I_polar_kgm"


def uniform_case(folder: Path, *, r0=0.0, length=6.0, mass=10.0, ei_flap=2.0e5, ei_lag=4.0e6, gj=1.0e5, ea=1.0e8,
                 twist_root_deg=0.0, twist_tip_deg=0.0, cg=0.0, tc=0.0, i_flap=0.0, i_lag=0.0, i_polar=0.1,
                 omega=0.0, root="hingeless", elements=20, precone_deg=0.0, root_table: str = "",
                 tip_table: str = "", name="case") -> Path:
    """A uniform blade from r0 to r0 + length (synthetic numbers); returns the TOML path."""
    folder.mkdir(parents=True, exist_ok=True)
    rows = [COLUMNS]
    for r, twist in ((r0, twist_root_deg), (r0 + length, twist_tip_deg)):
        rows.append(",".join(str(v) for v in (r, mass, ei_flap, ei_lag, gj, ea, twist, cg, tc, i_flap, i_lag, i_polar)))
    (folder / f"{name}.csv").write_text("# synthetic uniform test blade\n" + "\n".join(rows) + "\n")
    toml = f"""[rotor]
name = "{name}"
blades = 1
radius_m = {r0 + length}
omega_rad_s = {omega}
root = "{root}"
hinge_offset_m = {r0 if root == "articulated" else 0.0}
precone_deg = {precone_deg}

[blade]
properties = "{name}.csv"
elements = {elements}
{root_table}
{tip_table}
"""
    path = folder / f"{name}.toml"
    path.write_text(toml)
    return path
