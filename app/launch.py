"""The one job launcher of the pages: a Launch button that runs a job on the current case as a
background callback (diskcache manager: a separate process) with progress and cancel, stores
the record (a result or a crash alike; input the job rejects is shown and not stored) and opens
it in its view (Trajectories, or Web for an FE run, Laws for fit, design and robust runs).  Jobs
run only on the dashboard's own store and may not name server-side files; at most
:func:`app.jobqueue.workers` run at once, a launch beyond waits and says "queued".  The Run page
launches any kind; the Laws page's "design to this case" launches a design job."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from urllib.parse import urlencode

from dash import Input, Output, State, callback, dcc, html, no_update

from workbench.errors import InputError

from .jobqueue import worker_slot
from .store_access import fresh_store, store_url

#: Where a stored run of each kind opens.
VIEW_OF = {"fe": "/web", "fit": "/laws", "design": "/laws", "robust": "/laws"}


def launch_controls(prefix: str, label: str = "Launch") -> list:
    """Launch and Cancel buttons, progress bar and text, result and the page change on success
    (ids PREFIX-launch, -cancel, -progress, -progress-text, -result, -navigate)."""
    return [
        html.Div(
            [
                html.Button(label, id=f"{prefix}-launch", n_clicks=0),
                html.Button("Cancel", id=f"{prefix}-cancel", n_clicks=0, disabled=True),
            ],
            style={"margin": "0.5rem 0"},
        ),
        html.Progress(id=f"{prefix}-progress", value="0", max="100"),
        html.Div(id=f"{prefix}-progress-text", className="muted"),
        html.Div(id=f"{prefix}-result"),
        # in the page: a callback with an output outside the page would also run
        # when the page is rendered (Dash ignores prevent_initial_call then)
        dcc.Location(id=f"{prefix}-navigate", refresh="callback-nav"),
    ]


def launch_job(kind: str, current: dict, options: dict, progress) -> tuple[str | None, object]:
    """Run the job on the dashboard's store, store its record unless the job rejected the input
    (then the run id is None); (run id, record)."""
    from workbench.jobs import run_job

    record = run_job(
        kind,
        current["data"],
        options,
        progress=progress,
        source=current["label"],
        store_url=store_url(),
        files=False,
    )
    if record.status == "invalid":
        return None, record
    store = fresh_store()
    try:
        return store.save(record), record
    finally:
        store.close()


Request = Callable[..., tuple[str, dict]]


def register_launcher(prefix: str, states: Sequence[State], request: Request) -> Callable:
    """The background callback of ``launch_controls(prefix)``: ``request(*state values,
    current case)`` gives the job's (kind, options) or raises InputError (shown, nothing run)."""

    @callback(
        Output(f"{prefix}-result", "children"),
        Output(f"{prefix}-navigate", "href"),
        Input(f"{prefix}-launch", "n_clicks"),
        *states,
        State("current-case", "data"),
        background=True,
        running=[
            (Output(f"{prefix}-launch", "disabled"), True, False),
            (Output(f"{prefix}-cancel", "disabled"), False, True),
        ],
        cancel=[Input(f"{prefix}-cancel", "n_clicks")],
        progress=[
            Output(f"{prefix}-progress", "value"),
            Output(f"{prefix}-progress-text", "children"),
        ],
        prevent_initial_call=True,
    )
    def launch(set_progress, _clicks, *values):
        current = values[-1]
        if not current:
            return html.Span("Choose a case on the Cases page.", className="status-bad"), no_update
        if not current.get("valid"):
            return html.Span(f"✘ {current['message']}", className="status-bad"), no_update
        try:
            kind, options = request(*values)
        except InputError as error:
            return html.Span(f"✘ {error}", className="status-bad"), no_update

        def progress(fraction: float, text: str) -> None:
            set_progress((str(round(100 * max(0.0, min(1.0, fraction)))), text))

        with worker_slot(lambda text: set_progress(("0", text))):
            set_progress(("0", f"starting {kind} of {current['name']}"))
            run_id, record = launch_job(kind, current, options, progress)
        if run_id is None:
            return html.Span(f"✘ {record.message}", className="status-bad"), no_update
        view = VIEW_OF.get(kind, "/trajectories")
        summary = html.Div(
            [
                f"{kind} {record.status}: {record.message} — ",
                dcc.Link(f"open run {run_id[:8]}", href=f"{view}?runs={run_id}"),
            ],
            id=f"{prefix}-done",
        )
        return summary, f"{view}?{urlencode({'runs': run_id})}"

    return launch
