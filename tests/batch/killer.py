"""A Dask worker plugin for the batch tests: the first time a task whose key contains
``key_part`` starts executing, its worker process kills itself (SIGKILL), once per marker file."""

import os
import signal

from distributed.diagnostics.plugin import WorkerPlugin


class KillWorkerOnce(WorkerPlugin):
    name = "kill-worker-once"

    def __init__(self, key_part: str, marker: str):
        self.key_part = key_part
        self.marker = marker

    def transition(self, key, start, finish, *args, **kwargs):
        if finish == "executing" and self.key_part in str(key) and not os.path.exists(self.marker):
            with open(self.marker, "w") as handle:
                handle.write(f"{os.getpid()} {key}\n")
            os.kill(os.getpid(), signal.SIGKILL)
