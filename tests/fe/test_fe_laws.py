"""The compiled FE torque equals ``law.torque(omega, t)`` of the law dataclasses (issue 6, 4)."""

import numpy as np
import pytest

from workbench.laws import make_law, wrap_law
from workbench.spinweb.fe.torque_codes import compile_law, evaluate_torque

OMEGA = np.linspace(-1.5, 2.5, 81)
TIMES = [0.0, 3.0, 12.5, 40.0]
DT = 2e-4

LAWS = [
    ("none", {}),
    ("constant", {"value": 250.0}),
    ("mk", {"torque_max": 800.0, "omega_0": 2 * np.pi / 5}),
    ("mk-power", {"torque_max": 800.0, "omega_0": 1.2, "exponent": 0.5}),
    ("mk-power", {"torque_max": 800.0, "omega_0": 1.2, "exponent": 2.0}),
    ("mk-modified", {"torque_max": 3000.0, "omega_f": 3 * np.pi / 10}),
    ("tabulated", {"times": [0.0, 5.0, 20.0], "torques": [0.0, 900.0, 100.0]}),
    (
        "spool-hedgepeth",
        {"torque_max": 400.0, "release_time": 10.0, "ramp_time": 5.0, "slow_rate": 0.1,
         "fast_rate": 1.0},
    ),
]  # fmt: skip


@pytest.mark.parametrize("name,params", LAWS)
def test_compiled_torque_equals_law(name, params):
    law = make_law(name, **params)
    compiled = compile_law(law, DT)
    for t in TIMES:
        expected = np.asarray(law.torque(OMEGA, t), dtype=float) * np.ones_like(OMEGA)
        got = np.array([compiled.torque(float(w), t, DT) for w in OMEGA])
        assert np.allclose(got, expected, rtol=1e-13, atol=1e-12)


def test_saturation_wrapper():
    law = wrap_law(make_law("mk", torque_max=800.0, omega_0=1.0), {"saturation": {"upper": 300.0}})
    compiled = compile_law(law, DT)
    got = np.array([compiled.torque(float(w), 0.0) for w in OMEGA])
    assert np.allclose(got, law.torque(OMEGA, 0.0), rtol=1e-13, atol=1e-12)
    assert got.max() == 300.0


def test_delay_reads_the_omega_history():
    """M(t) = law(ω(t − τ), t − τ) with the ω history fed step by step (linear ω: exact)."""
    delay = 0.0137  # not a multiple of Δt: linear interpolation in the ring buffer
    law = wrap_law(make_law("mk", torque_max=800.0, omega_0=1.0), {"delay": {"delay": delay}})
    compiled = compile_law(law, DT)
    memory = compiled.new_memory()

    def omega(t):
        return 1.3 - 0.7 * t

    for k in range(400):
        t = k * DT
        got = evaluate_torque(compiled.program, compiled.params, memory, omega(t), t, DT)
        expected = law.torque(omega(max(t - delay, 0.0)), t)
        assert got == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_rate_limit_slews_at_max_rate():
    """A command jump is followed at the slew limit: M_a(t_k) = rate · (k − k_jump) Δt."""
    rate = 2000.0
    law = wrap_law(
        make_law("mk", torque_max=900.0, omega_0=1.0),
        {"rate_limit": {"max_rate": rate, "time_constant": 0.05}},
    )
    compiled = compile_law(law, DT)
    memory = compiled.new_memory()
    applied = []
    for k in range(600):  # ω = ω₀ (M = 0) for 100 steps, then ω = 0 (command M̂)
        w = 1.0 if k < 100 else 0.0
        applied.append(evaluate_torque(compiled.program, compiled.params, memory, w, k * DT, DT))
    applied = np.array(applied)
    assert np.all(applied[:101] == 0.0)
    ramp = rate * DT * np.arange(0, 200)
    assert np.allclose(applied[100:300], ramp, rtol=1e-12, atol=1e-9)  # slew-limited segment
    assert np.all(np.diff(applied) <= rate * DT * (1 + 1e-12))
