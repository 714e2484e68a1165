"""The declared uncertainty set of the robustness runs and its seeded sampling.

Physical parameters (J_hub, m_w, corner masses, r, ω₀) and the torque gain are dispersed by
log-normal factors exp(σ z), z ~ N(0, 1) (positive values); the controller's pure time delay is
uniform on [0, ``delay_max``]; the sensor noise is white with 1σ ``sensor_noise`` [rad/s],
a new value every ``noise_period``.  Sample i takes row i of a standard-normal matrix from
``numpy.random.default_rng(seed)`` (the delay through Φ(z)), so the first m samples are the
same in every run with the seed; its noise sequence comes from ``default_rng([seed, i])``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field
from scipy.special import ndtr

from workbench.errors import InputError
from workbench.spinweb.monte_carlo import dispersed_parameters, nominal_value
from workbench.spinweb.parameters import WebParameters

#: Parameters dispersed, in draw order.
DISPERSED = ("hub_inertia", "web_mass", "corner_mass", "hub_radius", "omega_0")


class UncertaintySet(BaseModel):
    """Relative 1σ of each parameter, the gain error, the delay range and the noise level."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    hub_inertia: float = Field(0.05, ge=0, description="relative 1σ of J_hub")
    web_mass: float = Field(0.05, ge=0, description="relative 1σ of m_w")
    corner_mass: float = Field(0.10, ge=0, description="relative 1σ of the corner masses")
    hub_radius: float = Field(0.01, ge=0, description="relative 1σ of r")
    omega_0: float = Field(0.02, ge=0, description="relative 1σ of ω₀")
    gain_error: float = Field(0.05, ge=0, description="relative 1σ of the torque gain")
    delay_max: float = Field(0.5, ge=0, description="delay ~ U[0, delay_max] [s]")
    sensor_noise: float = Field(0.005, ge=0, description="1σ of the measured ω [rad/s]")
    noise_period: float = Field(0.1, gt=0, description="time between noise values [s]")


@dataclass
class Samples:
    """Per-sample web parameters, torque gain factor, delay [s] and noise 1σ [rad/s]."""

    parameters: list[WebParameters]
    gain: np.ndarray
    delay: np.ndarray
    noise_sigma: np.ndarray
    seed: int

    def table(self) -> pd.DataFrame:
        frame = pd.DataFrame(
            {name: [getattr(p, name) for p in self.parameters] for name in DISPERSED}
        )
        frame["hub_inertia"] = [p.hub_inertia_value for p in self.parameters]
        frame["gain"], frame["delay"] = self.gain, self.delay
        return frame


def draw_samples(
    parameters: WebParameters, uncertainty: UncertaintySet, runs: int, seed: int
) -> Samples:
    """``runs`` seeded samples of the uncertainty set around ``parameters``."""
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise InputError("--samples", f"need a positive whole number of samples (got {runs!r})")
    # one row of standard normals per sample: sample i is the same for every sample count
    z = np.random.default_rng(seed).standard_normal((runs, len(DISPERSED) + 2))
    values = {
        name: nominal_value(parameters, name) * np.exp(getattr(uncertainty, name) * z[:, j])
        for j, name in enumerate(DISPERSED)
    }
    gain = np.exp(uncertainty.gain_error * z[:, -2])
    delay = uncertainty.delay_max * ndtr(z[:, -1])  # Φ(z) ~ U(0, 1)
    noise = np.full(runs, uncertainty.sensor_noise)
    return Samples(dispersed_parameters(parameters, values, runs), gain, delay, noise, seed)


def noise_sequences(seed: int, sample_ids: np.ndarray, length: int) -> np.ndarray:
    """Standard-normal noise, one row per sample id (independent of how runs are batched)."""
    return np.array(
        [np.random.default_rng([seed, int(i)]).standard_normal(length) for i in sample_ids]
    )
