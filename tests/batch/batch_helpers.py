"""Sweep files for the batch tests over the MK-law case (short simulate points)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MK_CASE = ROOT / "problems" / "cases" / "web-mk.toml"


def write_sweep(folder: Path, name: str, body: str, case: Path = MK_CASE) -> Path:
    path = folder / f"{name}.toml"
    path.write_text(f'name = "{name}"\ncase = "{case}"\n{body}')
    return path


#: 4 deployment windows × 5 M̂ = 20 short simulate points (tens of ms each).
TWENTY_POINTS = """
command = "simulate"
[[axis]]
parameter = "simulation.t_end"
values = [10.0, 15.0, 20.0, 25.0]
[[axis]]
parameter = "law.torque_max"
start = 2000.0
stop = 4000.0
num = 5
"""
