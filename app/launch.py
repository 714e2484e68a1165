"""The one job launcher of the pages: a Launch button that runs a job on the current case as a
background callback (diskcache manager: a separate process) with progress and cancel, stores
the record (a result or a crash alike; input the job rejects is shown and not stored) and opens
it in its view (Trajectories, or Web for an FE run, Laws for fit, design and robust runs).  Jobs
run only on the dashboard's own store and may not name server-side files; at most
:func:`app.jobqueue.workers` run at once, a launch beyond waits.  The Run page launches any kind
the case fits; the Laws page's "design to this case" launches a design job.

The status line (id PREFIX-status) says one of :data:`STATES` and a detail: "queued" (launched,
waiting for a worker), "running" (the job's progress text), "cancelled" (stopped with Cancel:
nothing stored), "failed" (not run: the input was rejected; or run and ended without a result:
:func:`finished_state`, shown with a link to the stored run, the page stays) and "done" (the run
opens in its view)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from urllib.parse import urlencode

from dash import Input, Output, State, callback, dcc, html, no_update

from workbench.errors import InputError

from .jobqueue import worker_slot
from .store_access import fresh_store, store_url

#: Where a stored run of each kind opens.
VIEW_OF = {"fe": "/web", "fit": "/laws", "design": "/laws", "robust": "/laws"}
#: The states of a launched job, as the status line names them.
STATES = ("queued", "running", "cancelled", "failed", "done")
#: The status line from the launch until the job's first report.
QUEUED = "queued: launched; waiting for a worker"
#: The status of a judged result whose law or web misses a requirement: the job finished (its
#: view shows the verdict), unlike a crash, a rejected input or an unsolved problem.
VERDICT_FAIL = "fail"


def launch_controls(prefix: str, label: str = "Launch") -> list:
    """Launch and Cancel buttons, progress bar, the status line (PREFIX-status: the job's
    report while it is queued or runs, PREFIX-progress-text, then its outcome, PREFIX-result)
    and the page change on success (PREFIX-navigate)."""
    return [
        html.Div(
            [
                html.Button(label, id=f"{prefix}-launch", n_clicks=0),
                html.Button("Cancel", id=f"{prefix}-cancel", n_clicks=0, disabled=True),
            ],
            style={"margin": "0.5rem 0"},
        ),
        html.Progress(id=f"{prefix}-progress", value="0", max="100"),
        html.Div(
            [html.Span(id=f"{prefix}-progress-text"), html.Div(id=f"{prefix}-result")],
            id=f"{prefix}-status",
            className="run-status",
        ),
        # in the page: a callback with an output outside the page would also run
        # when the page is rendered (Dash ignores prevent_initial_call then)
        dcc.Location(id=f"{prefix}-navigate", refresh="callback-nav"),
    ]


def status_line(state: str, detail, href: str | None = None, link: str = "") -> html.Div:
    """ "STATE: detail", and a link to the stored run when there is one."""
    parts = [html.B(state, className=f"state state-{state}"), ": ", detail]
    if href:
        parts += [" — ", dcc.Link(link, href=href)]
    return html.Div(parts)


def finished_state(record) -> str:
    """ "done" for a run with a result (a success, or a verdict that a requirement is missed),
    "failed" for one without (a crash, a time-out, an unsolved problem: status not a success)."""
    return "done" if record.success or record.status == VERDICT_FAIL else "failed"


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


def _not_run(message: str) -> tuple[html.Div, object]:
    return status_line("failed", f"not run: {message}"), no_update


Request = Callable[..., tuple[str, dict]]


def register_launcher(prefix: str, states: Sequence[State], request: Request) -> Callable:
    """The background callback of ``launch_controls(prefix)`` and its status line:
    ``request(*state values, current case)`` gives the job's (kind, options) or raises
    InputError (shown, nothing run)."""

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
            (Output(f"{prefix}-progress-text", "children"), QUEUED, ""),
        ],
        cancel=[Input(f"{prefix}-cancel", "n_clicks")],
        progress=[
            Output(f"{prefix}-progress", "value"),
            Output(f"{prefix}-progress-text", "children"),
        ],
        progress_default=["0", ""],
        prevent_initial_call=True,
    )
    def launch(set_progress, _clicks, *values):
        current = values[-1]
        if not current:
            return _not_run("choose a case on the Cases page")
        if not current.get("valid"):
            return _not_run(f"the case is invalid: {current['message']}")
        try:
            kind, options = request(*values)
        except InputError as error:
            return _not_run(f"✘ {error}")

        def progress(fraction: float, text: str) -> None:
            share = max(0.0, min(1.0, fraction))
            set_progress((str(round(100 * share)), f"running: {text}"))

        with worker_slot(lambda text: set_progress(("0", text))):  # "queued: all N workers…"
            progress(0.0, f"starting {kind} of {current['name']}")
            run_id, record = launch_job(kind, current, options, progress)
        if run_id is None:
            return _not_run(f"✘ {record.message}")
        state = finished_state(record)
        href = f"{VIEW_OF.get(kind, '/trajectories')}?{urlencode({'runs': run_id})}"
        link = f"open the stored {'failed ' if state == 'failed' else ''}run {run_id[:8]}"
        line = status_line(state, f"{kind} {record.status}: {record.message}", href, link)
        return line, href if state == "done" else no_update

    @callback(
        Output(f"{prefix}-result", "children", allow_duplicate=True),
        Input(f"{prefix}-launch", "n_clicks"),
        prevent_initial_call=True,
    )
    def clear_outcome(_clicks):
        """A new launch: the previous outcome goes (the job's report says "queued")."""
        return ""

    @callback(
        Output(f"{prefix}-result", "children", allow_duplicate=True),
        Input(f"{prefix}-cancel", "n_clicks"),
        prevent_initial_call=True,
    )
    def mark_cancelled(_clicks):
        """Cancel stops the job's process (Dash's cancel): nothing was stored."""
        return status_line("cancelled", "the job was stopped; nothing was stored")

    return launch
