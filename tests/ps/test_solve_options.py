"""Solve options: one name per tolerance, and out-of-range values as one-line input errors."""

import dataclasses

import pytest

from solvers import NLPOptions
from workbench.errors import InputError
from workbench.ps.mesh_solve import SolveOptions


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("max_mesh_iterations", 0),
        ("mesh_tol", 0.0),
        ("nlp_tol", -1e-8),
        ("objective_tol", 0.0),
        ("max_segments", 0),
        ("max_iterations", 0),
    ],
)
def test_out_of_range_options_are_one_line_input_errors(field, value):
    with pytest.raises(InputError, match=rf"^SolveOptions\.{field}: must be positive") as error:
        SolveOptions(**{field: value})
    assert "\n" not in str(error.value)


def test_degree_limits_must_be_ordered():
    with pytest.raises(InputError, match="min_degree"):
        SolveOptions(min_degree=9, max_degree=8)


def test_the_nlp_options_of_a_solve_have_the_same_names():
    """nlp_tol, max_iterations, verbose, backend_options and max_seconds (the budget) mean the
    same in both."""
    shared = {f.name for f in dataclasses.fields(NLPOptions)} & {
        f.name for f in dataclasses.fields(SolveOptions)
    }
    assert shared == {"nlp_tol", "max_iterations", "verbose", "backend_options", "max_seconds"}
