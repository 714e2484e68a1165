"""Robust design: the least-effort law that meets the requirements with probability ≥ p.

The nominal design (:mod:`.designer`) sits on its active limits, so a dispersed web (the
Monte-Carlo of :mod:`.robustness`: inertia, masses, r, ω₀, torque gain, delay, sensor noise)
fails it in most samples (web case 1's modified MK-law: 91 % of 1,000).  Designs with every
limit moved inwards by a share ρ (:meth:`~workbench.spinweb.requirements.Requirements.tightened`)
form a one-parameter family whose ∫M² grows with ρ; the robust design is the one with the
smallest ρ whose success rate has a lower 95 % Wilson bound ≥ p, found by doubling ρ until a
design passes, then bisecting.  Every step uses the same samples (one seed), so the rates of
two steps differ only by the law.

Each step's Monte-Carlo is first screened up to twice the design's straightening time, where
the hub's dip and any reversal happen (:func:`~.robustness.early_failures`): the samples that
fail there fail the full run too, so where they alone put the Wilson bound below p the step
fails without its runs to t_f.

Each design is cold (from its own start inside ω ≥ ω_min), so a step is the design of
``workbench design`` with the tightened limits, whatever the search tried before.  Measured on
web case 1's modified MK-law: 4.4–7.7 s each; warm from the previous step's solution and mesh,
3.7–6.2 s, but 44 s from ρ = 0.08 to 0.16, where IPOPT's near-optimal start (μ₀ = 1e-5) on the
old point, infeasible for the new limits, crawled through 115 iterations and a restoration.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field

from workbench.spinweb.requirements import Requirements

from .designer import DesignOptions, DesignResult, make_designer
from .families import family
from .reference import ReferenceTrajectory
from .robustness import RobustnessOptions, RobustnessReport, early_failures, run_robustness
from .statistics import wilson_interval

Progress = Callable[[float, str], None] | None


class RobustDesignOptions(BaseModel):
    """Target probability, Monte-Carlo size and the search over the tightening share ρ."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    probability: float = Field(0.95, gt=0, lt=1, description="p, judged by the lower Wilson bound")
    samples: int = Field(1000, ge=10, le=100_000)
    seed: int = Field(0, ge=0)
    first_share: float = Field(0.02, gt=0, lt=0.5, description="first ρ tried after nominal")
    max_share: float = Field(0.4, gt=0, lt=0.9, description="largest ρ tried")
    bisections: int = Field(3, ge=0, le=10)


@dataclass
class RobustStep:
    """One member of the family: its share ρ, design, screened failures and Monte-Carlo outcome
    (``report`` None: the screen alone proved the rate too low)."""

    share: float
    design: DesignResult
    samples: int
    early_failures: int
    report: RobustnessReport | None = None

    @property
    def lower_bound(self) -> float:
        """The Wilson lower bound of the full run (NaN when it was not run)."""
        return float(self.report.ci95[0]) if self.report is not None else math.nan

    @property
    def lower_bound_at_most(self) -> float:
        """The Wilson lower bound if every sample the screen passed also passed the full run."""
        return wilson_interval(self.samples - self.early_failures, self.samples)[0]

    def row(self) -> dict[str, Any]:
        rate = self.report.success_rate if self.report is not None else math.nan
        return {
            "share": self.share,
            "effort_ratio": self.design.effort_ratio,
            "nominal_verdict": self.design.status,
            "early_failures": self.early_failures,
            "lower_bound_at_most": self.lower_bound_at_most,
            "success_rate": rate,
            "lower_bound": self.lower_bound,
            **self.design.parameters,
        }


@dataclass
class RobustDesign:
    """The chosen robust design (or the most robust one tried) and every step of the search."""

    probability: float
    samples: int
    steps: list[RobustStep] = field(default_factory=list)

    def passing(self) -> list[RobustStep]:
        return [s for s in self.steps if s.design.success and s.lower_bound >= self.probability]

    @property
    def chosen(self) -> RobustStep:
        """The least-effort passing step, else the most robust one (:meth:`most_robust`)."""
        passing = self.passing()
        if passing:
            return min(passing, key=lambda s: s.design.effort_ratio)
        return self.most_robust()

    def most_robust(self) -> RobustStep:
        """The step with the highest lower bound it can have (the fewest screened failures), the
        fully run one of those first."""
        return max(self.steps, key=lambda s: (-s.early_failures, s.report is not None, -s.share))

    @property
    def status(self) -> str:
        return "pass" if self.passing() else "fail"

    @property
    def success(self) -> bool:
        return self.status == "pass"

    @property
    def message(self) -> str:
        step = self.chosen
        rate, low = step.report.success_rate, step.lower_bound
        text = (
            f"ρ = {step.share:.4g}: success {rate:.1%} of {self.samples}, lower Wilson bound "
            f"{low:.1%} {'≥' if low >= self.probability else '<'} p = {self.probability:.1%}, "
            f"∫M²/J* = {step.design.effort_ratio:.4g}"
        )
        if self.status == "fail":
            text += "; no tightening tried reaches p"
            screened = [s for s in self.steps if s.report is None]
            if screened:
                text += (
                    f" ({len(screened)} of {len(self.steps)} failed by the screen to twice the "
                    "straightening time)"
                )
        return text

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame([s.row() for s in self.steps]).sort_values("share")

    def summary(self) -> dict[str, Any]:
        step = self.chosen
        return {
            "status": self.status,
            "message": self.message,
            "probability": self.probability,
            "share": step.share,
            "parameters": step.design.parameters,
            "success_rate": step.report.success_rate,
            "lower_bound": step.lower_bound,
            "effort_ratio": step.design.effort_ratio,
            "steps": self.to_dataframe().to_dict(orient="records"),
        }


def robust_design(
    law: str,
    reference: ReferenceTrajectory,
    req: Requirements,
    options: RobustDesignOptions | None = None,
    design_options: DesignOptions | None = None,
    progress: Progress = None,
) -> RobustDesign:
    """The search of the module docstring."""
    options = options or RobustDesignOptions()
    monte_carlo = RobustnessOptions(
        samples=options.samples,
        seed=options.seed,
        delay_grid=(0.0,),
        scale_grid=(1.0,),
        margin_samples=1,
    )
    outcome = RobustDesign(options.probability, options.samples)

    def member(share: float) -> RobustStep:
        if progress is not None:
            progress(min(0.95, len(outcome.steps) / 8), f"robust design: ρ = {share:.4g}")
        designer = make_designer(law, reference, req.tightened(share), design_options)
        design = designer.design().judged_against(req)
        built = family(law).build(list(design.parameters.values()), reference)
        straight = design.run.straight_time
        until = 2 * straight if straight is not None else req.final_time
        screen = until < req.final_time
        failed = (
            early_failures(built, reference.parameters, req, monte_carlo, until) if screen else []
        )
        step = RobustStep(share, design, options.samples, int(np.count_nonzero(failed)))
        if step.lower_bound_at_most >= options.probability:
            step.report = monte_carlo_of(built)
        outcome.steps.append(step)
        return step

    def monte_carlo_of(built) -> RobustnessReport:
        return run_robustness(
            built,
            reference.parameters,
            req.final_time,
            monte_carlo,
            requirements=req,
            target=options.probability,
        )

    def passes(step: RobustStep) -> bool:
        return step.design.success and step.lower_bound >= options.probability

    low, high = 0.0, None
    share = options.first_share
    if not passes(member(0.0)):
        while share <= options.max_share:
            if passes(member(share)):
                high = share
                break
            low, share = share, 2 * share
        if high is not None:
            for _ in range(options.bisections):
                middle = 0.5 * (low + high)
                if passes(member(middle)):
                    high = middle
                else:
                    low = middle
    if not outcome.passing():
        fallback = outcome.most_robust()
        if fallback.report is None:
            fallback.report = monte_carlo_of(
                family(law).build(list(fallback.design.parameters.values()), reference)
            )
    if progress is not None:
        progress(1.0, f"robust design: {outcome.status}")
    return outcome
