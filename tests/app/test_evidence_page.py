"""The evidence page's figures and tables (app.evidence_figures) on real solves read back from a
store: the rest-to-rest minimum-time double integrator (bang-bang, u = +1 then −1, T = 2), Hager's
problem (the seeded solve: no control bounds), the two-phase moon lander (coast, then burn) and
web case 1 (the torque starts on its lower bound M = 0)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from dashboard_seed import BENCHMARKS, CASES

from app import evidence_figures as evidence
from workbench.jobs import run_job
from workbench.store import open_store

#: The solved case files by name (web case 1 solves in about 10 s).
FILES = {
    "min_time_double_integrator": BENCHMARKS / "min_time_double_integrator.toml",
    "hager": BENCHMARKS / "hager.toml",
    "moon_lander_two_phase": BENCHMARKS / "moon_lander_two_phase.toml",
    "web-case1": CASES / "web-case1.toml",
}
SOLVES = tuple(FILES)


@pytest.fixture(scope="module")
def solves(tmp_path_factory):
    """{name: its solve record as stored and loaded back}."""
    store = open_store(f"sqlite:///{tmp_path_factory.mktemp('evidence') / 'runs.db'}")
    ids = {name: store.save(run_job("solve", path, {})) for name, path in FILES.items()}
    records = {name: store.load(run_id) for name, run_id in ids.items()}
    store.close()
    return records


@pytest.mark.parametrize("name", SOLVES)
def test_the_variation_shown_is_the_stored_metric(solves, name):
    record = solves[name]
    shown = evidence.hamiltonian_variation(record)
    assert shown == pytest.approx(record.metrics["hamiltonian_variation"], abs=1e-12, rel=1e-12)
    title = evidence.hamiltonian_figure(record).layout.title.text
    assert title.endswith(f"(variation {record.metrics['hamiltonian_variation']:.3g})")
    rows = evidence.hamiltonian_rows(record)
    assert sorted(row["phase"] for row in rows) == sorted(record.trajectories)
    for row in rows:
        ratio = row["max H − min H"] / row["largest term |L| + Σ|λᵢfᵢ|"]
        assert row["variation"] == pytest.approx(ratio, rel=1e-12)


def test_a_run_without_stored_terms_has_no_recomputed_variation(solves):
    record = solves["hager"]
    frames = {k: f.drop(columns="hamiltonian_terms") for k, f in record.trajectories.items()}
    old = dataclasses.replace(record, trajectories=frames)
    assert evidence.hamiltonian_variation(old) is None
    assert "terms not stored" in evidence.hamiltonian_figure(old).layout.title.text


def test_the_bang_bang_arcs_obey_the_minimum_principle(solves):
    """u = +1 on [0, 1/2), −1 after: ∂H/∂u = T λ_v = 4t − 2 (λ_x = −1, λ_v' = −T λ_x, T = 2),
    ≤ 0 on the upper arc and ≥ 0 on the lower one at every node."""
    record = solves["min_time_double_integrator"]
    frame = record.trajectories["move"]
    assert np.max(np.abs(frame["switching_u"] - (4 * frame["t"] - 2))) < 1e-6
    arcs = evidence.bound_arcs(record)
    assert [(a["bound"], a["fraction obeying"]) for a in arcs] == [("upper", 1.0), ("lower", 1.0)]
    assert arcs[0]["t_start [s]"] == 0.0 and arcs[1]["t_end [s]"] == 1.0
    assert arcs[0]["t_end [s]"] < 0.5 < arcs[1]["t_start [s]"]
    assert arcs[1]["t_start [s]"] - arcs[0]["t_end [s]"] < 0.01
    # every node but the one at the switch (u = 0) sits on a bound
    assert sum(a["nodes"] for a in arcs) == len(frame) - 1


def test_the_hamiltonian_spikes_at_the_corner_of_the_control(solves):
    """The corners are the bound arcs' inner ends; H strays furthest from its median there (the
    discretisation's spike that the page explains), and the figure marks them."""
    record = solves["min_time_double_integrator"]
    arcs = evidence.bound_arcs(record)
    corners = evidence.control_corners(record)
    assert corners == [arcs[0]["t_end [s]"], arcs[1]["t_start [s]"]]
    frame = record.trajectories["move"]
    stray = np.abs(frame["hamiltonian"] - frame["hamiltonian"].median())
    assert corners[0] <= frame["t"].iloc[int(np.argmax(stray))] <= corners[1]
    figure = evidence.hamiltonian_figure(record)
    dashed = [s.x0 for s in figure.layout.shapes if s.line.color == evidence.CORNER_LINE["color"]]
    assert dashed == corners
    assert [t.name for t in figure.data] == ["move", "control corner"]


def test_case1_torque_leaves_its_lower_bound_as_the_minimum_principle_asks(solves):
    """Web case 1 (0 ≤ M ≤ 50 kN m): M = 0 from t = 0 in the coil-off phase with ∂H/∂M ≥ 0 at
    every node of the arc, then M > 0; its end is the control's corner."""
    record = solves["web-case1"]
    assert evidence.control_bounds(record)["coil-off"] == {"torque": (0.0, 50000.0)}
    arcs = evidence.bound_arcs(record)
    first = arcs[0]
    assert (first["phase"], first["control"], first["bound"]) == ("coil-off", "torque", "lower")
    assert first["t_start [s]"] == 0.0 and first["nodes"] > 10
    assert all(arc["fraction obeying"] == 1.0 for arc in arcs)
    frame = record.trajectories["coil-off"]
    on_arc = frame["t"] <= first["t_end [s]"]
    assert (frame["torque"][on_arc] <= 50000.0 * evidence.ON_BOUND).all()
    assert (frame["switching_torque"][on_arc] >= 0).all()
    assert first["t_end [s]"] in evidence.control_corners(record)


def test_a_switching_function_of_the_wrong_sign_is_counted(solves):
    record = solves["min_time_double_integrator"]
    flipped = {k: f.assign(switching_u=-f["switching_u"]) for k, f in record.trajectories.items()}
    arcs = evidence.bound_arcs(dataclasses.replace(record, trajectories=flipped))
    assert [a["fraction obeying"] for a in arcs] == [0.0, 0.0]


def test_the_switching_figure_shades_the_bound_arcs_over_the_control(solves):
    record = solves["min_time_double_integrator"]
    figure = evidence.switching_figure(record)
    frame = record.trajectories["move"]
    drawn = {trace.yaxis: np.asarray(trace.y) for trace in figure.data if trace.name == "move"}
    np.testing.assert_array_equal(drawn["y"], frame["switching_u"])
    np.testing.assert_array_equal(drawn["y2"], frame["u"])
    bound_lines = sorted(t.y[0] for t in figure.data if t.name == "control bound")
    assert bound_lines == [-1.0, 1.0]
    shaded = [(s.x0, s.x1, s.fillcolor) for s in figure.layout.shapes if s.type == "rect"]
    assert shaded == [
        (a["t_start [s]"], a["t_end [s]"], evidence.BOUND_SHADE[a["bound"]])
        for a in evidence.bound_arcs(record)
    ]


def test_an_unbounded_control_has_no_bound_arc(solves):
    record = solves["hager"]
    assert evidence.control_bounds(record) == {"main": {"u": (-np.inf, np.inf)}}
    assert evidence.bound_arcs(record) == []


def test_costates_one_row_per_state_one_trace_per_phase(solves):
    record = solves["moon_lander_two_phase"]
    figure = evidence.costate_figure(record)
    assert [figure.layout[f"yaxis{s}"].title.text for s in ("", "2", "3")] == [
        "λ_h",
        "λ_v",
        "λ_m",
    ]
    for trace in figure.data:
        state = {"y": "h", "y2": "v", "y3": "m"}[trace.yaxis]
        np.testing.assert_array_equal(trace.y, record.trajectories[trace.name][f"costate_{state}"])
    assert len(figure.data) == 2 * 3
    switch = record.trajectories["coast"]["t"].iloc[-1]
    assert [(s.x0, s.type) for s in figure.layout.shapes] == [(switch, "line")]
    # no controls in either phase: no switching function to draw
    assert evidence.switching_figure(record) is None


@pytest.mark.parametrize("name", SOLVES)
def test_the_mesh_spans_each_phase_and_its_degrees_count_the_nodes(solves, name):
    """Boundaries from t0 to tf increasing; Σ degrees + 1 = the stored nodes (segments share
    their end points, Mesh.total_nodes) = the rows of the phase's stored frame."""
    record = solves[name]
    meshes = evidence.stored_meshes(record)
    assert sorted(m["name"] for m in meshes) == sorted(record.trajectories)
    for mesh in meshes:
        frame = record.trajectories[mesh["name"]]
        edges = np.asarray(mesh["boundaries"])
        assert edges[0] == mesh["t0"] == frame["t"].iloc[0]
        assert edges[-1] == mesh["tf"] == pytest.approx(frame["t"].iloc[-1], rel=1e-12)
        assert np.all(np.diff(edges) > 0) and len(edges) == mesh["segments"] + 1
        assert sum(mesh["degrees"]) + 1 == mesh["nodes"] == len(frame)
    bars = evidence.mesh_figure(record).data
    assert [list(bar.y) for bar in bars] == [m["degrees"] for m in meshes]
    for bar, mesh in zip(bars, meshes, strict=True):
        assert sum(bar.width) == pytest.approx(mesh["tf"] - mesh["t0"], rel=1e-12)


def test_a_run_without_a_stored_mesh_has_no_mesh_figure(solves):
    record = solves["hager"]
    summary = dict(record.payload["summary"])
    summary["phases"] = [
        {k: v for k, v in p.items() if k not in ("boundaries", "degrees")}
        for p in summary["phases"]
    ]
    old = dataclasses.replace(record, payload={**record.payload, "summary": summary})
    assert evidence.stored_meshes(old) == [] and evidence.mesh_figure(old) is None


def test_the_convergence_plot_is_the_stored_mesh_history(solves):
    record = solves["min_time_double_integrator"]
    passes = record.payload["summary"]["mesh_history"]
    objective, error = evidence.convergence_figure(record).data
    assert list(objective.x) == list(error.x) == [p["nodes"] for p in passes]
    assert list(objective.y) == [p["objective"] for p in passes]
    assert list(error.y) == [p["max_error"] for p in passes]
    layout = evidence.convergence_figure(record).layout
    assert layout.yaxis2.type == "log"


def test_a_solve_without_costates_draws_none_of_them(solves):
    record = solves["hager"]
    keep = ["t", "x", "u"]
    bare = dataclasses.replace(record, trajectories={"main": record.trajectories["main"][keep]})
    assert not evidence.has_costates(bare)
    assert evidence.costate_figure(bare) is None
    assert evidence.hamiltonian_figure(bare) is None
    assert evidence.switching_figure(bare) is None
