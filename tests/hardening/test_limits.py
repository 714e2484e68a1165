"""Issue 16, item 2: no size hangs the CLI or kills the server.  The schema limits of
workbench/limits.py name the field and the limit; the NLP's memory is estimated before anything
is built; a solve has a finite time budget; the dashboard validates within a time and memory
budget, off the request thread."""

from __future__ import annotations

import copy

import pytest
from hostile import (
    BRACHISTOCHRONE,
    WEB_CASE1,
    YOYO,
    assert_one_line_error,
    cli,
    replaced,
    toml_text,
)

from app.validation import validate_bounded
from workbench.errors import InputError
from workbench.limits import (
    MAX_FE_NODES,
    MAX_NODES_PER_SEGMENT,
    MAX_SAMPLES,
    MAX_SEGMENTS,
    MAX_SWEEP_POINTS,
    MAX_TOTAL_NODES,
)
from workbench.ocp.model import Mesh
from workbench.ps.mesh_solve import check_nlp_size
from workbench.spinweb.case import load_case
from workbench.store import open_store
from workbench.tomlfile import read_toml

BASE = read_toml(BRACHISTOCHRONE)


@pytest.mark.parametrize(
    ("field", "value", "limit"),
    [
        ("nodes", 100_000, MAX_NODES_PER_SEGMENT),
        ("segments", 10**9, MAX_SEGMENTS),
    ],
)
def test_a_huge_mesh_is_refused_at_once_naming_the_limit(tmp_path, field, value, limit):
    case = tmp_path / "case.toml"
    case.write_text(toml_text(replaced(BASE, ("phase", 0, field), value)))
    store = f"sqlite:///{tmp_path / 'runs.db'}"
    result, seconds = cli("solve", str(case), "--db", store)
    assert_one_line_error(result, 2, field, str(limit))
    assert seconds < 30 and open_store(store).count() == 0


def test_the_whole_initial_mesh_is_limited():
    data = copy.deepcopy(BASE)
    data["phase"][0].update(segments=MAX_SEGMENTS, nodes=MAX_NODES_PER_SEGMENT)
    with pytest.raises(InputError, match=f"limit of {MAX_TOTAL_NODES}"):
        load_case(data, "case")


def test_the_nlp_memory_is_estimated_before_anything_is_built():
    problem = load_case(BASE, "case").problem
    big = {"descent": Mesh.uniform(190, 100)}  # 18,811 nodes: within the node limit
    with pytest.raises(InputError, match="GiB, above the limit"):
        check_nlp_size(problem, big)
    check_nlp_size(problem)  # the case's own mesh is small


def test_web_mesh_from_a_dashboard_form_value_is_refused():
    data = read_toml(WEB_CASE1)
    data["ocp"]["coil_off_mesh"] = {**data["ocp"].get("coil_off_mesh", {}), "segments": 1e9}
    with pytest.raises(InputError, match=str(MAX_SEGMENTS)) as error:
        load_case(data, "case")
    assert "coil_off_mesh.segments" in str(error.value)


def test_an_fe_mesh_beyond_the_node_limit_is_refused():
    data = read_toml(BRACHISTOCHRONE.parents[1] / "cases" / "fe-arms.toml")
    data["fe"]["mesh_width"] = 0.05
    with pytest.raises(InputError, match=f"limit of {MAX_FE_NODES}") as error:
        load_case(data, "case")
    assert "[fe].mesh_width" in str(error.value)


def test_a_sweep_beyond_the_point_limit_is_refused(tmp_path):
    from workbench.batch.sweep import load_sweep

    (tmp_path / "base.toml").write_text(toml_text(BASE))
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(
        'command = "solve"\ncase = "base.toml"\n[[axis]]\nparameter = "constants.g"\n'
        f"start = 1.0\nstop = 2.0\nnum = {10 * MAX_SWEEP_POINTS}\n"
    )
    with pytest.raises(InputError, match=str(MAX_SWEEP_POINTS)):
        load_sweep(sweep)


def test_robustness_samples_are_limited():
    from workbench.jobs import run_job

    record = run_job("robust", WEB_CASE1, {"samples": 10 * MAX_SAMPLES})
    assert record.status == "invalid" and str(MAX_SAMPLES) in record.message


def test_a_solve_past_its_time_budget_ends_not_converged_naming_it(tmp_path):
    result, _ = cli("solve", str(BRACHISTOCHRONE), "--no-store", "--max-seconds", "0.01")
    assert result.exit_code == 1, result.stderr
    assert "not_converged" in result.stdout and "time budget of 0.01 s" in result.stdout


def test_dashboard_validation_has_a_time_and_a_memory_budget():
    data = read_toml(WEB_CASE1)  # valid; building it simulates the first guess (about 1 s)
    assert validate_bounded(data) is None
    slow = validate_bounded(data, seconds=0.05)
    assert slow is not None and "longer than 0.05 s" in str(slow)
    table = read_toml(YOYO)
    samples = [float(i) for i in range(10**6)]  # about 100 MB once read into the law
    table["law"] = {"name": "tabulated", "times": samples, "torques": [0.0] * len(samples)}
    starved = validate_bounded(table, memory=16 * 2**20)
    assert starved is not None and "needs more than 16 MiB" in str(starved)


def test_while_a_case_is_validated_the_page_says_validating(dashboard):
    import json

    client = dashboard[0].server.test_client()
    dependencies = json.loads(client.get("/_dash-dependencies").data)
    validating = [d for d in dependencies if "case-status.children" in d["output"]]
    assert len(validating) == 2  # choosing or uploading a case, and editing a field
    for callback in validating:
        running = callback["running"]
        assert running["running"]["case-validating.children"] == "validating…"
        assert running["running"]["case-status.style"] == {"display": "none"}  # no stale "valid"
        assert running["runningOff"]["case-validating.children"] == ""


def test_a_mesh_too_large_to_build_is_refused_when_the_case_is_loaded():
    data = copy.deepcopy(BASE)
    data["phase"][0].update(segments=150, nodes=MAX_NODES_PER_SEGMENT)  # 14,851 nodes
    with pytest.raises(InputError, match="GiB, above the limit of 1 GiB"):
        load_case(data, "case")  # the CLI, the API and the dashboard's validation alike
    web = read_toml(WEB_CASE1)
    web["ocp"]["coil_off_mesh"] = {"segments": 150, "nodes": MAX_NODES_PER_SEGMENT}
    with pytest.raises(InputError, match=r"\[ocp\].coil_off_mesh: the NLP"):
        load_case(web, "case")
