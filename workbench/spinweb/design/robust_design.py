"""Robust design: the least-effort law that meets the requirements with probability ≥ p.

The nominal design (:mod:`.designer`) sits on its active limits, so a dispersed web (the
Monte-Carlo of :mod:`.robustness`: inertia, masses, r, ω₀, torque gain, delay, sensor noise)
fails it about half the time.  Designs with every limit moved inwards by a share ρ
(:meth:`~workbench.spinweb.requirements.Requirements.tightened`) form a one-parameter family
whose ∫M² grows with ρ; the robust design is the one with the smallest ρ whose success rate has
a lower 95 % Wilson bound ≥ p, found by doubling ρ until a design passes, then bisecting.  Every
step uses the same samples (one seed), so the rates of two steps differ only by the law.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import pandas as pd
from pydantic import BaseModel, ConfigDict, Field

from workbench.spinweb.requirements import Requirements

from .designer import DesignOptions, DesignResult, make_designer
from .families import family
from .reference import ReferenceTrajectory
from .robustness import RobustnessOptions, RobustnessReport, run_robustness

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
    """One member of the family: its share ρ, design and Monte-Carlo outcome."""

    share: float
    design: DesignResult
    report: RobustnessReport

    @property
    def lower_bound(self) -> float:
        return float(self.report.ci95[0])

    def row(self) -> dict[str, Any]:
        return {
            "share": self.share,
            "effort_ratio": self.design.effort_ratio,
            "nominal_verdict": self.design.status,
            "success_rate": self.report.success_rate,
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
        """The least-effort passing step, else the one with the highest lower bound."""
        passing = self.passing()
        if passing:
            return min(passing, key=lambda s: s.design.effort_ratio)
        return max(self.steps, key=lambda s: s.lower_bound)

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
    previous = None

    def member(share: float) -> RobustStep:
        nonlocal previous
        if progress is not None:
            progress(min(0.95, len(outcome.steps) / 8), f"robust design: ρ = {share:.4g}")
        designer = make_designer(law, reference, req.tightened(share), design_options)
        design = designer.design(previous=previous).judged_against(req)
        previous = design.solution or previous
        built = family(law).build(list(design.parameters.values()), reference)
        report = run_robustness(
            built,
            reference.parameters,
            req.final_time,
            monte_carlo,
            requirements=req,
            target=options.probability,
        )
        step = RobustStep(share, design, report)
        outcome.steps.append(step)
        return step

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
    if progress is not None:
        progress(1.0, f"robust design: {outcome.status}")
    return outcome
