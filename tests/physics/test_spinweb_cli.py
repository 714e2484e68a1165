"""``workbench simulate``: JSON summary, CSV columns, overrides, and one-line errors."""

import json
import math

import pandas as pd
import pytest
from typer.testing import CliRunner

from workbench.cli import app
from workbench.spinweb.case import load_case

CASES = "problems/cases"
runner = CliRunner()


def _invoke(*args):
    return runner.invoke(app, ["simulate", *args])


def test_json_summary_of_the_mk_case_matches_the_library_run():
    out = _invoke(f"{CASES}/web-mk.toml", "--law", "mk", "--t-end", "60", "--json")
    assert out.exit_code == 0, out.output
    summary = json.loads(out.stdout)
    keys = {
        "status",
        "t_end",
        "omega_min",
        "omega_final",
        "alpha_final",
        "torque_peak",
        "power_peak",
        "angular_momentum_final",
        "events",
    }
    assert keys <= set(summary)
    assert summary["status"] == "ok" and summary["t_end"] == pytest.approx(60.0)
    reference = load_case(f"{CASES}/web-mk.toml", settings={"t_end": 60.0}).run()
    assert summary["omega_final"] == pytest.approx(reference.omega[-1], rel=1e-12)
    assert summary["events"][0]["regime"] == "straight"
    assert summary["events"][0]["t"] == pytest.approx(reference.straight_time, rel=1e-12)


def test_set_overrides_law_and_parameters(tmp_path):
    csv = tmp_path / "run.csv"
    out = _invoke(
        f"{CASES}/web-free.toml",
        "--law",
        "mk-modified",
        "--set",
        "torque_max=4000",
        "--set",
        "parameters.web_mass=100",
        "--t-end",
        "30",
        "--csv",
        str(csv),
        "--json",
    )
    assert out.exit_code == 0, out.output
    summary = json.loads(out.stdout)
    omega_f = 3 * math.pi / 10
    assert summary["law"] == "mk-modified"
    assert summary["law_parameters"] == {"torque_max": 4000.0, "omega_f": pytest.approx(omega_f)}
    frame = pd.read_csv(csv)
    assert list(frame.columns) == ["t", "omega", "alpha", "alpha_dot", "torque", "L", "regime"]
    expected = (4000 * (1 - frame["omega"] / omega_f)).clip(lower=0)
    assert (frame["torque"] - expected).abs().max() < 1e-9
    assert set(frame["regime"]) <= {"coiled_clockwise", "straight", "coiled_counterclockwise"}
    assert frame["L"].max() == pytest.approx(45.0520, abs=5e-5)


def test_yoyo_case_stops_at_the_despin_length():
    out = _invoke(f"{CASES}/yoyo.toml", "--json")
    summary = json.loads(out.stdout)
    assert summary["status"] == "hub_reversed"
    c = 1 + 1984.5 / (4 * 6.3**2)
    assert summary["t_end"] == pytest.approx(math.sqrt(c) / (2 * math.pi / 5), rel=1e-8)


@pytest.mark.parametrize(
    ("args", "text"),
    [
        (["--law", "mk-turbo"], "law.name: unknown law 'mk-turbo'"),
        (["--law", "mk", "--set", "torque_max=1", "--set", "gain=2"], "--set gain"),
        (["--set", "law.gain=2"], "law.gain: unknown parameter"),
        (["--set", "web_mass=-3"], "[parameters].web_mass"),
        (["--set", "initial_length=60"], "[parameters].initial_length"),
        (["--set", "oops"], "expected KEY=VALUE"),
    ],
)
def test_bad_input_exits_2_with_one_line(args, text):
    out = _invoke(f"{CASES}/web-free.toml", *args)
    assert out.exit_code == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and text in lines[0]


def test_missing_case_file_is_an_input_error(tmp_path):
    out = _invoke(str(tmp_path / "nope.toml"))
    assert out.exit_code == 2 and "file not found" in out.stderr


def test_divergence_exits_1_with_a_status():
    out = _invoke(f"{CASES}/web-free.toml", "--law", "constant", "--set", "value=5e7", "--json")
    assert out.exit_code == 1
    summary = json.loads(out.stdout)
    assert summary["status"] == "diverged" and summary["t_end"] < 300
