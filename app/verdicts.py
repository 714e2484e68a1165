"""A judged run's verdicts for the pages: the pass/fail badge and the verdict table built from
the payload's "verdict" and "verdicts" (requirement -> value, limit, margin, pass, unit; see
workbench/spinweb/requirements.py).  Runs stored before verdicts existed are "not judged"."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from dash import html

NOT_JUDGED = "not judged"


def verdict_of(record) -> str:
    """ "pass", "fail" or "not judged" (no verdicts in the payload)."""
    payload = record.payload or {}
    if not isinstance(payload.get("verdicts"), Mapping):
        return NOT_JUDGED
    return str(payload.get("verdict") or record.status)


def badge(record) -> html.Span:
    """The verdict as a coloured badge (class "badge badge-pass|fail|not-judged")."""
    verdict = verdict_of(record)
    return html.Span(verdict, className=f"badge badge-{verdict.replace(' ', '-')}")


def _passed(entry: Mapping[str, Any]) -> str:
    if entry.get("measured") is False:
        return "not measured"
    return "✔ pass" if entry.get("pass") else "✘ fail"


def verdict_rows(record) -> list[dict[str, Any]]:
    """One row per requirement: requirement, description, value, limit, margin, unit, pass."""
    verdicts = (record.payload or {}).get("verdicts")
    if not isinstance(verdicts, Mapping):
        return []
    return [
        {
            "requirement": name,
            "description": entry.get("description", ""),
            "value": entry.get("value"),
            "limit": entry.get("limit"),
            "margin": entry.get("margin"),
            "unit": entry.get("unit", ""),
            "pass": _passed(entry),
        }
        for name, entry in verdicts.items()
        if isinstance(entry, Mapping)
    ]
