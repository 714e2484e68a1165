"""Issue 16, item 1: no number changes the problem silently.  NaN is rejected everywhere, an
infinity is accepted only by a bound (where it means "no bound") and kept as such through the
job layer and the store, and the CLI, the Python API, the dashboard and sweep files all give
the same one-line answer naming the field."""

from __future__ import annotations

import copy
import math

import pytest
from hostile import BRACHISTOCHRONE, WEB_CASE1, assert_one_line_error, cli, replaced, toml_text

from app import casework
from workbench.errors import InputError
from workbench.jobs import job_inputs, run_job
from workbench.spinweb.case import load_case
from workbench.store import open_store
from workbench.tomlfile import read_toml

BASE = read_toml(BRACHISTOCHRONE)
NAN = math.nan


def written(tmp_path, data, name="case.toml"):
    path = tmp_path / name
    path.write_text(toml_text(data))
    return path


@pytest.mark.parametrize(
    ("path", "field"),
    [
        # the initial condition that used to disappear (solved "optimal" on another problem)
        (("phase", 0, "states", "x", "initial"), "states.x.initial"),
        (("phase", 0, "controls", "theta", "upper"), "controls.theta.upper"),
        (("constants", "g"), "constants.g"),
        (("phase", 0, "final_time", "upper"), "final_time.upper"),
    ],
)
def test_nan_in_a_case_file_is_rejected_by_the_cli_and_the_api_alike(tmp_path, path, field):
    case = written(tmp_path, replaced(BASE, path, NAN))
    store = f"sqlite:///{tmp_path / 'runs.db'}"
    result, _ = cli("solve", str(case), "--db", store)
    assert_one_line_error(result, 2, field.split(".")[-1], "NaN")
    assert open_store(store).count() == 0  # a rejected file stores nothing
    with pytest.raises(InputError, match="NaN"):
        load_case(case)


def test_a_path_constraint_with_a_nan_bound_does_not_become_an_equality(tmp_path):
    data = copy.deepcopy(BASE)
    data["phase"][0]["path"] = [{"expr": "v", "upper": NAN}]
    result, _ = cli("solve", str(written(tmp_path, data)), "--no-store")
    assert_one_line_error(result, 2, "path", "upper", "NaN")


def test_an_infinite_bound_means_no_bound_and_survives_the_job_layer():
    data = copy.deepcopy(BASE)
    data["phase"][0]["states"]["v"]["upper"] = math.inf
    data["phase"][0]["path"] = [{"expr": "v", "lower": -math.inf}]  # a lone bound of -inf
    case, _ = job_inputs("solve", data)
    assert case["phase"][0]["states"]["v"]["upper"] == "inf"  # kept, not dropped to None
    problem = load_case(case, "case").problem
    phase = problem.phases[0]
    assert phase.states["v"].bound.upper == math.inf
    constraint = phase.path[0].bound
    assert (constraint.lower, constraint.upper) == (-math.inf, math.inf)  # not an equality


@pytest.mark.parametrize(
    ("table", "key", "value", "field"),
    [
        ("parameters", "torque_bound", 1e400, "torque_bound"),  # TOML 1e400 is inf
        ("parameters", "omega_min", math.inf, "omega_min"),
        ("parameters", "omega_min", NAN, "omega_min"),
        ("ocp", "rate_weight", math.inf, "rate_weight"),
    ],
)
def test_infinity_where_a_number_must_be_finite_names_the_field(table, key, value, field):
    data = read_toml(WEB_CASE1)
    entry = data[table].get(key)
    data[table][key] = {**entry, "value": value} if isinstance(entry, dict) else value
    with pytest.raises(InputError) as error:
        load_case(data, "case")
    text = str(error.value)
    assert field in text and ("finite" in text or "NaN" in text)
    assert "swap" not in text and "valid number" not in text


def test_the_dashboard_rejects_1e400_as_the_cli_does():
    data = casework.read_catalogue_case("cases/web-case1.toml")
    edited = casework.apply_edits(data, {"parameters/torque_bound/value": ("1e400", False)})
    error = casework.validate_case(edited)
    assert error is not None and "torque_bound" in str(error) and "finite" in str(error)
    fields = casework.editable_fields(data)
    assert casework.field_for_error(error, fields) == "parameters/torque_bound/value"


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "abc"])
def test_cli_numbers_are_checked_before_anything_runs(tmp_path, value):
    store = f"sqlite:///{tmp_path / 'runs.db'}"
    result, seconds = cli("solve", str(BRACHISTOCHRONE), "--mesh-tol", value, "--db", store)
    assert_one_line_error(result, 2, "mesh")
    assert open_store(store).count() == 0 and seconds < 30


def test_job_options_with_nan_are_rejected_not_dropped(dashboard):
    from app.job_forms import parse_options

    record = run_job("solve", BRACHISTOCHRONE, {"mesh_tol": NAN})
    assert record.status == "invalid" and "mesh_tol" in record.message
    assert "NaN" in record.message
    with pytest.raises(InputError, match="NaN"):
        parse_options('{"samples": NaN}')


def test_a_sweep_value_that_is_not_finite_is_named(tmp_path):
    from workbench.batch.sweep import load_sweep

    case = written(tmp_path, BASE, "base.toml")
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(
        f'command = "solve"\ncase = "{case.name}"\n[[axis]]\n'
        'parameter = "constants.g"\nvalues = [9.8, nan]\n'
    )
    with pytest.raises(InputError, match="finite|NaN") as error:
        load_sweep(sweep)
    assert "axis" in str(error.value)


def test_an_infinite_law_parameter_is_named_as_not_finite():
    from workbench.tomlfile import read_toml as read

    data = read(BRACHISTOCHRONE.parents[1] / "cases" / "web-mk.toml")
    data["law"]["torque_max"] = math.inf
    record = run_job("simulate", data, {})
    assert record.status == "invalid"
    assert record.message == "law.torque_max: must be finite (got inf)"
