"""Feedback laws of :mod:`workbench.laws` compiled to opcodes for the numba time loop.

:func:`compile_law` turns a law dataclass and its wrappers into a program: rows (opcode, offset)
plus one flat parameter array read from ``offset``; :func:`evaluate_torque` runs it each step on
(ω, t).  The opcodes run in order: a delay replaces (ω, t) by (ω(t − τ), t − τ) from a ring
buffer of the ω history, a base law sets the command M, saturation clips it, a rate limit moves
the applied torque towards it as a first-order actuator with bounded slew (the wrappers'
meaning in ``workbench.laws.wrappers``).  Mutable state lives in ``memory``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from workbench.errors import InputError

OP_NONE = 0  # M = 0
OP_CONSTANT = 1  # M = value
OP_MK = 2  # M = M̂ (1 − ω/ω₀), Eq. 4.1
OP_MK_POWER = 3  # M = M̂ sign(d)|d|^γ, d = 1 − ω/ω₀, Eq. 4.2
OP_MK_MODIFIED = 4  # M = max(0, M̂ (1 − ω/ω_f)), Eq. 4.3
OP_SPOOL_RAMP = 5  # M = M̂ clip((t_r + t_ramp − t)/t_ramp, 0, 1) (torque part of spool-hedgepeth)
OP_TABULATED = 6  # M(t) by linear interpolation, ends held
OP_SATURATION = 10  # M = clip(M, lower, upper)
OP_RATE_LIMIT = 11  # Ṁ_a = clip((M − M_a)/τ, −rate, rate)
OP_DELAY = 12  # (ω, t) ← (ω(t − τ), max(t − τ, 0))


@njit(cache=True)
def _delayed_omega(omega, delay, dt, memory, offset, size):
    """Push ω into the ring buffer memory[offset+2 : offset+2+size]; read ω(t − τ) (linear)."""
    count = int(memory[offset])
    head = int(memory[offset + 1])
    memory[offset + 2 + head] = omega
    count = min(count + 1, size)
    memory[offset] = count
    memory[offset + 1] = (head + 1) % size
    back = delay / dt
    whole = int(math.floor(back))
    frac = back - whole
    if whole >= count - 1:  # before the first delayed sample arrives: hold ω(t₀)
        return memory[offset + 2 + (head - (count - 1)) % size]
    newer = memory[offset + 2 + (head - whole) % size]
    older = memory[offset + 2 + (head - whole - 1) % size]
    return newer + frac * (older - newer)


@njit(cache=True)
def evaluate_torque(program, params, memory, omega, t, dt):
    """Torque of the compiled law at hub rate ω and time t; advances the memory by one step."""
    torque = 0.0
    slot = 0
    for k in range(program.shape[0]):
        op = program[k, 0]
        p = program[k, 1]
        if op == OP_DELAY:
            size = int(params[p + 1])
            omega = _delayed_omega(omega, params[p], dt, memory, slot, size)
            t = max(t - params[p], 0.0)
            slot += size + 2
        elif op == OP_NONE:
            torque = 0.0
        elif op == OP_CONSTANT:
            torque = params[p]
        elif op == OP_MK:
            torque = params[p] * (1.0 - omega / params[p + 1])
        elif op == OP_MK_POWER:
            droop = 1.0 - omega / params[p + 1]
            torque = params[p] * math.copysign(abs(droop) ** params[p + 2], droop)
            if droop == 0.0:
                torque = 0.0
        elif op == OP_MK_MODIFIED:
            torque = max(0.0, params[p] * (1.0 - omega / params[p + 1]))
        elif op == OP_SPOOL_RAMP:
            share = (params[p + 1] + params[p + 2] - t) / params[p + 2]
            torque = params[p] * min(max(share, 0.0), 1.0)
        elif op == OP_TABULATED:
            n = int(params[p])
            times = params[p + 1 : p + 1 + n]
            values = params[p + 1 + n : p + 1 + 2 * n]
            torque = np.interp(t, times, values)
        elif op == OP_SATURATION:
            torque = min(max(torque, params[p]), params[p + 1])
        elif op == OP_RATE_LIMIT:
            if memory[slot] == 0.0:  # the actuator starts at the first command
                memory[slot] = 1.0
                memory[slot + 1] = torque
            applied = memory[slot + 1]
            slew = min(max((torque - applied) / params[p + 1], -params[p]), params[p])
            memory[slot + 1] = applied + dt * slew
            torque = applied
            slot += 2
    return torque


class TorqueProgram(NamedTuple):
    """What the time loop reads of a compiled law: its program, parameters and the run's memory
    (the arguments of :func:`evaluate_torque`)."""

    program: np.ndarray
    params: np.ndarray
    memory: np.ndarray


@dataclass(frozen=True)
class CompiledLaw:
    """A law as (opcode, offset) rows + parameters for :func:`evaluate_torque`."""

    name: str
    program: np.ndarray  # (k, 2) int64
    params: np.ndarray  # float64
    memory_size: int
    note: str = ""

    @classmethod
    def from_ops(cls, name: str, ops: list[tuple[int, tuple[float, ...]]], note: str = ""):
        """Assemble from (opcode, parameter tuple) pairs, inner to outer."""
        program = np.zeros((len(ops), 2), dtype=np.int64)
        params: list[float] = []
        size = 0
        for k, (op, values) in enumerate(ops):
            program[k] = (op, len(params))
            params.extend(float(v) for v in values)
            if op == OP_DELAY:
                size += int(values[1]) + 2
            elif op == OP_RATE_LIMIT:
                size += 2
        return cls(name, program, np.array(params + [0.0]), size, note)

    def new_memory(self) -> np.ndarray:
        """Fresh mutable state for one run."""
        return np.zeros(max(1, self.memory_size))

    def for_run(self) -> TorqueProgram:
        """The program with fresh memory, for :func:`~workbench.spinweb.fe.kernel.run_loop`."""
        return TorqueProgram(self.program, self.params, self.new_memory())

    def torque(self, omega: float, t: float, dt: float = 1e-3) -> float:
        """The compiled torque at (ω, t) with fresh memory (checks against ``law.torque``)."""
        return float(evaluate_torque(self.program, self.params, self.new_memory(), omega, t, dt))

    def work_bound(self, omega0: float, t_end: float) -> float:
        """Generous bound of the work ∫|M ω| dt, used by the divergence test."""
        grid = np.linspace(-2.0 * abs(omega0), 2.0 * abs(omega0), 41)
        times = np.linspace(0.0, t_end, 11)
        peak = max(abs(self.torque(float(w), float(t))) for w in grid for t in times)
        return 2.0 * peak * abs(omega0) * t_end


def _ops(law, dt: float) -> tuple[list[tuple[int, tuple[float, ...]]], list[str]]:
    """Opcodes of a law object (recursing through wrappers) and notes on what is left out."""
    name = type(law).name
    if name == "delay":
        inner, notes = _ops(law.law, dt)
        size = int(math.ceil(law.delay / dt)) + 3
        return [(OP_DELAY, (law.delay, size))] + inner, notes
    if name == "saturation":
        inner, notes = _ops(law.law, dt)
        return inner + [(OP_SATURATION, (law.lower, law.upper))], notes
    if name == "rate_limit":
        inner, notes = _ops(law.law, dt)
        return inner + [(OP_RATE_LIMIT, (law.max_rate, law.time_constant))], notes
    if name == "none":
        return [(OP_NONE, ())], []
    if name == "constant":
        return [(OP_CONSTANT, (law.value,))], []
    if name == "mk":
        return [(OP_MK, (law.torque_max, law.omega_0))], []
    if name == "mk-power":
        return [(OP_MK_POWER, (law.torque_max, law.omega_0, law.exponent))], []
    if name == "mk-modified":
        return [(OP_MK_MODIFIED, (law.torque_max, law.omega_f))], []
    if name == "spool-hedgepeth":
        params = (law.torque_max, law.release_time, law.ramp_time)
        note = "spool-hedgepeth: torque schedule applied; the hub-coiled FE web has no spools"
        return [(OP_SPOOL_RAMP, params)], [note]
    if name == "tabulated":
        return [(OP_TABULATED, (len(law.times), *law.times, *law.torques))], []
    raise InputError("law.name", f"law {name!r} has no FE translation", "use a registered law")


def compile_law(law, dt: float) -> CompiledLaw:
    """Translate a :mod:`workbench.laws` object (with wrappers) for a loop of step ``dt``."""
    ops, notes = _ops(law, dt)
    compiled = CompiledLaw.from_ops(type(law).name, ops, "; ".join(notes))
    return compiled
