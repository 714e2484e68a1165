"""Feedback laws M(ω, t) with named parameters, wrappers, and a registry by name.

The generic laws and wrappers live here; the MK-type laws are registered by
:mod:`workbench.spinweb.laws`.
"""

from .base import FeedbackLaw
from .laws import ConstantTorque, NoTorque, TabulatedTorque
from .registry import (
    LAWS,
    WRAPPERS,
    innermost,
    law_from_table,
    make_law,
    register_law,
    wrap_law,
)
from .wrappers import Delay, RateLimit, Saturation

__all__ = [
    "LAWS",
    "WRAPPERS",
    "ConstantTorque",
    "Delay",
    "FeedbackLaw",
    "NoTorque",
    "RateLimit",
    "Saturation",
    "TabulatedTorque",
    "innermost",
    "law_from_table",
    "make_law",
    "register_law",
    "wrap_law",
]
