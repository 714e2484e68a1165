"""Child process for the store tests: ``python writer.py URL COUNT TAG [kill]``.

Saves COUNT runs tagged TAG; with ``kill`` it SIGKILLs itself in the middle of its first save,
right before the trajectory rows are written (the run and metric rows are already sent inside the
open transaction).
"""

import os
import signal
import sys

import numpy as np
import pandas as pd
from sqlalchemy import event

from workbench.store import RunRecord, open_store


def sample_record(tag: str, index: int) -> RunRecord:
    t = np.linspace(0.0, 1.0, 50 + index)
    frame = pd.DataFrame({"t": t, "omega": np.cos(t) * index, "regime": ["coiled"] * len(t)})
    return RunRecord(
        kind="simulate",
        case_name=f"case-{tag}",
        case={"case": {"name": f"case-{tag}"}, "law": {"torque_max": float(index)}},
        options={"tag": tag, "index": index},
        status="ok",
        message=f"run {index} of {tag}",
        metrics={"index": float(index), "omega_final": float(frame.omega.iloc[-1])},
        payload={"events": [{"t": 0.5, "kind": "regime"}]},
        trajectories={"simulation": frame},
        timings={"total": 0.01},
    )


def main() -> None:
    url, count, tag = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    store = open_store(url)
    if len(sys.argv) > 4 and sys.argv[4] == "kill":

        @event.listens_for(store.engine, "before_cursor_execute")
        def _die(connection, cursor, statement, parameters, context, executemany):
            if "INSERT INTO trajectories" in statement:
                os.kill(os.getpid(), signal.SIGKILL)

    for index in range(count):
        store.save(sample_record(tag, index))


if __name__ == "__main__":
    main()
