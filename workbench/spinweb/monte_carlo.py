"""Monte-Carlo dispersion of a hub-coiled physics case, run as one vectorised batch."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from workbench.errors import InputError
from workbench.laws import innermost
from workbench.sim.batch import BatchResult, run_batch, stack_constants

from .cases import PhysicsCase
from .models import HUB_COILED
from .parameters import WebParameters, web_parameters_from_table


def sample_cases(
    case: PhysicsCase, runs: int, spread: Mapping[str, float], seed: int = 0
) -> tuple[list[WebParameters], dict[str, np.ndarray]]:
    """Per-run parameters and law-field samples: each named value times exp(σ z), z ~ N(0, 1).

    Keys are parameter names or ``law.<field>``; the log-normal factor keeps values positive,
    and every sample is validated (an unphysical one, e.g. L₀ ≥ L_max, is an InputError).
    """
    if runs < 1:
        raise InputError("runs", f"need at least one run (got {runs})")
    rng = np.random.default_rng(seed)
    base = innermost(case.law)
    law_fields = {f.name for f in dataclasses.fields(base)}
    params_samples: dict[str, np.ndarray] = {}
    law_samples: dict[str, np.ndarray] = {}
    for key, sigma in spread.items():
        if not sigma >= 0:
            raise InputError(f"spread.{key}", f"must be >= 0 (got {sigma!r})")
        factor = np.exp(sigma * rng.standard_normal(runs))
        if key.startswith("law."):
            name = key.removeprefix("law.")
            if name not in law_fields:
                raise InputError(f"spread.{key}", f"law {base.name!r} has no field {name!r}")
            law_samples[name] = getattr(base, name) * factor
        else:
            params_samples[key] = nominal_value(case.parameters, key) * factor
    params = dispersed_parameters(case.parameters, params_samples, runs)
    return params, {**params_samples, **{f"law.{k}": v for k, v in law_samples.items()}}


def nominal_value(parameters: WebParameters, key: str) -> float:
    """The nominal float value of a parameter that can be dispersed (J_hub resolved)."""
    if key not in WebParameters.model_fields:
        raise InputError(f"spread.{key}", "not a parameter nor a law.<field>")
    nominal = parameters.hub_inertia_value if key == "hub_inertia" else getattr(parameters, key)
    if not isinstance(nominal, float):
        raise InputError(f"spread.{key}", "only float parameters can be dispersed")
    return nominal


def dispersed_parameters(
    parameters: WebParameters, samples: Mapping[str, np.ndarray], runs: int
) -> list[WebParameters]:
    """``runs`` validated copies of ``parameters`` with the sampled values put in."""
    nominal = parameters.model_dump()
    return [
        web_parameters_from_table(
            {**nominal, **{k: float(v[i]) for k, v in samples.items()}}, where=f"sample {i}"
        )
        for i in range(runs)
    ]


def monte_carlo(
    case: PhysicsCase,
    runs: int,
    spread: Mapping[str, float],
    seed: int = 0,
    rtol: float = 1e-8,
    atol: float = 1e-8,
    progress: bool = False,
) -> BatchResult:
    """Run ``runs`` dispersed copies of a hub-coiled case; the table adds the sampled values."""
    if case.model.kind != "hub-coiled":
        raise InputError("[model] kind", "Monte-Carlo batches run the hub-coiled model")
    params, samples = sample_cases(case, runs, spread, seed)
    starts = [case.initial_state(p) for p in params]
    x0 = np.array([x for x, _ in starts])
    constants = stack_constants([p.constants() for p in params])
    law = _law_with_arrays(case.law, {k[4:]: v for k, v in samples.items() if k.startswith("law.")})
    result = run_batch(
        HUB_COILED,
        constants,
        law,
        x0,
        [regime for _, regime in starts],
        case.simulation.t_end,
        rtol=rtol,
        atol=atol,
        stop_on_hub_reversal=case.simulation.stop_on_hub_reversal,
        progress=progress,
    )
    for key, values in samples.items():
        result.table[key] = values
    return result


def _law_with_arrays(law, values: Mapping[str, np.ndarray]):
    """The law tree with the base law's fields replaced by per-run arrays."""
    if hasattr(law, "law"):
        return dataclasses.replace(law, law=_law_with_arrays(law.law, values))
    return dataclasses.replace(law, **values) if values else law
