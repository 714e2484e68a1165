"""The Compare page's data and the take-away files, without a browser: which runs compare,
differences against a reference (checked against an interpolation written out here from the
stored trajectories), the table's values against the store, the trajectory CSV and zip read
back, figure file names and the URL state of the top-bar links."""

from __future__ import annotations

import base64
import copy
import io
import zipfile

import numpy as np
import pandas as pd
import pytest

from app.compare_data import (
    MAX_RUNS,
    MISSING,
    column_labels,
    comparison_rows,
    compatibility_problem,
    difference_frame,
    rows_csv,
)
from app.downloads import trajectories_csv, trajectories_download, trajectory_file_name
from app.figures import (
    OPTIMAL_LINE,
    QUANTITIES,
    figure_name,
    graph_config,
    hover_template,
    overlay_figure,
    overlay_histories,
)
from app.layout import PAGES, keep_runs_in_links, runs_search
from workbench.store import open_store


@pytest.fixture(scope="module")
def records(seeded):
    url, ids = seeded
    store = open_store(url)
    loaded = {name: store.load(run_id) for name, run_id in ids.items()}
    store.close()
    return loaded


def test_a_run_minus_itself_is_zero(records):
    difference = difference_frame(records["design"], records["design"])
    assert {"omega", "alpha", "L", "torque"} <= set(difference)
    assert len(difference) == len(records["design"].trajectories["closed_loop"]["t"].unique())
    assert (difference.drop(columns="t").to_numpy() == 0).all()


def test_difference_is_the_other_run_interpolated_on_the_reference_grid(records):
    solve, design = records["demo-solve"], records["design"]
    phases = [solve.trajectories["coil-off"], solve.trajectories["straight"]]
    t_ref = np.concatenate([phase["t"].to_numpy() for phase in phases])
    omega_ref = np.concatenate([phase["omega"].to_numpy() for phase in phases])
    torque_ref = np.concatenate([phase["torque"].to_numpy() for phase in phases])
    _, first = np.unique(t_ref[::-1], return_index=True)  # a junction time once (later phase)
    keep = np.sort(len(t_ref) - 1 - first)
    loop = design.trajectories["closed_loop"]
    inside = (t_ref[keep] >= loop["t"].min()) & (t_ref[keep] <= loop["t"].max())
    t = t_ref[keep][inside]
    expected_omega = np.interp(t, loop["t"], loop["omega"]) - omega_ref[keep][inside]
    expected_torque = np.interp(t, loop["t"], loop["torque"]) - torque_ref[keep][inside]
    difference = difference_frame(solve, design)
    assert np.array_equal(difference["t"], t)
    assert np.allclose(difference["omega"], expected_omega, rtol=0, atol=1e-12)
    assert np.allclose(difference["torque"], expected_torque, rtol=0, atol=1e-9)
    assert "L" not in difference  # the solve has no L history: no difference is invented
    assert np.abs(difference["omega"]).max() > 1e-3  # the two runs do differ


def test_compatible_kinds_and_the_one_line_refusals(records):
    assert (
        compatibility_problem([records["design"], records["demo-solve"], records["web-mk"]]) is None
    )
    assert compatibility_problem([records["fe"], records["yoyo"]]) is None
    refused = compatibility_problem([records["fe"], records["design"]])
    assert "design run" in refused and "FE runs compare with fe and simulate runs only" in refused
    other_model = compatibility_problem([records["yoyo"], records["solve"]])
    assert "hager" in other_model and "compare runs of one model" in other_model
    assert "choose 2 to 6" in compatibility_problem([records["yoyo"]])
    too_many = compatibility_problem([records["yoyo"]] * (MAX_RUNS + 1))
    assert f"at most {MAX_RUNS}" in too_many


def test_table_holds_the_stored_values_and_a_dash_where_a_run_has_none(records):
    runs = [records["design"], records["demo-solve"], records["robust"]]
    labels = column_labels(runs)
    rows = comparison_rows(runs, labels)
    by_item = {(row["section"], row["item"]): row for row in rows}
    assert [by_item[("run", "run id")][label] for label in labels] == [r.run_id for r in runs]
    for record, label in zip(runs, labels, strict=True):
        for name, value in (record.payload.get("parameters") or {}).items():
            assert by_item[("parameter", name)][label] == value
        for name, value in record.metrics.items():
            if name.startswith("margin_"):
                continue
            expected = value if np.isfinite(value) else MISSING
            assert by_item[("metric", name)][label] == expected
    # omega_f is a parameter of the modified MK-law only: the others show a dash, never nan
    assert by_item[("parameter", "omega_f")][labels[1]] == MISSING
    assert by_item[("parameter", "omega_f")]["unit"] == "rad/s"
    verdicts = runs[0].payload["verdicts"]
    for name, entry in verdicts.items():
        margin = next(row for key, row in by_item.items() if key[1].startswith(f"{name} margin"))
        assert margin[labels[0]] == entry["margin"] and margin["unit"] == entry["unit"]
        assert margin[labels[1]] == MISSING
    read = pd.read_csv(io.StringIO(rows_csv(rows)), dtype=str, keep_default_na=False)
    assert list(read.columns) == ["section", "item", "unit", *labels]
    assert "nan" not in rows_csv(rows).lower().split(",")


def test_trajectory_csv_reads_back_as_the_stored_histories(records):
    for name in ("demo-solve", "design", "fe"):
        record = records[name]
        read = pd.read_csv(io.StringIO(trajectories_csv(record)))
        stored = {key: frame for key, frame in record.trajectories.items() if "t" in frame}
        assert list(dict.fromkeys(read["history"])) == list(stored)
        for history, frame in stored.items():
            part = read[read["history"] == history].reset_index(drop=True)
            for column in frame.columns:
                if pd.api.types.is_numeric_dtype(frame[column]):
                    kept = np.allclose(
                        part[column], frame[column], rtol=1e-12, atol=0, equal_nan=True
                    )
                    assert kept, (name, history, column)  # NaN where the run has no value


def test_several_runs_download_as_a_zip_of_one_csv_each(records):
    runs = [records["design"], records["web-mk"]]
    data = trajectories_download(runs)
    assert data["filename"] == "trajectories-2-runs.zip" and data["base64"]
    archive = zipfile.ZipFile(io.BytesIO(base64.b64decode(data["content"])))
    assert archive.namelist() == [trajectory_file_name(record) for record in runs]
    assert len(set(archive.namelist())) == 2
    for record, member in zip(runs, archive.namelist(), strict=True):
        assert record.run_id[:8] in member and member.endswith("-trajectories.csv")
        assert archive.read(member).decode() == trajectories_csv(record)
    single = trajectories_download(runs[1:])
    assert single["filename"].endswith("-trajectories.csv") and not single["base64"]


def test_figure_file_names_say_what_is_drawn(records):
    name = figure_name("compare", [records["design"], records["demo-solve"]])
    what, design, solve = name.split("_")
    assert what == "compare" and design.startswith("web-case1-") and "mk-modified" in design
    assert solve.startswith("web-design-demo-") and "solve" in solve
    assert set(name) <= set("abcdefghijklmnopqrstuvwxyz0123456789-._")
    config = graph_config(name + "_omega")
    assert config["toImageButtonOptions"]["filename"] == name + "_omega"
    assert config["displaylogo"] is False


def test_top_bar_links_keep_the_chosen_runs():
    links = keep_runs_in_links("?runs=a,b&ref=b")
    hrefs = dict(zip([path for path, _ in PAGES], links, strict=True))
    assert hrefs["/trajectories"] == "/trajectories?runs=a,b"
    assert hrefs["/compare"] == "/compare?runs=a,b"
    assert hrefs["/"] == "/" and hrefs["/runs"] == "/runs"
    assert runs_search(["a", "b"], ref="b") == "?runs=a,b&ref=b"
    assert runs_search([]) == ""


def test_the_optimal_solution_is_drawn_once_and_not_beside_its_solve(records):
    design, solve = records["design"], records["demo-solve"]
    optimal = [h for h in overlay_histories([design, design]) if h["line"] == OPTIMAL_LINE]
    assert len(optimal) == 1
    # the stand-in solve's phases are the design's optimal history: the solve is the optimum
    beside = overlay_histories([solve, design])
    assert [h for h in beside if h["line"] == OPTIMAL_LINE] == []
    assert len(beside) == len(solve.trajectories) + 1  # two phases and the closed loop
    # a real solve stores its junction sample in both phases; the law's optimal history once
    optimal_frame = design.trajectories["optimal"]
    half = len(optimal_frame) // 2
    joined = copy.deepcopy(solve)
    joined.trajectories = {"coil-off": optimal_frame[: half + 1], "straight": optimal_frame[half:]}
    beside = overlay_histories([joined, design])
    assert [h for h in beside if h["line"] == OPTIMAL_LINE] == []


def test_hover_text_gives_each_value_with_its_unit(records):
    """Every overlay trace's hover names the axis's symbol and unit ("ω = … rad/s")."""
    figure = overlay_figure([records["design"], records["demo-solve"]], ("omega", "torque"))
    titles = {"y": QUANTITIES["omega"][1], "y2": QUANTITIES["torque"][1]}
    for trace in figure.data:
        symbol, unit = titles[trace.yaxis].removesuffix("]").split(" [")
        assert trace.hovertemplate.startswith(f"t = %{{x:.5g}} s, {symbol} = %{{y:.6g}} {unit}")
    assert (
        hover_template("ratio [-]")
        == "t = %{x:.5g} s, ratio = %{y:.6g}<extra>%{fullData.name}</extra>"
    )
