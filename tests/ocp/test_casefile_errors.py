"""Bad case files give one-line errors naming the file and the field (never a traceback)."""

import subprocess
import sys
from pathlib import Path

import pytest

from workbench.errors import InputError
from workbench.spinweb.case import load_case

BRACHISTOCHRONE = (
    Path(__file__).resolve().parents[2] / "problems" / "benchmarks" / "brachistochrone.toml"
).read_text()


def _write(tmp_path, text: str) -> Path:
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (
            ("v*sin(theta)", "v*sinn(theta)"),
            ["phase descent.dynamics.x", "unknown function 'sinn'"],
        ),
        (("v*sin(theta)", "w*sin(theta)"), ["phase descent.dynamics.x", "unknown name 'w'"]),
        (('y = "-v*cos(theta)"\n', ""), ["phase descent.dynamics", "state 'y' has no dynamics"]),
        (
            ("lower = 1e-4, upper = 3.14", "lower = 4.0, upper = 3.14"),
            ["controls.theta", "exceeds upper"],
        ),
        (  # an infinite lower bound: IPOPT crashed on the NLP it made
            ("lower = 1e-4, upper = 3.14", "lower = 1e999, upper = 1e999"),
            ["controls.theta", "no value meets it"],
        ),
        (("g = 9.80665", "g = nan"), ["constants.g", "NaN"]),
        (("upper = 10.0, guess", "upper = nan, guess"), ["final_time.upper", "NaN"]),
        (("segments = 4", "segmets = 4"), ["segmets", "extra"]),
        (("v*sin(theta)", "__import__('os').system('ls')"), ["dynamics.x", "only plain calls"]),
        (("v*sin(theta)", "v.real"), ["dynamics.x", "'Attribute' is not allowed"]),
        (
            ('mayer = "final_time(descent)"', 'mayer = "final(z)"'),
            ["objective.mayer", "unknown state 'z'"],
        ),
        (("[phase.dynamics]", "[phase.dynamics\n"), ["not valid TOML"]),
        (
            ("reference_tol = 1e-8", "tolerance = 1e-8"),
            ["reference.tolerance", "now reference_tol"],
        ),
        (("mesh_tol = 1e-8", "mesh_tol = -1.0"), ["solver.mesh_tol", "greater than 0", "-1.0"]),
    ],
)
def test_bad_input_names_file_and_field(tmp_path, edit, expected):
    old, new = edit
    assert old in BRACHISTOCHRONE
    path = _write(tmp_path, BRACHISTOCHRONE.replace(old, new, 1))
    with pytest.raises(InputError) as info:
        load_case(path)
    message = str(info.value)
    assert "\n" not in message
    assert str(path) in message
    for fragment in expected:
        assert fragment in message


def test_cli_reports_bad_input_in_one_line_with_exit_code_2(tmp_path):
    path = _write(tmp_path, BRACHISTOCHRONE.replace("v*sin(theta)", "v*sin(thta)"))
    run = subprocess.run(
        [sys.executable, "-m", "workbench", "solve", str(path), "--json", "--quiet"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 2
    assert run.stdout == ""
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "unknown name 'thta'" in lines[0]


def test_infeasible_problem_is_a_result_not_a_traceback(tmp_path):
    """y must fall 5 m but the final time is capped far too short for gravity to do it."""
    path = _write(
        tmp_path, BRACHISTOCHRONE.replace("upper = 10.0, guess = 2.0", "upper = 0.2, guess = 0.15")
    )
    run = subprocess.run(
        [sys.executable, "-m", "workbench", "solve", str(path), "--json", "--quiet"],
        capture_output=True,
        text=True,
        check=False,
    )
    import json

    result = json.loads(run.stdout)
    assert run.returncode == 1
    assert result["status"] in {"infeasible", "not_converged"}
    assert result["message"]
