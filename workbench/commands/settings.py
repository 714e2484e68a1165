"""The ``--set KEY=VALUE`` overrides of the case commands."""

from __future__ import annotations

from typing import Any

from workbench.errors import InputError


def parse_settings(items: list[str], example: str) -> dict[str, Any]:
    """``{KEY: value}`` for each ``KEY=VALUE`` (the value read as TOML); ``example`` is the
    ``--set`` shown when an item has no ``=`` or no key."""
    from workbench.spinweb.cases import parse_value

    settings = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"--set {item}", "expected KEY=VALUE", f"e.g. --set {example}")
        settings[key.strip()] = parse_value(value.strip())
    return settings
