"""Run labels, the case form's schema documentation and the case keeping (no browser): a label
names its case, law and kind and the values edited away from the case file, never the run id;
every form field has a unit from the schema; closed sets are the schema's and the registries';
a downloaded TOML loads back with the CLI's front door; a saved case is listed until a run uses
it."""

from __future__ import annotations

import copy
import re

import pytest
from dashboard_seed import load_run

from app import casework
from app.case_schema import SECTIONS, doc_of, schema_field
from app.figures import overlay_figure
from app.labels import labelled_rows, run_label
from app.run_table import verdict_text
from solvers import BACKENDS
from workbench.laws import LAWS
from workbench.spinweb.case import KINDS, load_case
from workbench.spinweb.ocp import COST_PRESETS
from workbench.spinweb.parameters import WebParameters
from workbench.spinweb.patterns import PATTERNS
from workbench.store import RunRecord, open_store
from workbench.tomlfile import read_toml

CASE1 = "cases/web-case1.toml"
#: A bare run id as a legend would show it: 8 (or 32) hex digits between separators.
RUN_ID = re.compile(r"(?<![0-9a-z])[0-9a-f]{8}(?![0-9a-z])")


def _edited(**values: str) -> dict:
    data = casework.read_catalogue_case(CASE1)
    edits = {f"parameters/{name}/value": (text, False) for name, text in values.items()}
    return casework.apply_edits(data, edits)


def _solve(case: dict) -> RunRecord:
    return RunRecord(
        kind="solve", case_name="web-case1", case=case, options={}, status="optimal", message=""
    )


def test_seeded_fit_and_design_labels_name_their_law(seeded):
    url, ids = seeded
    design, fit = load_run(url, ids["design"]), load_run(url, ids["fit"])
    assert run_label(design) == f"web-case1 · {design.payload['law']} design"
    assert run_label(fit) == f"spool-demo · {fit.payload['law']} fit"
    store = open_store(url)
    rows = labelled_rows(store.query(run_ids=[ids["design"], ids["fit"]], metrics=False), store)
    store.close()
    # the grid's and pickers' labels (from the JSON columns) are the records' labels
    assert dict(zip(rows["run_id"], rows["label"], strict=True)) == {
        ids["design"]: run_label(design),
        ids["fit"]: run_label(fit),
    }
    assert dict(zip(rows["run_id"], rows["law"], strict=True)) == {
        ids["design"]: design.payload["law"],
        ids["fit"]: fit.payload["law"],
    }


def test_an_edited_case_names_the_changed_value_with_its_schema_symbol_and_unit():
    unit = re.search(r"\[(.+)\]", WebParameters.model_fields["omega_min"].description).group(1)
    assert unit == "rad/s"
    low, lower = _solve(_edited(omega_min="0.2")), _solve(_edited(omega_min="0.1"))
    assert run_label(low) == f"web-case1 · ω_min = 0.2 {unit} · solve"
    assert run_label(lower) == f"web-case1 · ω_min = 0.1 {unit} · solve"
    assert run_label(_solve(casework.read_catalogue_case(CASE1))) == "web-case1 · solve"


def test_more_than_three_edits_are_counted():
    record = _solve(
        _edited(omega_min="0.2", hub_mass="120", web_mass="130", arms="5", side_length="90")
    )
    label = run_label(record)
    assert label.startswith("web-case1 · ") and label.endswith(" · +2 more edits · solve")
    assert label.count(" = ") == 3


def test_no_legend_shows_a_run_id_and_repeats_are_numbered(seeded):
    url, ids = seeded
    records = [load_run(url, ids[name]) for name in ("design", "fit", "yoyo", "solve", "fe")]
    copy_of_design = copy.deepcopy(records[0])
    copy_of_design.run_id = "0123abcd" * 4
    names = [trace.name for trace in overlay_figure([*records, copy_of_design]).data]
    assert names and not [name for name in names if RUN_ID.search(name)]
    closed = [name for name in names if name.startswith("web-case1 · mk-modified design")]
    assert set(closed) == {
        "web-case1 · mk-modified design · closed_loop",
        "web-case1 · mk-modified design #2 · closed_loop",
    }


def test_every_form_field_of_every_shipped_case_has_a_unit_from_the_schema():
    for label in casework.catalogue():
        data = casework.read_catalogue_case(label)
        kind = casework.case_kind(data)
        for field in casework.editable_fields(data):
            info = schema_field(kind, field.path)
            if info is None:
                assert field.doc.unit == "case units", (label, field.path)
            else:
                unit = re.search(r"\[([^\]]+)\]", info.description or "")
                assert unit, f"{label}: {field.path} has no [unit] in its schema description"
                assert field.doc.unit == unit.group(1) and field.doc.help == info.description


def test_closed_sets_are_the_schemas_and_the_registries():
    kind = "web-ocp"
    assert doc_of(kind, "case/kind").choices == KINDS
    assert doc_of(kind, "model/kind").choices == ("hub-coiled", "spool-coiled")
    assert doc_of(kind, "model/pattern").choices == tuple(sorted(PATTERNS))
    assert doc_of(kind, "parameters/pattern").choices == tuple(sorted(PATTERNS))
    assert doc_of(kind, "ocp/cost").choices == tuple(COST_PRESETS)
    assert doc_of(kind, "ocp/guess_law").choices == tuple(sorted(LAWS))
    assert doc_of(kind, "solver/solver").choices == tuple(sorted(BACKENDS))
    assert doc_of(kind, "parameters/omega_min/value").choices is None
    assert set(SECTIONS) == set(KINDS)


def test_the_schema_extras_are_numbers_of_the_cases_own_schema():
    for label in ("cases/web-case1.toml", "cases/spool-case.toml"):
        data = casework.read_catalogue_case(label)
        kind = casework.case_kind(data)
        extras = [f for f in casework.editable_fields(data) if f.placeholder or not f.text]
        assert extras
        for field in extras:
            section, name = field.path.split("/")
            assert name in SECTIONS[kind][section].model_fields, (label, field.path)
            assert field.doc.choices is None


def test_the_downloaded_toml_loads_with_the_front_door_to_the_edited_data(tmp_path):
    data = _edited(omega_min="0.2")
    path = tmp_path / "edited.toml"
    path.write_text(casework.case_toml(data))
    assert read_toml(path) == data
    case = load_case(path)
    assert case.parameters.omega_min == 0.2


def test_a_saved_case_is_listed_until_a_run_uses_it(tmp_path):
    store = open_store(f"sqlite:///{tmp_path / 'runs.db'}")
    data = _edited(omega_min="0.2")
    data["case"]["name"] = "web-case1-low"
    case_hash = store.save_case("web-case1-low", data)
    assert store.saved_cases() == [(case_hash, "web-case1-low")]
    assert store.case_definitions([case_hash]) == {case_hash: data}
    record = _solve(data)
    record.case_name = "web-case1-low"
    store.save(record)
    assert store.saved_cases() == []
    store.close()


@pytest.mark.parametrize(
    "verdict,verdicts,text",
    [
        (None, None, "not judged"),
        (
            "pass",
            {
                "omega_min": {"margin": 0.5, "limit": 0.5, "unit": "rad/s"},
                "final_time": {"margin": 1.0, "limit": 10.0, "unit": "s"},
            },
            "pass · final_time +1 s",
        ),
        (
            "fail",
            {"torque_max": {"margin": -20.0, "limit": 100.0, "unit": "N m"}},
            "fail · torque_max -20 N m",
        ),
        (  # a met gate (margin 0 by construction) is not the tightest margin
            "pass",
            {
                "reaches_final_time": {"margin": 0.0, "limit": 200.0, "unit": "s", "pass": True},
                "omega_min": {"margin": 0.01, "limit": 0.157, "unit": "rad/s", "pass": True},
            },
            "pass · omega_min +0.01 rad/s",
        ),
        (  # a failed gate is named
            "fail",
            {
                "reaches_final_time": {"margin": -50.0, "limit": 200.0, "unit": "s", "pass": False},
                "omega_min": {"margin": 0.01, "limit": 0.157, "unit": "rad/s", "pass": True},
            },
            "fail · reaches_final_time -50 s",
        ),
    ],
)
def test_the_verdict_cell_is_the_badge_and_the_tightest_margin(verdict, verdicts, text):
    assert verdict_text(verdict, verdicts, "pass") == text
