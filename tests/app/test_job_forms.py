"""The Run page's option fields (app/job_forms.py): taken from each job module's OPTIONS,
OPTION_HELP and registries; a field's value becomes the option only when it differs from the
default, the advanced JSON's keys override the fields, bad values are one-line errors."""

from __future__ import annotations

import pytest

from app.job_forms import field_value, job_options, option_fields
from workbench.errors import InputError
from workbench.jobs import job_module
from workbench.spinweb.design.families import FAMILIES


@pytest.mark.parametrize("kind", ["solve", "simulate", "fit", "design", "robust", "fe"])
def test_fields_are_the_jobs_helped_options_with_its_defaults(kind):
    module = job_module(kind)
    fields = option_fields(kind)
    assert [field.name for field in fields] == list(getattr(module, "OPTION_HELP", {}))
    for field in fields:
        assert field.default == module.OPTIONS[field.name] and field.help


def test_closed_sets_come_from_the_registries():
    from solvers import BACKENDS

    solve = {field.name: field for field in option_fields("solve")}
    assert solve["solver"].control == "choice" and solve["solver"].choices == tuple(BACKENDS)
    assert solve["refine"].control == "bool" and solve["mesh_tol"].control == "number"
    fit = {field.name: field for field in option_fields("fit")}
    assert fit["law"].choices == tuple(FAMILIES) and fit["mode"].choices == ("curve", "closed-loop")
    assert fit["solve_run_id"].control == "text"
    robust = {field.name: field for field in option_fields("robust")}
    hub = tuple(key for key, family in FAMILIES.items() if family.model == "hub-coiled")
    assert robust["law"].choices == hub and robust["samples"].control == "number"


def test_only_changed_fields_and_the_json_keys_are_options():
    fields = {"law": "mk-power", "samples": 50, "seed": 0, "fit_run_id": "", "target": None}
    assert job_options("robust", fields, "{}") == {"samples": 50}
    assert job_options("robust", fields, '{"samples": 20, "seed": 3}') == {"samples": 20, "seed": 3}
    assert job_options("solve", {"refine": [], "max_seconds": 0.5}, "") == {
        "refine": False,
        "max_seconds": 0.5,
    }
    assert job_options("fit", {"solve_run_id": "  abcd1234 "}, "{}") == {"solve_run_id": "abcd1234"}


def test_bad_values_are_one_line_errors_naming_the_option():
    samples = next(field for field in option_fields("robust") if field.name == "samples")
    with pytest.raises(InputError, match=r"options\.samples: not a number"):
        field_value(samples, "many")
    with pytest.raises(InputError, match="options.db"):
        job_options("solve", {}, '{"db": "sqlite:///x.db"}')
    with pytest.raises(InputError, match="not JSON"):
        job_options("solve", {}, "{solver: ipopt}")
