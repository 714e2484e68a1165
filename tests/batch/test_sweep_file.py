"""Sweep files: axes as lists, ranges, products and zips; neighbours; keys; bad input."""

import pytest
from batch_helpers import TWENTY_POINTS, write_sweep

from workbench.batch import load_sweep
from workbench.errors import InputError
from workbench.store import run_key


def test_a_product_of_a_list_and_a_range_expands_in_order(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, "grid", TWENTY_POINTS))
    assert len(sweep.points) == 20 and sweep.command == "simulate"
    assert sweep.parameters == ["simulation.t_end", "law.torque_max"]
    first, second, sixth = sweep.points[0], sweep.points[1], sweep.points[5]
    assert first.values == {"simulation.t_end": 10.0, "law.torque_max": 2000.0}
    assert second.values == {"simulation.t_end": 10.0, "law.torque_max": 2500.0}
    assert sixth.values == {"simulation.t_end": 15.0, "law.torque_max": 2000.0}
    assert first.case["simulation"]["t_end"] == 10.0 and first.case["law"]["torque_max"] == 2000
    # neighbours are one step back on the last axis, never across rows
    assert [p.neighbour for p in sweep.points[:6]] == [None, 0, 1, 2, 3, None]
    assert first.key == run_key("simulate", first.case, {})
    assert len({p.key for p in sweep.points}) == 20


def test_a_parameter_with_a_source_keeps_it_and_zip_moves_axes_together(tmp_path):
    body = """
command = "simulate"
combine = "product"
[[axis]]
parameter = "parameters.hub_radius"
start = 6.0
stop = 7.0
step = 0.5
[[axis]]
zip = [{ parameter = "law.torque_max", values = [2000.0, 3000.0] },
       { parameter = "simulation.t_end", values = [30.0, 60.0] }]
"""
    sweep = load_sweep(write_sweep(tmp_path, "zipped", body))
    assert len(sweep.points) == 6  # 3 radii (stop inclusive) × 2 zipped pairs
    point = sweep.points[3]
    assert point.values == {"parameters.hub_radius": 6.5, "law.torque_max": 3000.0,
                            "simulation.t_end": 60.0}  # fmt: skip
    assert point.case["parameters"]["hub_radius"] == {"value": 6.5, "source": "thesis"}
    zipped = load_sweep(write_sweep(tmp_path, "z", body.replace('"product"', '"zip"').replace(
        "stop = 7.0", "stop = 6.5")))  # fmt: skip
    assert [p.neighbour for p in zipped.points] == [None, 0]
    assert [p.values["parameters.hub_radius"] for p in zipped.points] == [6.0, 6.5]


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        (TWENTY_POINTS.replace("simulation.t_end", "simulation.t_ed"), "axis simulation.t_ed"),
        (TWENTY_POINTS.replace("law.torque_max", "law.torque_mx"), "unknown parameter of law"),
        (TWENTY_POINTS.replace("[10.0, 15.0, 20.0, 25.0]", "[]"), "the axis is empty"),
        (TWENTY_POINTS.replace("num = 5", "num = 0"), "the axis is empty"),
        (TWENTY_POINTS.replace("stop = 4000.0\nnum = 5", "stop = 1000.0\nstep = 500.0"), "empty"),
        (TWENTY_POINTS.replace('command = "simulate"', 'command = "dance"'), "command"),
        (TWENTY_POINTS + "\nspeed = 3\n", "speed"),
        (TWENTY_POINTS.replace("num = 5", "num = 5\nstep = 1.0"), "one of num, step"),
        (TWENTY_POINTS.replace("[10.0, 15.0, 20.0, 25.0]", "[10.0, -5.0]"), "t_end"),
    ],
)
def test_bad_sweep_files_give_one_line_naming_the_field(tmp_path, body, expected):
    with pytest.raises(InputError, match=expected) as error:
        load_sweep(write_sweep(tmp_path, "bad", body))
    assert "\n" not in str(error.value) and str(tmp_path) in str(error.value)


def test_zipped_axes_of_different_lengths_and_a_missing_case_are_errors(tmp_path):
    body = """
command = "simulate"
[[axis]]
zip = [{ parameter = "law.torque_max", values = [2000.0, 3000.0] },
       { parameter = "simulation.t_end", values = [30.0] }]
"""
    with pytest.raises(InputError, match="differ in length"):
        load_sweep(write_sweep(tmp_path, "zip", body))
    with pytest.raises(InputError, match="not found"):
        load_sweep(write_sweep(tmp_path, "nocase", TWENTY_POINTS, case=tmp_path / "none.toml"))


def test_the_shipped_sweeps_load_and_expand():
    from batch_helpers import ROOT

    case1 = load_sweep(ROOT / "problems" / "sweeps" / "case1-omega.toml")
    assert case1.command == "solve" and len(case1.points) == 9 and case1.warm_start
    assert [p.neighbour for p in case1.points[3:6]] == [None, 3, 4]  # chains along omega_f
    omega_f = [p.values["parameters.omega_f"] for p in case1.points[:3]]
    assert omega_f[1] == pytest.approx(0.3 * 3.141592653589793, rel=1e-12)  # case 1's ω_f
    assert case1.points[4].case["parameters"]["omega_min"]["value"] == 3.141592653589793 / 20
    mk = load_sweep(ROOT / "problems" / "sweeps" / "mk-deployment.toml")
    assert mk.command == "simulate" and len(mk.points) == 16
    assert [p.values["law.torque_max"] for p in mk.points[:4]] == [2000.0, 3000.0, 4000.0, 5000.0]
