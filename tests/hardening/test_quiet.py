"""Issue 16, item 5: ``--quiet`` silences the native solver output too (IPOPT and CasADi write to
file descriptors 1 and 2 directly, past Python's streams)."""

from __future__ import annotations

import subprocess
import sys

from hostile import BRACHISTOCHRONE


def test_quiet_solve_prints_its_result_and_nothing_native():
    command = [sys.executable, "-m", "workbench", "solve", str(BRACHISTOCHRONE), "--no-store"]
    quiet = subprocess.run([*command, "--quiet"], capture_output=True, text=True, timeout=300)
    assert quiet.returncode == 0, quiet.stderr
    assert quiet.stderr == "run not stored (--no-store)\n"
    assert quiet.stdout.startswith("brachistochrone: optimal")
    assert "Ipopt" not in quiet.stdout and "EXIT:" not in quiet.stdout
