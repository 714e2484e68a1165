"""The parallel force pass (``[fe] threads``) against the serial loop (issue 15, item 6)."""

from pathlib import Path

import numpy as np
import pytest
from fe_chains import NO_TORQUE, coiled_web

from workbench.spinweb.case import load_case
from workbench.spinweb.fe.parallel import partition
from workbench.spinweb.fe.simulate import simulate, time_step

CASES = Path(__file__).resolve().parents[2] / "problems" / "cases"


def _runs(case, steps, parts):
    """Runs of ``steps`` steps of an FE case with ``[fe] threads`` = 1 and = ``parts``."""
    runs = []
    for threads in (1, parts):
        loaded = load_case(CASES / case, settings={"fe.threads": threads, "fe.history_every": 10})
        runs.append(loaded.run(t_end=steps * time_step(loaded.model())))
    return runs


def _indices(runs):
    return np.concatenate([np.arange(start, stop) for start, stop in runs])


def test_partition_owns_every_node_once_and_every_bar_where_its_ends_are():
    """Each node in one part; a part evaluates exactly the bars with an end among its nodes; the
    halo is the set of ends of bars across parts, and a part's inner nodes are the rest."""
    model = load_case(CASES / "fe-arms.toml").model()
    layout = partition(model.bars, model.n_nodes, 3)
    owner = np.searchsorted(layout.node_start, np.arange(model.n_nodes), side="right") - 1
    assert np.array_equal(np.bincount(owner), np.diff(layout.node_start))
    across = owner[model.bars[:, 0]] != owner[model.bars[:, 1]]
    halo = _indices(layout.halo_runs)
    assert np.array_equal(halo, np.unique(model.bars[across]))
    evaluated = np.zeros(model.n_bars, dtype=int)
    inner = []
    for p in range(3):
        bars = _indices(layout.bar_runs[layout.bar_start[p] : layout.bar_start[p + 1]])
        ends = owner[model.bars[bars]]
        assert np.all((ends[:, 0] == p) | (ends[:, 1] == p))
        evaluated[bars] += 1
        inner.append(_indices(layout.inner_runs[layout.inner_start[p] : layout.inner_start[p + 1]]))
        assert np.all(owner[inner[-1]] == p)
    assert np.array_equal(evaluated, np.where(across, 2, 1))
    assert np.array_equal(np.sort(np.concatenate([*inner, halo])), np.arange(model.n_nodes))


@pytest.mark.parametrize("parts", [2, 3])
def test_parallel_kernel_equals_serial_over_100_steps_of_the_full_web(parts):
    """fe-arms (1681 nodes, 3240 bars): positions agree to 1e-9 m, ω and H to round-off."""
    serial, parallel = _runs("fe-arms.toml", 100, parts)
    assert serial.steps == parallel.steps == 100
    assert np.abs(serial.final_positions - parallel.final_positions).max() < 1e-9
    assert np.abs(serial.final_velocities - parallel.final_velocities).max() < 1e-9
    for column in ("omega", "angular_momentum", "kinetic_energy", "strain_energy"):
        a, b = serial.history[column].to_numpy(), parallel.history[column].to_numpy()
        assert np.abs(a - b).max() <= 1e-12 * np.abs(a).max()


def test_parallel_kernel_equals_serial_with_contact_and_damping():
    """A 30 m coiled web with light stiffness damping for 0.6 s (2,896 steps, 23,000 slack–taut
    switches): eight nodes hit and stick to the hub, and the two kernels keep the same contacts
    and trajectory to 1e-9 m.

    Not longer: the kernels differ by the order of the hub-torque sum (round-off in ω), and the
    sticking contact amplifies that, by ~1e12 between 0.6 and 0.8 s on this web (measured).
    """
    model = coiled_web(side=30.0, damping_beta=1e-6)
    serial, parallel = (simulate(model, NO_TORQUE, 0.6, history_every=10, threads=threads)
                        for threads in (1, 2))  # fmt: skip
    contact_s, contact_p = serial.history.contact_nodes, parallel.history.contact_nodes
    assert contact_s.max() >= 8  # contact happened
    assert np.array_equal(contact_s, contact_p)
    assert np.array_equal(serial.final_kind, parallel.final_kind)
    assert np.abs(serial.final_positions - parallel.final_positions).max() < 1e-9
    omega_s, omega_p = serial.history.omega.to_numpy(), parallel.history.omega.to_numpy()
    assert np.abs(omega_s - omega_p).max() < 1e-12 * omega_s.max()
