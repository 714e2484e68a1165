"""The one reader of the workbench's TOML files (case files, sweep files, uploads).

Every failure is a one-line :class:`~workbench.errors.InputError` naming the file: missing, a
directory, not UTF-8 text, not valid TOML, or nested deeper than
:data:`~workbench.limits.MAX_DEPTH` tables and arrays.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from workbench.errors import InputError
from workbench.limits import MAX_DEPTH

#: Largest TOML file read (case and sweep files are a few kB).
MAX_FILE_BYTES = 4 * 2**20


def parse_toml(text: str | bytes, source: str) -> dict[str, Any]:
    """Parse TOML text (bytes must be UTF-8); ``source`` names it in the error."""
    try:
        if isinstance(text, bytes):
            text = text.decode("utf-8")
        data = tomllib.loads(text)
    except UnicodeDecodeError:
        raise InputError(source, "not a UTF-8 text file", "give a TOML file") from None
    except tomllib.TOMLDecodeError as error:
        raise InputError(source, f"not valid TOML: {error}", "fix the file") from None
    except RecursionError:
        data = None
    if data is None or nesting_depth(data) > MAX_DEPTH:
        raise InputError(
            source, f"nested deeper than {MAX_DEPTH} tables and arrays", "flatten the file"
        )
    return data


def nesting_depth(value: Any) -> int:
    """How deep tables and arrays nest in ``value`` (counted without recursion)."""
    deepest, stack = 0, [(value, 0)]
    while stack:
        item, depth = stack.pop()
        deepest = max(deepest, depth)
        if depth <= MAX_DEPTH and isinstance(item, dict | list):
            children = item.values() if isinstance(item, dict) else item
            stack.extend((child, depth + 1) for child in children)
    return deepest


def read_toml(path: str | Path) -> dict[str, Any]:
    """Read and parse the TOML file at ``path``."""
    path = Path(path)
    try:
        if path.exists() and not path.is_dir() and not path.is_file():
            raise InputError(str(path), "is not a regular file", "give the path of a TOML file")
        if path.is_file() and path.stat().st_size > MAX_FILE_BYTES:
            size = f"{MAX_FILE_BYTES // 2**20} MiB"
            raise InputError(str(path), f"larger than {size}", "give a TOML case file")
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError(str(path), "file not found", "check the path") from None
    except IsADirectoryError:
        raise InputError(str(path), "is a directory", "give the path of a TOML file") from None
    except OSError as error:
        raise InputError(str(path), f"cannot be read ({error.strerror})", "check it") from None
    return parse_toml(raw, str(path))
