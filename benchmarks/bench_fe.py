"""FE web benchmark: element updates per second of the compiled loop vs numpy, the parallel force
pass (``[fe] threads``) vs the serial loop in the same run (best of ``--repeats`` back-to-back
pairs, with the machine's load average), and the wall time of the default arm deployment
(problems/cases/fe-arms.toml, 100 s simulated).

Run: .venv/bin/python benchmarks/bench_fe.py [--steps N] [--numpy-steps N] [--threads N]
     [--repeats N] [--mesh-width M] [--skip-deployment]

``--mesh-width`` measures the loops on a finer (or coarser) net of the same web: the work per
step grows with the bars, the serial part of the parallel step with the hub nodes.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

from workbench.spinweb.case import load_case
from workbench.spinweb.fe.kernel import HISTORY_COLUMNS, Hub, LoopState, Recording, Web, run_loop
from workbench.spinweb.fe.numpy_step import new_state, numpy_step
from workbench.spinweb.fe.run import run_case
from workbench.spinweb.fe.simulate import loop_layout, time_step
from workbench.spinweb.fe.torque_codes import compile_law, evaluate_torque

CASE = Path(__file__).resolve().parents[1] / "problems" / "cases" / "fe-arms.toml"


def numba_rate(model, law, dt: float, steps: int, threads: int = 1) -> tuple[float, np.ndarray]:
    """Element updates per second of :func:`run_loop` on ``threads`` threads (compiled
    beforehand), final positions."""
    layout = loop_layout(model, threads)
    state = LoopState.initial(model)
    history = np.zeros((steps // 1000 + 2, len(HISTORY_COLUMNS)))
    record = Recording(1000, history, 10**12, np.zeros((1, model.n_nodes, 3)), np.inf)
    web, hub, program = Web.of(model), Hub(float(model.omega0), 0.0, 0.0), law.for_run()
    start = time.perf_counter()
    run_loop(web, state, hub, program, record, 0, dt, steps, False, layout)
    wall = time.perf_counter() - start
    return model.n_bars * steps / wall, state.x


def numpy_rate(model, law, dt: float, steps: int) -> tuple[float, np.ndarray]:
    """Element updates per second of the numpy-vectorised step (same algorithm)."""
    state = new_state(model)
    memory = law.new_memory()
    start = time.perf_counter()
    for step in range(steps):
        torque = evaluate_torque(law.program, law.params, memory, state["omega"], step * dt, dt)
        numpy_step(state, model, torque, dt, step)
    wall = time.perf_counter() - start
    return model.n_bars * steps / wall, state["x"]


def parallel_speedup(model, law, dt: float, args) -> None:
    """Serial and parallel loops back to back, ``args.repeats`` pairs, best rate of each."""
    numba_rate(model, law, dt, 10, args.threads)  # compile the parallel pass
    _, x_serial = numba_rate(model, law, dt, 100)
    _, x_parallel = numba_rate(model, law, dt, 100, args.threads)
    print(f"serial and parallel agree after 100 steps: max |Δx| = "
          f"{np.abs(x_serial - x_parallel).max():.2e} m")  # fmt: skip
    steps = max(1, args.steps // 5)
    best = {1: 0.0, args.threads: 0.0}
    load_before = os.getloadavg()[0]
    for _ in range(args.repeats):
        for threads in best:
            best[threads] = max(best[threads], numba_rate(model, law, dt, steps, threads)[0])
    load_after = os.getloadavg()[0]
    print(f"parallel loop     : {best[args.threads] / 1e6:8.1f} M element updates/s "
          f"({args.threads} threads, best of {args.repeats} x {steps} steps)")  # fmt: skip
    print(f"serial loop       : {best[1] / 1e6:8.1f} M element updates/s (same run)")
    print(f"ratio parallel/serial: {best[args.threads] / best[1]:5.2f} on {os.cpu_count()} cores, "
          f"load average {load_before:.2f} before, {load_after:.2f} after")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--numpy-steps", type=int, default=500)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--mesh-width", type=float, help="Δ of the net [m] (default the case's)")
    parser.add_argument("--skip-deployment", action="store_true")
    args = parser.parse_args()
    settings = {} if args.mesh_width is None else {"fe.mesh_width": args.mesh_width}
    case = load_case(CASE, settings=settings)
    model = case.model()
    dt = time_step(model)
    law = compile_law(case.physics.law, dt)
    print(f"web: {model.n_nodes} nodes, {model.n_bars} bars, dt = {dt:.6g} s")
    numba_rate(model, law, dt, 10)  # compile (or load the cache) outside the timing
    fast, x_fast = numba_rate(model, law, dt, args.numpy_steps)
    slow, x_slow = numpy_rate(model, law, dt, args.numpy_steps)
    free = model.kind == 0  # hub-fixed nodes are placed at the start of the next step
    agree = np.abs(x_fast[free] - x_slow[free]).max()
    print(f"numba and numpy agree after {args.numpy_steps} steps: max |Δx| = {agree:.2e} m")
    fast, _ = numba_rate(model, law, dt, args.steps)
    print(f"numba serial loop : {fast / 1e6:8.1f} M element updates/s ({args.steps} steps)")
    print(f"numpy vectorised  : {slow / 1e6:8.1f} M element updates/s ({args.numpy_steps} steps)")
    print(f"ratio numba/numpy : {fast / slow:8.1f}")
    parallel_speedup(model, law, dt, args)
    if not args.skip_deployment:
        result = run_case(case)
        s = result.summary()
        print(
            f"default arm deployment ({s['steps'] * s['dt']:.0f} s simulated, {s['steps']} steps):"
            f" wall {s['wall_seconds']:.2f} s, {s['element_updates_per_second'] / 1e6:.1f} M/s,"
            f" status {s['status']}"
        )


if __name__ == "__main__":
    main()
