"""Helpers of the hardening tests: a TOML writer (hostile values included), the case files the
fuzz mutates, the CLI run in-process, and requests to a served dashboard's callbacks."""

from __future__ import annotations

import base64
import json
import math
import time
from pathlib import Path
from typing import Any

from typer.testing import CliRunner

from workbench.cli import app
from workbench.tomlfile import read_toml

ROOT = Path(__file__).resolve().parents[2]
BRACHISTOCHRONE = ROOT / "problems" / "benchmarks" / "brachistochrone.toml"
YOYO = ROOT / "problems" / "cases" / "yoyo.toml"
WEB_CASE1 = ROOT / "problems" / "cases" / "web-case1.toml"


def toml_value(value: Any) -> str:
    """``value`` as a TOML value (NaN and ±inf as TOML writes them; tables inline)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(toml_value(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))


def toml_text(data: dict[str, Any]) -> str:
    """A whole document: one ``"key" = value`` line per top-level entry."""
    return "".join(f"{json.dumps(key)} = {toml_value(value)}\n" for key, value in data.items())


def leaves(node: Any, path: tuple = ()) -> list[tuple]:
    """The paths of every scalar in ``node`` (dict keys and list indices)."""
    if isinstance(node, dict):
        return [p for key, value in node.items() for p in leaves(value, (*path, key))]
    if isinstance(node, list) and node:
        return [p for index, value in enumerate(node) for p in leaves(value, (*path, index))]
    return [path]


def replaced(node: Any, path: tuple, value: Any) -> Any:
    """A copy of ``node`` with the scalar at ``path`` replaced."""
    if not path:
        return value
    head, rest = path[0], path[1:]
    if isinstance(node, dict):
        return {k: (replaced(v, rest, value) if k == head else v) for k, v in node.items()}
    return [replaced(v, rest, value) if i == head else v for i, v in enumerate(node)]


def base_cases() -> dict[str, dict]:
    return {"solve": read_toml(BRACHISTOCHRONE), "simulate": read_toml(YOYO)}


runner = CliRunner()


def cli(*args: str):
    """``workbench ARGS`` in this process; (result, wall seconds)."""
    start = time.perf_counter()
    result = runner.invoke(app, list(args))
    return result, time.perf_counter() - start


def assert_one_line_error(result, status: int, *words: str) -> str:
    """The command ended with ``status`` and one ``error:`` line naming each of ``words``."""
    assert result.exit_code == status, (result.exit_code, result.stderr, result.stdout)
    lines = [line for line in result.stderr.splitlines() if line.startswith("error: ")]
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr + result.stdout
    for word in words:
        assert word in lines[0], (word, lines[0])
    return lines[0]


def upload_contents(text: str | bytes) -> str:
    """A dcc.Upload data URL of ``text``."""
    raw = text.encode() if isinstance(text, str) else text
    return "data:application/octet-stream;base64," + base64.b64encode(raw).decode()


def callback_request(dependencies: list[dict], output: str, inputs: dict, state: dict) -> dict:
    """The body of a ``/_dash-update-component`` request for the callback whose outputs include
    ``output``, given its inputs and state by "id.property" (unchanged ones: None)."""
    spec = next(d for d in dependencies if output in d["output"])

    def item(entry: dict, values: dict) -> dict:
        key = f"{entry['id']}.{entry['property']}"
        return {"id": entry["id"], "property": entry["property"], "value": values.get(key)}

    names = spec["output"].strip(".").split("...")
    outputs = [dict(zip(("id", "property"), name.rsplit(".", 1), strict=True)) for name in names]
    return {
        "output": spec["output"],
        "outputs": outputs if spec["output"].startswith("..") else outputs[0],
        "inputs": [item(entry, inputs) for entry in spec["inputs"]],
        "state": [item(entry, state) for entry in spec["state"]],
        "changedPropIds": list(inputs),
    }
