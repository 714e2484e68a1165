"""The one reader of the workbench's TOML files (case files, sweep files, uploads).

Every failure is a one-line :class:`~workbench.errors.InputError` naming the file: missing, a
directory, not UTF-8 text, or not valid TOML.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from workbench.errors import InputError


def parse_toml(text: str | bytes, source: str) -> dict[str, Any]:
    """Parse TOML text (bytes must be UTF-8); ``source`` names it in the error."""
    try:
        if isinstance(text, bytes):
            text = text.decode("utf-8")
        return tomllib.loads(text)
    except UnicodeDecodeError:
        raise InputError(source, "not a UTF-8 text file", "give a TOML file") from None
    except tomllib.TOMLDecodeError as error:
        raise InputError(source, f"not valid TOML: {error}", "fix the file") from None


def read_toml(path: str | Path) -> dict[str, Any]:
    """Read and parse the TOML file at ``path``."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError(str(path), "file not found", "check the path") from None
    except IsADirectoryError:
        raise InputError(str(path), "is a directory", "give the path of a TOML file") from None
    except OSError as error:
        raise InputError(str(path), f"cannot be read ({error.strerror})", "check it") from None
    return parse_toml(raw, str(path))
