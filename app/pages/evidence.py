"""Evidence: whether a stored solve satisfies the optimality conditions, shown from its record:
costates per phase, the Hamiltonian with what its variation metric means, the switching function
against the active control bounds (with the minimum principle's sign check per bound arc), the
mesh convergence and the final mesh on the time axis (:mod:`app.evidence_figures`)."""

from __future__ import annotations

import dash
from dash import Input, Output, callback, dcc, html

from workbench.errors import InputError

from .. import evidence_figures as evidence
from ..figures import figure_name, graph_config
from ..labels import run_label
from ..layout import keep_choice_in_url, notice, run_picker, split_ids, table
from ..records import load_record

#: What the page says before a solve is chosen.
NO_SOLVE = "no solve chosen: pick one above, or solve a case on the Run page"


def layout(runs: str | None = None, **_query) -> html.Div:
    chosen = split_ids(runs)[:1]
    return html.Div(
        [
            html.H2("Evidence"),
            run_picker("Solve", "evidence-run", chosen, ("solve",), multi=False),
            html.Div(evidence_content(chosen[0] if chosen else None), id="evidence-content"),
        ]
    )


dash.register_page(__name__, path="/evidence", title="Evidence", name="Evidence", layout=layout)


def _note(text: str, element_id: str | None = None) -> html.P:
    props = {"id": element_id} if element_id else {}
    return html.P(text, className="muted", **props)


def _graph(figure, graph_id: str, record) -> dcc.Graph:
    """The figure, its PNG/SVG download named after the view and the solve."""
    return dcc.Graph(
        id=graph_id, figure=figure, config=graph_config(figure_name(graph_id, [record]))
    )


def hamiltonian_explanation(record) -> str:
    """What the page's variation number is, why the kink spikes and what reads as constant."""
    variation = evidence.hamiltonian_variation(record)
    passes = evidence.mesh_history(record)
    error = passes[-1]["max_error"] if passes else None
    number = (
        f"Here it is {variation:.3g}, recomputed from the stored H and the stored size of its "
        f"terms (the metric hamiltonian_variation)."
        if variation is not None
        else "The terms of H were not stored for this run (solved before they were), so the "
        f"page cannot recompute it; the stored metric is "
        f"{record.metrics.get('hamiltonian_variation', float('nan')):.3g}."
    )
    against = f" (this run's final pass: {error:.3g})" if error is not None else ""
    return (
        "For a problem that does not depend on time explicitly, H = L + λᵀf is constant along "
        "each phase at the optimum (zero with a free final time). The variation shown is the "
        "largest spread max H − min H over the nodes of a phase, divided by the largest of the "
        "terms H sums there (|L| + Σ|λᵢfᵢ|), not by H itself, since H can be a small difference "
        f"of large terms or cross zero. {number} At a corner of the control, such as the kink "
        "where the torque leaves or reaches a bound, the states have a kink in their slope that "
        "the polynomials of a segment cannot follow exactly, and the costate estimates there are "
        "least accurate: a local spike of H at the corner is a discretisation effect that shrinks "
        "as the mesh refines around it, not a failure of the optimality conditions. Read H as "
        "constant when the variation is of the order of the mesh's error estimate max_error"
        f"{against} or below, or when what exceeds it is a local spike at a corner (dashed on "
        "the plot); a spread of 1e-2 or more along the whole phase says the costates or the "
        "solve are not to be trusted."
    )


def _costate_parts(record) -> list:
    if not evidence.has_costates(record):
        return [
            _note(
                f"{run_label(record)} stores no costates (its solver gave no multipliers, or it "
                "is not an OCP solution), so costates, the Hamiltonian and the switching "
                "function cannot be shown.",
                "evidence-no-costates",
            )
        ]
    parts = [
        html.H3("Costates"),
        _graph(evidence.costate_figure(record), "evidence-costates", record),
        html.H3("Hamiltonian"),
        html.Div(
            [
                html.Div(
                    _graph(evidence.hamiltonian_figure(record), "evidence-hamiltonian", record),
                    className="column",
                ),
                html.Div(
                    [
                        html.P(hamiltonian_explanation(record), id="evidence-hamiltonian-text"),
                        table(evidence.hamiltonian_rows(record), "evidence-hamiltonian-table"),
                    ],
                    className="column",
                ),
            ],
            className="row",
        ),
        html.H3("Switching function and control bounds"),
    ]
    switching = evidence.switching_figure(record)
    if switching is None:
        parts.append(_note("This solve stores no switching function."))
        return parts
    parts.append(_graph(switching, "evidence-switching", record))
    arcs = evidence.bound_arcs(record)
    parts.append(
        table(arcs, "evidence-arcs")
        if arcs
        else _note("No control sits on a bound at any node: every arc is interior.")
    )
    return parts


def _mesh_parts(record) -> list:
    convergence = evidence.convergence_figure(record)
    mesh = evidence.mesh_figure(record)
    return [
        html.H3("Mesh convergence"),
        _graph(convergence, "evidence-convergence", record)
        if convergence is not None
        else _note("No mesh passes stored for this run."),
        html.H3("Final mesh"),
        _graph(mesh, "evidence-mesh", record)
        if mesh is not None
        else _note(
            "Mesh not stored for this run (solved before the solve summary kept segment "
            "boundaries and degrees).",
            "evidence-no-mesh",
        ),
    ]


def evidence_content(run_id: str | None) -> list:
    """The page below the picker for the chosen run (a message where it is no solve)."""
    if not run_id:
        return [notice(NO_SOLVE, "evidence-message")]
    try:
        record = load_record(run_id)
    except InputError as error:
        return [html.Span(str(error), className="status-bad", id="evidence-message")]
    if record.kind != "solve":
        return [
            html.Span(
                f"{run_label(record)} is a {record.kind} run: optimality evidence exists for "
                "solves only; choose a solve above.",
                className="status-bad",
                id="evidence-message",
            )
        ]
    return [html.Div([*_costate_parts(record), *_mesh_parts(record)], className="panel")]


@callback(
    Output("evidence-content", "children"),
    Input("evidence-run", "value"),
    prevent_initial_call=True,
)
def show_evidence(run_id):
    return evidence_content(run_id)


keep_choice_in_url("evidence-run")
