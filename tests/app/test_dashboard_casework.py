"""Server-side case handling of the dashboard: the CLI's validators, the field an error names,
size-limited uploads, and user text that is parsed as TOML values, never evaluated."""

from __future__ import annotations

import base64
import copy
import xml.etree.ElementTree as ET

import pytest

from app import casework
from app.equations import Code, Math, case_equations
from app.mathml import ELEMENTS, to_mathml
from workbench.errors import InputError
from workbench.spinweb.case import load_case
from workbench.spinweb.fe.case import fe_section


def _cli_error(call) -> str:
    with pytest.raises(InputError) as error:
        call()
    return str(error.value)


def _edited(label: str, path: str, text: str, is_text: bool = False) -> tuple[dict, dict]:
    data = casework.read_catalogue_case(label)
    return data, casework.apply_edits(data, {path: (text, is_text)})


@pytest.mark.parametrize(
    "label,path,text,loader",
    [
        ("cases/yoyo.toml", "parameters/initial_length/value", "1000", load_case),
        ("cases/web-mk.toml", "simulation/t_end", "-5", load_case),
        (
            "cases/web-case1.toml",
            "parameters/omega_min/value",
            "-1",
            lambda d: load_case(d, "case"),
        ),
        ("cases/fe-yoyo.toml", "fe/mesh_width", "0", lambda d: fe_section(d["fe"])),
        ("benchmarks/hager.toml", "phase/0/nodes", "1", lambda d: load_case(d, "case")),
    ],
)
def test_validation_is_the_cli_loaders_and_names_the_field(label, path, text, loader):
    original, data = _edited(label, path, text)
    error = casework.validate_case(data)
    assert str(error) == _cli_error(lambda: loader(copy.deepcopy(data)))
    assert casework.field_for_error(error, casework.editable_fields(original)) == path
    assert casework.validate_case(original) is None


def test_every_shipped_case_is_valid_and_has_equations():
    for label in casework.catalogue():
        data = casework.read_catalogue_case(label)
        assert casework.validate_case(data) is None, label
        formulas = _formulas(data)
        assert formulas and all(markup is not None for markup in formulas), label


def test_user_text_is_never_evaluated():
    # a number field given code stays that text, and the pydantic schema rejects it
    _, data = _edited("cases/yoyo.toml", "parameters/web_mass/value", "__import__('os').getpid()")
    assert data["parameters"]["web_mass"]["value"] == "__import__('os').getpid()"
    assert "web_mass" in str(casework.validate_case(data))
    # an expression field goes to the allowlisted parser, which refuses unknown functions
    _, data = _edited("benchmarks/hager.toml", "phase/0/dynamics/x", "__import__('os')", True)
    error = casework.validate_case(data)
    assert "unknown function '__import__'" in str(error)
    fields = casework.editable_fields(casework.read_catalogue_case("benchmarks/hager.toml"))
    assert casework.field_for_error(error, fields) == "phase/0/dynamics/x"


def test_blank_field_falls_back_to_the_schema_default():
    data = casework.read_catalogue_case("cases/web-case1.toml")
    paths = {field.path: field for field in casework.editable_fields(data)}
    assert paths["ocp/rate_weight"].text == "" and paths["ocp/rate_weight"].placeholder == "0.0"
    edited = casework.apply_edits(data, {"parameters/omega_min/value": ("", False)})
    assert "omega_min" not in edited["parameters"]


def _upload(text: str) -> str:
    return "data:application/octet-stream;base64," + base64.b64encode(text.encode()).decode()


def test_upload_is_parsed_by_toml_and_size_limited():
    path = casework.catalogue()["cases/yoyo.toml"]
    text = path.read_text()
    assert casework.parse_upload(_upload(text), "yoyo.toml") == casework.read_catalogue_case(
        "cases/yoyo.toml"
    )
    too_big = text + "#" * casework.MAX_UPLOAD_BYTES
    with pytest.raises(InputError, match="larger than 64 kB"):
        casework.parse_upload(_upload(too_big), "big.toml")
    with pytest.raises(InputError, match="not valid TOML"):
        casework.parse_upload(_upload("[parameters\nweb_mass = 1"), "bad.toml")
    with pytest.raises(InputError, match="not a UTF-8 text file"):
        casework.parse_upload("data:x;base64,//79", "binary.toml")


def _formulas(data: dict) -> list[str | None]:
    """The MathML of every formula of a case's equations."""
    pieces = [piece for paragraph in case_equations(data) for piece in paragraph]
    return [to_mathml(piece.tex, piece.display) for piece in pieces if isinstance(piece, Math)]


def _leaves(markup: str) -> list[tuple[str, str]]:
    """(element, text) of every MathML token with visible text, in order."""
    return [
        (node.tag, node.text) for node in ET.fromstring(markup).iter() if (node.text or "").strip()
    ]


def test_equations_are_mathml_with_the_edited_value():
    _, data = _edited("cases/yoyo.toml", "simulation/t_end", "45")
    last = _formulas(data)[-1]
    assert last.startswith('<math display="inline">\n')
    assert _leaves(last) == [("mi", "t"), ("mo", "="), ("mn", "45"), ("mi", "s")]
    unit = [node for node in ET.fromstring(last).iter("mi") if node.text == "s"][0]
    assert unit.get("mathvariant") == "normal"  # an upright unit, not the variable s
    display = next(markup for markup in _formulas(data) if 'display="block"' in markup)
    fraction = ET.fromstring(display).find(".//mfrac")  # Eq. 3.41: omega_dot = (...) / J_0
    assert [node.text for node in fraction[1].iter() if node.text] == ["J", "0"]


def test_hostile_text_is_escaped_text_in_formulas_and_code_in_the_page():
    hostile = "</math><script>alert(1)</script> {x}\\href$"
    _, data = _edited("cases/yoyo.toml", "simulation/t_end", hostile, True)
    data["law"]["name"] = hostile
    last = _formulas(data)[-1]
    assert "<script>" not in last and "&lt;/math&gt;&lt;script&gt;" in last
    assert _leaves(last)[-1] == ("mtext", hostile.replace(" ", "\N{NO-BREAK SPACE}"))
    assert {node.tag for node in ET.fromstring(last).iter()} <= ELEMENTS
    pieces = [piece for paragraph in case_equations(data) for piece in paragraph]
    assert Code(hostile) in pieces  # the law's name: React text, not markup
    # what the converter would turn into markup or a link is refused, not passed on
    assert to_mathml(r"\text{<script>alert(1)</script>}") is None
    assert to_mathml(r"\href{javascript:alert(1)}{x}") is None


def test_a_written_web_cost_is_shown_as_written():
    """Case 3 writes its cost in the expression language: the page shows that text, not the
    ∫M² of the built-in shorthand."""
    _, data = _edited("cases/web-case3.toml", "parameters/omega_min/value", "0.3")
    pieces = [piece for paragraph in case_equations(data) for piece in paragraph]
    assert Code(data["ocp"]["lagrange"]) in pieces
    assert "omega_f" in data["ocp"]["lagrange"]
    assert r"J = \int_0^{t_f} M^2\,dt" not in [p.tex for p in pieces if isinstance(p, Math)]


def _current(data: dict) -> dict:
    return {"kind": casework.case_kind(data), "data": data}


@pytest.mark.parametrize("case_file", ["cases/spool-case.toml", "spool physics"])
def test_a_spool_case_is_not_offered_robust_which_rejects_it_with_every_law(case_file):
    """Robust samples MK-family laws on the hub-coiled model: on either spool case the job
    refuses every law it offers, so the Run page leaves robust out and offers fit and design."""
    from dashboard_seed import SPOOL_CASE

    from workbench.jobs import job_module, run_job

    data = SPOOL_CASE if case_file == "spool physics" else casework.read_catalogue_case(case_file)
    kinds = casework.run_kinds(_current(data))
    assert "robust" not in kinds and {"fit", "design"} <= set(kinds)
    for law in job_module("robust").option_choices()["law"]:
        record = run_job("robust", data, {"law": law, "samples": 2}, source="case")
        assert record.status == "invalid", (law, record.message)


def test_a_hub_coiled_physics_case_is_offered_simulate_and_robust():
    kinds = casework.run_kinds(_current(casework.read_catalogue_case("cases/web-mk.toml")))
    assert kinds == ("simulate", "robust")
    assert casework.run_kinds(None) == ()
