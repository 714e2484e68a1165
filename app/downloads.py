"""Take-away files of runs: every time history of a run as one CSV (a ``history`` column names
the frame each row comes from: a solve's phase, "simulation", "closed_loop", "optimal", an FE
"history"), one file for one run, a zip of one CSV per run for several; and the pages' button
for it (:func:`trajectory_download_controls`, :func:`register_trajectory_download`)."""

from __future__ import annotations

import io
import zipfile
from collections.abc import Sequence

import pandas as pd
from dash import Input, Output, State, callback, dcc, html, no_update

from workbench.errors import InputError

from .figures import file_stem, series_of, short_id
from .labels import run_label
from .records import load_records


def trajectories_frame(record) -> pd.DataFrame:
    """All the run's time histories (stored frames with a time column t) stacked, a first
    column ``history`` naming each row's frame; a column a frame lacks is empty there."""
    frames = [frame.assign(history=name) for name, frame in series_of(record)]
    if not frames:
        return pd.DataFrame(columns=["history", "t"])
    stacked = pd.concat(frames, ignore_index=True)
    return stacked[["history", *[name for name in stacked.columns if name != "history"]]]


def trajectories_csv(record) -> str:
    """:func:`trajectories_frame` as CSV text (doubles written to round-trip exactly)."""
    return trajectories_frame(record).to_csv(index=False)


def trajectory_file_name(record) -> str:
    """The run's label and short id: "web-case1-mk-power-design-a40f8a46-trajectories.csv"
    (the id keeps runs of one label apart in a zip)."""
    return f"{file_stem(run_label(record))}-{short_id(record)}-trajectories.csv"


def trajectories_download(records: Sequence) -> dict:
    """dcc.Download data: one run's CSV, or for several a zip ("trajectories-N-runs.zip") of
    one CSV per run."""
    if len(records) == 1:
        return dcc.send_string(trajectories_csv(records[0]), trajectory_file_name(records[0]))
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for record in records:
            archive.writestr(trajectory_file_name(record), trajectories_csv(record))
    return dcc.send_bytes(buffer.getvalue(), f"trajectories-{len(records)}-runs.zip")


def trajectory_download_controls(prefix: str) -> html.Span:
    """The "Download trajectories (CSV)" button, its message and its dcc.Download."""
    return html.Span(
        [
            html.Button("Download trajectories (CSV)", id=f"{prefix}-trajectories-button"),
            html.Span(id=f"{prefix}-trajectories-message", className="status-bad"),
            dcc.Download(id=f"{prefix}-trajectories-download"),
        ]
    )


def register_trajectory_download(prefix: str, picker_id: str) -> None:
    """The callback of :func:`trajectory_download_controls`: the runs chosen in ``picker_id``
    (a list of ids or one id) as :func:`trajectories_download`."""

    @callback(
        Output(f"{prefix}-trajectories-download", "data"),
        Output(f"{prefix}-trajectories-message", "children"),
        Input(f"{prefix}-trajectories-button", "n_clicks"),
        State(picker_id, "value"),
        prevent_initial_call=True,
    )
    def download_trajectories(_clicks, chosen):
        run_ids = [chosen] if isinstance(chosen, str) else list(chosen or [])
        if not run_ids:
            return no_update, "no runs chosen: choose runs above first"
        try:
            records = load_records(run_ids)
        except InputError as error:
            return no_update, str(error)
        return trajectories_download(records), ""
