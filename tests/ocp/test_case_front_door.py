"""The front door for case files (workbench/spinweb/case.py): every shipped case file loads
through ``load_case`` to an object of the ``Case`` protocol, dispatched on its ``[case] kind``."""

from pathlib import Path

import pytest

from workbench.errors import InputError
from workbench.spinweb.case import (
    KINDS,
    OCP_KINDS,
    Case,
    OCPCase,
    SimulationCase,
    case_kind,
    load_case,
)
from workbench.tomlfile import read_toml

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
SHIPPED = sorted([*PROBLEMS.glob("cases/*.toml"), *PROBLEMS.glob("benchmarks/*.toml")])


@pytest.mark.parametrize("path", SHIPPED, ids=lambda path: f"{path.parent.name}/{path.name}")
def test_each_shipped_case_loads_through_the_front_door(path):
    declared = read_toml(path)["case"]["kind"]
    case = load_case(path)
    assert isinstance(case, Case)
    assert case.kind == declared
    assert case.name
    expected = OCPCase if declared in OCP_KINDS else SimulationCase
    assert isinstance(case, expected)


def test_old_files_without_kind_are_recognised_by_their_sections():
    assert case_kind({"phase": [{}]}) == "ocp"
    assert case_kind({"ocp": {}}) == "web-ocp"
    assert case_kind({"ocp": {}, "model": {"kind": "spool-coiled"}}) == "spool-ocp"
    assert case_kind({"fe": {}}) == "fe"
    assert case_kind({"law": {}}) == "physics"


def test_an_unknown_kind_is_a_one_line_error_listing_the_known_ones():
    with pytest.raises(InputError) as caught:
        load_case({"case": {"kind": "rocket"}})
    message = str(caught.value)
    assert "\n" not in message and "[case].kind" in message and "'rocket'" in message
    assert all(kind in message for kind in KINDS)


def test_a_kind_that_does_not_fit_is_named():
    with pytest.raises(InputError, match=r"\[case\].kind: is 'physics' here; give a ocp"):
        load_case(PROBLEMS / "cases" / "yoyo.toml", kinds=OCP_KINDS)


@pytest.mark.parametrize(
    "content,problem",
    [(None, "file not found"), (b"\xff\xfe", "not a UTF-8 text file"), (b"a = [", "not valid")],
)
def test_the_reader_gives_one_line_errors(tmp_path, content, problem):
    path = tmp_path / "case.toml"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(InputError, match=problem) as caught:
        load_case(path)
    assert "\n" not in str(caught.value)
    with pytest.raises(InputError, match="is a directory"):
        load_case(tmp_path)
