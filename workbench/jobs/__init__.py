"""Jobs: one function per run kind turning (case, options) into a :class:`RunRecord`.

``run_job`` is what the CLI commands, the batch workers and the dashboard call; it stores
nothing (see :mod:`workbench.jobs.launch` for the command-side store handling and
:mod:`workbench.batch` for sweeps).
"""

from .registry import JOB_KINDS, job_inputs, job_module, load_job, run_job

__all__ = ["JOB_KINDS", "job_inputs", "job_module", "load_job", "run_job"]
