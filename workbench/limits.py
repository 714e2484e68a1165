"""Size limits of everything a user can ask the workbench to build (docs/security.md).

Each limit is checked where the input is validated (the pydantic models of the case files, the
job options, the sweep files), before anything is allocated, and its message names the field
and the limit.  They keep one input from hanging a command or exhausting a server's memory;
raise one here if a real problem needs more.
"""

from __future__ import annotations

#: LGL nodes in one mesh segment of an initial mesh (``nodes`` of a phase or a web OCP mesh).
MAX_NODES_PER_SEGMENT = 100
#: Segments in one phase of an initial mesh.
MAX_SEGMENTS = 1000
#: Collocation nodes of the whole initial mesh (all phases), and of any refined mesh.
MAX_TOTAL_NODES = 20_000
#: Estimated memory of one NLP (variables, Jacobian, Hessian, factorisation) [bytes].
MAX_NLP_BYTES = 2**30
#: Nodes of a finite-element web (a square net of ``(side_length / mesh_width + 1)²`` nodes).
MAX_FE_NODES = 20_000
#: Node snapshots kept by an FE run, times its nodes (each snapshot holds 3 floats per node).
MAX_FE_SNAPSHOT_NODES = 10_000_000
#: Points of one sweep (``workbench batch``).
MAX_SWEEP_POINTS = 10_000
#: Monte-Carlo samples of one robustness run.
MAX_SAMPLES = 100_000
#: Nesting depth of tables and arrays in a case, sweep or options object.
MAX_DEPTH = 32
#: Characters of one string in a case (expressions have their own, lower limit).
MAX_TEXT = 10_000
#: Default wall-clock budget of one solve [s] (``--max-seconds``).
DEFAULT_SOLVE_SECONDS = 900.0
