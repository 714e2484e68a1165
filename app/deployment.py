"""The FE deployment animation of the Web page, from the frames the fe job stores with a run
(``workbench.jobs.fe.stored_deployment``) or from a replayed run's model and result."""

from __future__ import annotations

import plotly.graph_objects as go

from workbench.jobs.fe import stored_deployment
from workbench.spinweb.fe.animation import animation_figure

from .figures import LAYOUT

#: The animation's pause button (plotly: animate to no frame, immediately).
PAUSE = {
    "label": "pause",
    "method": "animate",
    "args": [[None], {"frame": {"duration": 0, "redraw": False}, "mode": "immediate"}],
}


def deployment_animation(web, snapshots) -> go.Figure:
    """The FE animation (:mod:`workbench.spinweb.fe.animation`) with a pause button.

    Styled as the other pages.
    """
    figure = animation_figure(web, snapshots)
    buttons = [*figure.layout.updatemenus[0].buttons, PAUSE]
    figure.update_layout(
        height=620, updatemenus=[{"type": "buttons", "buttons": buttons}], **LAYOUT
    )
    return figure


def stored_animation(record) -> go.Figure | None:
    """The animation of the deployment stored with the run (None: stored without it)."""
    stored = stored_deployment(record)
    return None if stored is None else deployment_animation(*stored)
