"""The Laws page's "design to this case": a design job (workbench/jobs/design.py: options law,
objective) on the current case, started with the shared launcher of :mod:`app.launch`; the
new run opens on the Laws page.  The job's reference is the newest stored optimal solve of
exactly this case when there is one (no second solve), else the job solves the case."""

from __future__ import annotations

from dash import Input, Output, State, callback, dcc, html

from workbench.errors import InputError
from workbench.spinweb.design.families import FAMILIES

from .launch import launch_controls, register_launcher
from .store_access import fresh_store

PREFIX = "laws-design"
#: The laws the design job accepts (families of the hub-coiled web).
DESIGNABLE_LAWS = tuple(key for key, family in FAMILIES.items() if family.model == "hub-coiled")
OBJECTIVES = ("effort", "closeness")
#: Stored solves of the case compared with it before the job solves it again.
SOLVES_LOOKED_AT = 10


def design_panel() -> html.Div:
    return html.Div(
        [
            html.H3("Design to this case"),
            html.Div(id=f"{PREFIX}-case", className="muted"),
            html.Label("Law"),
            dcc.Dropdown(
                id=f"{PREFIX}-law",
                options=list(DESIGNABLE_LAWS),
                value="mk-power",
                clearable=False,
            ),
            html.Label("Objective"),
            dcc.RadioItems(
                id=f"{PREFIX}-objective", options=list(OBJECTIVES), value="effort", inline=True
            ),
            *launch_controls(PREFIX, "Design to this case"),
        ],
        className="panel design-action",
    )


def stored_solve(current: dict) -> str | None:
    """The id of the newest optimal solve stored for exactly the current case data, if any."""
    store = fresh_store()
    try:
        frame = store.query(
            kind="solve",
            status="optimal",
            case=current["name"],
            limit=SOLVES_LOOKED_AT,
            metrics=False,
        )
        for run_id in frame["run_id"]:
            if store.load(run_id).case == current["data"]:
                return str(run_id)
    finally:
        store.close()
    return None


def reference_text(current: dict | None) -> str:
    if not current:
        return "No current case: choose a web OCP case on the Cases page."
    if current.get("kind") != "web-ocp":
        return f"The current case {current['name']} is not a web OCP case; choose one."
    return f"Current case: {current['name']} (designed to its [requirements])."


@callback(Output(f"{PREFIX}-case", "children"), Input("current-case", "data"))
def show_case(current):
    return reference_text(current)


def design_request(law: str, objective: str, current: dict) -> tuple[str, dict]:
    """The design job's options: the law and objective, and the stored solve as reference (in
    the dashboard's own store, which the launcher gives the job; never an option)."""
    if current.get("kind") != "web-ocp":
        raise InputError("case", f"{current['name']} is not a web OCP case", "choose one")
    options = {"law": law, "objective": objective}
    solve = stored_solve(current)
    if solve is not None:
        options.update(solve_run_id=solve)
    return "design", options


register_launcher(
    PREFIX,
    [State(f"{PREFIX}-law", "value"), State(f"{PREFIX}-objective", "value")],
    design_request,
)
