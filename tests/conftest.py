"""Test-wide settings: the temporary store, the markers set here (slow, browser, postgres), and
the one policy for a missing external piece (Chromium, PostgreSQL, the optional NLP backends).

Every test run writes its runs to a temporary store, never workbench.db.  The markers are
registered in pyproject.toml; README.md ("Tests") says what each means.
"""

import functools
import os
import shutil
import tempfile
from glob import glob
from pathlib import Path

import pytest

_STORE_FOLDER = tempfile.TemporaryDirectory(prefix="workbench-test-store-")
os.environ["WORKBENCH_DB"] = f"sqlite:///{Path(_STORE_FOLDER.name) / 'workbench.db'}"


def missing(piece: str) -> None:
    """The policy: under CI=true a missing piece fails the test, elsewhere it skips it."""
    message = f"{piece} (`make setup` installs it)"
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true and {message}", pytrace=False)
    pytest.skip(message)


@functools.cache
def _browser_missing() -> str | None:
    if shutil.which("chromium") and shutil.which("chromedriver"):
        return None
    return "no chromium and chromium-driver (.ci/apt-packages.d/browser.txt)"


@functools.cache
def _postgres_missing() -> str | None:
    if glob("/usr/lib/postgresql/*/bin/pg_ctl"):
        return None
    return "no PostgreSQL server binaries (.ci/apt-packages.d/postgres.txt)"


@functools.cache
def _backends_missing() -> str | None:
    from solvers import BACKENDS

    reasons = [BACKENDS[name].unavailable_reason() for name in ("cyipopt", "pyomo")]
    found = [reason for reason in reasons if reason]
    return f"optional NLP backends missing: {'; '.join(found)}" if found else None


#: Each marker of an external piece and the check that says what is missing (None: present).
EXTERNAL = {
    "browser": _browser_missing,
    "postgres": _postgres_missing,
    "backends": _backends_missing,
}


#: Slow tests (module, test, or one parameter of a test): above about 2 s each as measured with
#: ``pytest --durations`` on the shared 2-core machine, or built on a case solve, a Dask cluster,
#: an FE run or a 1,000-run store.  ``make test-fast`` leaves them out.
SLOW = (
    "tests/app/test_dashboard_casework.py::test_every_shipped_case_is_valid_and_has_equations",
    "tests/app/test_dashboard_casework.py::test_validation_is_the_cli_loaders_and_names_the_field[cases/yoyo.toml-parameters/initial_length/value-1000-load_case]",
    "tests/app/test_dashboard_laws.py",
    "tests/app/test_dashboard_runs_paging.py",
    "tests/app/test_dashboard_serve.py::test_serve_uses_the_given_store",
    "tests/app/test_dashboard_serve.py::test_serve_with_a_bad_store_url_is_a_one_line_error",
    "tests/app/test_plotly_bundle.py::test_every_trace_type_the_pages_draw_is_in_the_bundle",
    "tests/app/test_web_deployment.py",
    "tests/batch/test_sweep_file.py::test_the_shipped_sweeps_load_and_expand",
    "tests/batch/test_sweeps_on_dask.py",
    "tests/design/test_commands.py::test_fit_prints_the_spool_law_fitted_to_its_simulated_run",
    "tests/design/test_commands.py::test_robust_exits_0_when_the_lower_bound_reaches_the_target",
    "tests/design/test_commands.py::test_robust_prints_success_rate_interval_and_margins",
    "tests/design/test_demo_summary.py",
    "tests/design/test_design_aid.py::test_margin_is_cut_where_larger_scales_fail",
    "tests/design/test_design_aid.py::test_recommendation_is_the_least_robust_scale_plus_the_margin",
    "tests/design/test_export_sweep.py::test_export_of_a_fit_sweep_has_one_row_per_stored_point",
    "tests/design/test_fitting.py::test_closed_loop_fit_is_never_worse_than_its_start",
    "tests/design/test_fitting.py::test_closed_loop_fit_recovers_the_law_from_a_perturbed_start",
    "tests/design/test_fitting.py::test_curve_fit_recovers_a_modified_mk_law",
    "tests/design/test_fitting.py::test_pipeline_closed_loop_mode_recovers_both_parameters",
    "tests/design/test_fitting.py::test_spool_law_fitted_to_a_simulated_spool_run",
    "tests/design/test_robustness.py::test_monte_carlo_with_a_fixed_seed_is_reproducible_bit_for_bit",
    "tests/design/test_robustness.py::test_sampled_batch_agrees_with_the_event_simulator",
    "tests/design/test_sampled_batch.py::test_a_lane_that_recoils_is_reported_like_the_event_simulator",
    "tests/design/test_table.py::test_export_command_reads_fit_runs_from_the_store",
    "tests/design/test_validation.py::test_figure_shows_the_optimum_and_each_law_side_by_side",
    "tests/design/test_validation.py::test_torque_switched_off_early_leaves_an_undamped_arm_oscillation",
    "tests/fe/test_fe_cli.py::test_fe_json_reports_the_run",
    "tests/fe/test_fe_consistency.py::test_consistency_case_against_the_analytical_model",
    "tests/fe/test_fe_consistency.py::test_point_mass_limit_agrees_with_the_analytical_model",
    "tests/fe/test_fe_parallel.py::test_parallel_kernel_equals_serial_with_contact_and_damping",
    "tests/fe/test_fe_physics.py::test_numba_loop_equals_numpy_step_through_contact",
    "tests/hardening/test_fuzz.py",
    "tests/hardening/test_limits.py::test_dashboard_validation_has_a_time_and_a_memory_budget",
    "tests/hardening/test_load.py",
    "tests/hardening/test_quiet.py",
    "tests/main/test_main_job.py",
    "tests/ocp/test_casefile_errors.py::test_cli_reports_bad_input_in_one_line_with_exit_code_2",
    "tests/ocp/test_casefile_errors.py::test_infeasible_problem_is_a_result_not_a_traceback",
    "tests/ocp/test_expression_parser.py::test_generated_expressions_match_an_independent_evaluator",
    "tests/ocp/test_expression_parser.py::test_random_text_never_crashes",
    "tests/optimal/test_spool_case.py",
    "tests/optimal/test_web_backends.py",
    "tests/optimal/test_web_case1.py",
    "tests/optimal/test_web_case_language.py::test_the_presets_restated_in_the_language_keep_their_optima",
    "tests/optimal/test_web_diagnosis.py::test_continuation_in_omega_min_reaches_the_direct_optimum",
    "tests/optimal/test_web_diagnosis.py::test_elastic_solve_infeasible_when_the_hub_must_reverse",
    "tests/optimal/test_web_examples.py",
    "tests/optimal/test_web_diagnosis.py::test_elastic_solve_names_the_omega_floor_and_its_shortfall_is_tight",
    "tests/optimal/test_web_diagnosis.py::test_elastic_solve_of_a_feasible_case_needs_no_slack",
    "tests/physics/test_spinweb_cli.py::test_divergence_exits_1_with_a_status",
    "tests/physics/test_spinweb_dynamics.py::test_mirrored_coiling_mirrors_the_trajectory",
    "tests/physics/test_spinweb_dynamics.py::test_simulated_coil_off_agrees_with_plain_solve_ivp",
    "tests/physics/test_spinweb_dynamics.py::test_straight_regime_conserves_h_and_e_without_torque",
    "tests/physics/test_spinweb_dynamics.py::test_uncontrolled_web_coils_off_and_on_at_least_twice_in_300_s",
    "tests/physics/test_spinweb_laws.py::test_delay_shifts_an_open_loop_torque_exactly",
    "tests/physics/test_spinweb_laws.py::test_delayed_feedback_uses_the_omega_measured_one_delay_earlier",
    "tests/physics/test_spinweb_laws.py::test_rate_limit_bounds_the_slew_and_tracks_the_command",
    "tests/physics/test_spinweb_laws.py::test_saturation_clips_the_applied_torque",
    "tests/physics/test_spinweb_simulation.py::test_batch_agrees_with_the_event_simulator",
    "tests/physics/test_spinweb_simulation.py::test_blow_up_is_diverged_with_the_time_reached",
    "tests/physics/test_spinweb_simulation.py::test_requirement_curve_table_and_figure",
    "tests/physics/test_spinweb_simulation.py::test_spool_hedgepeth_deploys_to_full_length_and_tracks_the_rate_schedule",
    "tests/physics/test_spinweb_simulation.py::test_spool_model_with_locked_length_is_the_straight_arm_model",
    "tests/physics/test_spool_locked.py",
    "tests/ps/test_lgl.py::test_differentiation_error_scales_like_n_squared_eps[512]",
    "tests/ps/test_lgl.py::test_nodes_within_a_few_ulp_of_mpmath[1024]",
    "tests/ps/test_lgl.py::test_nodes_within_a_few_ulp_of_mpmath[256]",
    "tests/ps/test_lgl.py::test_weights_match_mpmath_and_integrate_polynomials[1024]",
    "tests/ps/test_optimality_evidence.py::test_figure_draws_the_analytic_hager_solution_and_the_convergence_table",
    "tests/ps/test_optimality_evidence.py::test_solve_plot_option_writes_the_figures",
    "tests/ps/test_verification.py::test_user_guess_function_fills_the_start_point",
    "tests/shells/test_shells_benchmarks.py::test_gmsh_unstructured_roof_within_two_percent",
    "tests/shells/test_shells_benchmarks.py::test_hybrid_is_most_accurate_and_least_mesh_sensitive_on_perturbed_hemisphere",
    "tests/shells/test_shells_benchmarks.py::test_hybrid_within_two_percent_on_finest_structured_mesh",
    "tests/shells/test_shells_benchmarks.py::test_plate_centre_deflection_coefficient_within_one_percent",
    "tests/shells/test_shells_cli.py::test_json_records_match_direct_solves",
    "tests/solvers/test_backends.py::test_an_iteration_limit_reports_not_converged",
    "tests/solvers/test_backends.py::test_backend_agrees_with_the_default_backend",
    "tests/solvers/test_backends.py::test_vector_fields_several_phases_and_linkages",
    "tests/store/test_commands_store.py::test_batch_command_runs_a_sweep_and_names_an_unreachable_scheduler",
    "tests/store/test_commands_store.py::test_runs_lists_and_show_prints_a_stored_run",
    "tests/store/test_commands_store.py::test_simulate_stores_its_run_and_reuses_it_for_the_same_key",
    "tests/store/test_store.py::test_a_run_killed_in_the_middle_of_saving_leaves_no_row",
    "tests/store/test_store.py::test_two_processes_writing_at_once_lose_nothing",
)


def _is_slow(nodeid: str) -> bool:
    return any(nodeid == entry or nodeid.startswith((entry + "::", entry + "[")) for entry in SLOW)


def pytest_collection_modifyitems(items):
    """The ``slow`` list; tests on the Chromium fixture are ``browser``; PostgreSQL variants
    ``postgres``."""
    for item in items:
        if _is_slow(item.nodeid):
            item.add_marker(pytest.mark.slow)
        if "browser" in item.fixturenames:
            item.add_marker(pytest.mark.browser)
        params = getattr(item, "callspec", None)
        on_postgres = params is not None and params.params.get("any_store_url") == "postgresql"
        if on_postgres or "postgres_server" in item.fixturenames:
            item.add_marker(pytest.mark.postgres)


def pytest_runtest_setup(item):
    for marker, check in EXTERNAL.items():
        if item.get_closest_marker(marker) is not None:
            reason = check()
            if reason is not None:
                missing(reason)


@pytest.fixture(scope="session")
def missing_piece():
    """:func:`missing`, for a fixture that finds its piece missing only when it starts it."""
    return missing


@pytest.fixture
def store_url(tmp_path) -> str:
    """A fresh SQLite store file for one test."""
    return f"sqlite:///{tmp_path / 'runs.db'}"
