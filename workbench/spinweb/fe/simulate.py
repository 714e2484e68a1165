"""Run an :class:`FEModel` under a compiled torque law and return a typed result."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numba
import numpy as np
import pandas as pd
from rich.progress import Progress

from workbench.results import FEStatus, StatusResult
from workbench.spinweb.fe.kernel import (
    HISTORY_COLUMNS,
    STATUS_DIVERGED,
    Hub,
    LoopState,
    Recording,
    Web,
    run_loop,
)
from workbench.spinweb.fe.material import stable_time_step
from workbench.spinweb.fe.model import FEModel
from workbench.spinweb.fe.parallel import Partition, partition, serial_partition
from workbench.spinweb.fe.torque_codes import CompiledLaw


@dataclass
class FEResult(StatusResult):
    """Outcome of one FE run: ``status`` is "ok" or "diverged", with a readable ``message``;
    ``figures`` are the summary figures (:func:`workbench.spinweb.fe.run.summarise`).

    The history's ``switch_debt`` column is Σ debt[e], the switch energy errors the loop has
    not yet removed (:mod:`.kernel`, step 5), sampled at the last step of each chunk (NaN on
    the other rows): E − Σ debt is the energy the loop conserves (:mod:`.energy`)."""

    status: FEStatus
    message: str
    steps: int
    dt: float
    wall_seconds: float
    element_updates_per_second: float
    history: pd.DataFrame
    snapshots: np.ndarray  # (frames, n_nodes, 3) float32
    snapshot_times: np.ndarray
    final_positions: np.ndarray
    final_velocities: np.ndarray
    final_kind: np.ndarray
    figures: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """The summary figures (what ``workbench fe --json`` prints)."""
        return dict(self.figures)

    def to_dataframe(self) -> pd.DataFrame:
        """The decimated histories, one row per recorded step."""
        return self.history.copy()


def time_step(model: FEModel) -> float:
    """Δt = 0.9 · min(L_e / c), reduced when stiffness damping is on."""
    return stable_time_step(
        float(model.rest_length.min()), model.material.wave_speed, model.damping_beta
    )


def loop_layout(model: FEModel, threads: int) -> Partition:
    """The force pass of ``threads`` parts (:mod:`.parallel`), numba set to as many threads as
    it has (at most its thread pool); one thread: the serial loop."""
    if threads <= 1:
        return serial_partition()
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    return partition(model.bars, model.n_nodes, threads)


def simulate(
    model: FEModel,
    law: CompiledLaw,
    t_end: float,
    *,
    history_every: int = 50,
    snapshot_every: int | None = None,
    max_snapshots: int = 200,
    dt: float | None = None,
    energy_growth_bound: float = 10.0,
    chunks: int = 50,
    progress: bool = False,
    threads: int = 1,
    report: Callable[[int, int], None] | None = None,
) -> FEResult:
    """Integrate the model to ``t_end``; the loop runs compiled in ``chunks`` pieces for progress
    (a terminal bar with ``progress``; ``report(steps done, steps)`` after each piece), its force
    pass on ``threads`` threads (:func:`loop_layout`).

    Divergence: a NaN, or kinetic + strain energy above ``energy_growth_bound`` × (initial energy
    + a generous bound of the work the law can add).
    """
    dt = time_step(model) if dt is None else dt
    n_steps = max(1, math.ceil(t_end / dt - 1e-9))
    snapshot_every = snapshot_every or max(1, n_steps // max(1, max_snapshots - 1))
    web = Web.of(model)
    loop = LoopState.initial(model)
    history = np.full((n_steps // history_every + 2, len(HISTORY_COLUMNS)), np.nan)
    snapshots = np.zeros((n_steps // snapshot_every + 2, model.n_nodes, 3))
    program = law.for_run()
    bound = energy_growth_bound * (model.initial_energy() + law.work_bound(model.omega0, t_end))
    hub = Hub(float(model.omega0), 0.0, 0.0)
    layout = loop_layout(model, threads)
    rows = frames = done = 0
    status = 0
    # Chunks of whole history intervals, the first one step longer, so that each chunk's last
    # step is a history row and its debt can be sampled there.
    per_chunk = history_every * max(1, math.ceil(n_steps / (chunks * history_every)))
    debt_rows, debts = [], []
    start = time.perf_counter()
    with Progress(transient=True, disable=not progress) as bar:
        task = bar.add_task("FE web", total=n_steps)
        while True:
            count = min(per_chunk + (done == 0), n_steps - done)
            last = done + count >= n_steps
            record = Recording(
                history_every, history[rows:], snapshot_every, snapshots[frames:], bound
            )
            status, taken, hub, r, fr = run_loop(
                web, loop, hub, program, record, done, dt, count, last, layout
            )
            rows += r
            frames += fr
            done += taken
            if (done - 1) % history_every == 0 and (done - 1) // history_every < rows:
                debt_rows.append((done - 1) // history_every)
                debts.append(float(loop.debt.sum()))
            bar.update(task, completed=done)
            if report is not None:
                report(done, n_steps)
            if status == STATUS_DIVERGED or last:
                break
    wall = time.perf_counter() - start
    frame = pd.DataFrame(history[:rows], columns=list(HISTORY_COLUMNS))
    frame["switch_debt"] = np.nan
    frame.loc[debt_rows, "switch_debt"] = debts
    if status == STATUS_DIVERGED:
        state, message = "diverged", f"instability detected at step {done} (t = {done * dt:.4g} s)"
    else:
        state, message = "ok", f"{done} steps of Δt = {dt:.4g} s to t = {done * dt:.4g} s"
    return FEResult(
        status=state,
        message=message,
        steps=done,
        dt=dt,
        wall_seconds=wall,
        element_updates_per_second=model.n_bars * done / wall if wall > 0 else float("nan"),
        history=frame,
        snapshots=snapshots[:frames].astype(np.float32),
        snapshot_times=np.arange(frames) * snapshot_every * dt,
        final_positions=loop.x,
        final_velocities=loop.v,
        final_kind=loop.kind,
    )
