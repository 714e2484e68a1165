"""The one validation layer for numbers (docs/security.md, "Numbers").

* Every float field of the case-file models rejects NaN and ±inf: their ``model_config`` sets
  ``allow_inf_nan=False`` (pydantic says "Input should be a finite number").
* A bound where infinity means "unbounded" says so explicitly by its type, :data:`Bound`: it
  takes ±inf (TOML ``inf``, or the strings ``"inf"``/``"-inf"``) and rejects NaN.
* :func:`case_json` is what the job layer runs, keys and stores: the case as JSON data, with a
  NaN anywhere rejected (naming where), ±inf kept as the strings ``"inf"``/``"-inf"`` (which
  the bound fields read back as infinities, so a stored case means what the file meant), and
  the nesting depth and string lengths of :mod:`workbench.limits` enforced.  Nothing is
  dropped or replaced by a default before validation.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import AfterValidator, Field

from workbench.errors import InputError
from workbench.limits import MAX_DEPTH, MAX_TEXT

#: How an infinity is written in JSON case data (and may be written in a case file).
INFINITIES = {"inf": math.inf, "+inf": math.inf, "-inf": -math.inf}


def _not_nan(value: float) -> float:
    if math.isnan(value):
        raise ValueError("is NaN; give a number (inf for no bound)")
    return value


#: A bound: a finite number, or ±inf for "no bound" (NaN rejected).
Bound = Annotated[float, Field(allow_inf_nan=True), AfterValidator(_not_nan)]


def infinity(text: Any) -> float | None:
    """±inf for the strings ``"inf"``, ``"+inf"``, ``"-inf"`` (any case), else None."""
    if isinstance(text, str):
        return INFINITIES.get(text.strip().lower())
    return None


def _path(parts: list[str]) -> str:
    text = ""
    for part in parts:
        text += part if part.startswith("[") else (f".{part}" if text else part)
    return text


def case_json(data: Any, where: str = "case") -> Any:
    """``data`` (a parsed case, options object, ...) as plain JSON data (see the module doc);
    InputError naming ``where`` and the path for a NaN, a too deep nesting or a too long
    string."""
    return _encoded(data, where, [])


def _encoded(value: Any, where: str, path: list[str]) -> Any:
    if len(path) > MAX_DEPTH:
        raise InputError(
            f"{where}: {_path(path[:MAX_DEPTH])}",
            f"nested deeper than {MAX_DEPTH} levels",
            "flatten the tables and arrays",
        )
    if isinstance(value, dict):
        return {str(k): _encoded(v, where, [*path, str(k)]) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_encoded(v, where, [*path, f"[{i}]"]) for i, v in enumerate(value)]
    if hasattr(value, "item") and not isinstance(value, str | bytes):
        value = value.item()  # a NumPy scalar
    if isinstance(value, float) and not math.isfinite(value):
        if math.isnan(value):
            raise InputError(f"{where}: {_path(path) or 'value'}", "is NaN", "give a number")
        return "inf" if value > 0 else "-inf"
    if isinstance(value, str) and len(value) > MAX_TEXT:
        raise InputError(
            f"{where}: {_path(path) or 'value'}",
            f"text longer than {MAX_TEXT} characters",
            "shorten it",
        )
    return value
