"""Issue 16, the fuzz: random types, NaN and ±inf, huge and negative numbers, nested tables,
oversize strings and unknown keys in case files, through the CLI, the dashboard's validation
callback and a served dashboard.  Every answer is exit 0, 1 (a result) or 2 (one error line),
never a traceback, within a time bound; a rejected file stores nothing; the server survives."""

from __future__ import annotations

import json
import math
import time

import psutil
import pytest
from hostile import assert_one_line_error, base_cases, cli, leaves, replaced, toml_text
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from served import page_bodies, request, served_dashboard, upload_body

from workbench.store import open_store

#: Caps that bound a valid case's run time: the fuzz leaves them alone (a user may raise them).
BUDGETS = {"max_wall_seconds", "max_rhs_evaluations", "max_events"}
CASES = base_cases()
CASES["simulate"].setdefault("simulation", {})["max_wall_seconds"] = 5.0
PATHS = {
    kind: [path for path in leaves(case) if not BUDGETS & set(map(str, path))]
    for kind, case in CASES.items()
}
EXAMPLE_SECONDS = 120.0


def nested(depth: int) -> dict:
    value: dict = {"x": 1}
    for _ in range(depth):
        value = {"a": value}
    return value


HOSTILE = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, 0.0, -1.0]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([10**9, 10**6, 100_000, 2**63 - 1, -(2**63), -1, 0, 1]),
    st.integers(min_value=-(10**12), max_value=10**12),
    st.booleans(),
    st.text(max_size=20),
    st.just("x" * 20_000),
    st.lists(st.floats(allow_nan=True), max_size=4),
    st.dictionaries(st.text(min_size=1, max_size=6), st.integers() | st.text(max_size=5)),
    st.integers(min_value=30, max_value=80).map(nested),
)


@st.composite
def hostile_case(draw, kind: str) -> str:
    """The base case of ``kind`` with one to three values replaced (or keys added), as TOML."""
    case = CASES[kind]
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(PATHS[kind]))
        if draw(st.booleans()):
            path = (*path[:-1], draw(st.sampled_from(["bogus", "lower", "upper", "value"])))
            try:
                case = replaced(case, path, draw(HOSTILE))
            except (TypeError, KeyError, IndexError):
                continue
            if path[-1] not in str(case):
                node = case
                for part in path[:-1]:
                    node = node[part]
                if isinstance(node, dict):
                    node[path[-1]] = draw(HOSTILE)
        else:
            case = replaced(case, path, draw(HOSTILE))
    return toml_text(case)


RAW = st.one_of(
    st.binary(max_size=200),
    st.just("x = " + "[" * 5000 + "]" * 5000),
    st.just("[" + ".".join(["t"] * 200) + "]\nx = 1\n"),
    st.text(max_size=200),
)


def check_cli(kind: str, text: str, folder) -> None:
    case = folder / "case.toml"
    case.write_text(text) if isinstance(text, str) else case.write_bytes(text)
    store = f"sqlite:///{folder / 'runs.db'}"
    extra = ["--quiet", "--max-seconds", "10"] if kind == "solve" else []
    result, seconds = cli(kind, str(case), "--db", store, *extra)
    assert seconds < EXAMPLE_SECONDS
    assert result.exit_code in (0, 1, 2), (result.exit_code, result.stderr[-2000:])
    assert "Traceback" not in result.stdout + result.stderr
    if result.exit_code == 2:
        assert_one_line_error(result, 2)
        assert open_store(store).count() == 0, "a rejected file stored a run"
    else:  # a result (exit 1: failed, not a crash) was stored
        assert "error:" not in result.stderr, result.stderr[-2000:]
        assert open_store(store).count() == 1


FUZZ = settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


@FUZZ
@given(data=st.data(), kind=st.sampled_from(sorted(CASES)))
def test_cli_answers_every_hostile_case_file_in_one_line(tmp_path_factory, data, kind):
    text = data.draw(st.one_of(hostile_case(kind), RAW), label="case file")
    check_cli(kind, text, tmp_path_factory.mktemp("fuzz"))


def check_answer(status: int, body: bytes, seconds: float) -> None:
    assert status == 200, body[-500:]
    assert seconds < EXAMPLE_SECONDS
    reply = json.loads(body)["response"]
    text = json.dumps(reply["case-status"]["children"], ensure_ascii=False)
    assert "✘" in text or "is valid" in text, text


@FUZZ
@given(data=st.data(), kind=st.sampled_from(sorted(CASES)))
def test_the_dashboards_validation_callback_answers_every_hostile_upload(dashboard, data, kind):
    text = data.draw(st.one_of(hostile_case(kind), RAW), label="uploaded file")
    client = dashboard[0].server.test_client()
    dependencies = json.loads(client.get("/_dash-dependencies").data)
    start = time.perf_counter()
    reply = client.post("/_dash-update-component", json=upload_body(dependencies, text))
    check_answer(reply.status_code, reply.data, time.perf_counter() - start)
    assert open_store(dashboard[1]).count() == 0  # validating stores nothing


@FUZZ
@given(data=st.data())
def test_the_dashboards_field_edits_are_validated_or_refused(dashboard, data):
    from app import casework

    label = data.draw(st.sampled_from(["benchmarks/brachistochrone.toml", "cases/yoyo.toml"]))
    case = casework.read_catalogue_case(label)
    fields = casework.editable_fields(case)
    field = data.draw(st.sampled_from(fields), label="field")
    typed = data.draw(
        st.one_of(
            st.sampled_from(["nan", "inf", "-inf", "1e400", "1e9", "-1", "[[[[1]]]]", "{a=1}"]),
            st.text(max_size=30),
        ),
        label="typed",
    )
    edited = casework.apply_edits(case, {field.path: (typed, field.is_text)})
    start = time.perf_counter()
    error = casework.validate_case(edited)
    assert time.perf_counter() - start < EXAMPLE_SECONDS
    assert error is None or "\n" not in str(error)


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    url = f"sqlite:///{tmp_path_factory.mktemp('served') / 'runs.db'}"
    with served_dashboard(url) as (base, server):
        dependencies = json.loads(request(base + "/_dash-dependencies")[1])
        yield base, server, dependencies, url


@FUZZ
@given(data=st.data(), kind=st.sampled_from(sorted(CASES)))
def test_the_served_dashboard_survives_every_input_of_the_fuzz(served, data, kind):
    base, server, dependencies, _ = served
    text = data.draw(st.one_of(hostile_case(kind), RAW), label="uploaded file")
    body = upload_body(dependencies, text)
    check_answer(*request(base + "/_dash-update-component", body))
    assert server.poll() is None


def test_the_served_dashboard_still_serves_after_the_fuzz(served):
    base, server, dependencies, url = served
    assert server.poll() is None
    for body in page_bodies(dependencies):
        assert request(base + "/_dash-update-component", body)[0] == 200
    assert request(base + "/")[0] == 200
    memory = psutil.Process(server.pid).memory_info().rss
    assert memory < 2 * 2**30, f"the server grew to {memory / 2**20:.0f} MiB"
    assert open_store(url).count() == 0
