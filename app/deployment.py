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


#: The play/pause buttons and the time slider sit in a bottom margin of their own, below the
#: x axis's tick labels and title (plotly's default puts the buttons over the y tick labels).
CONTROLS_MARGIN = 170
CONTROLS_Y = -0.22


def deployment_animation(web, snapshots) -> go.Figure:
    """The FE animation (:mod:`workbench.spinweb.fe.animation`) with a pause button.

    Styled as the other pages.
    """
    figure = animation_figure(web, snapshots)
    buttons = [*figure.layout.updatemenus[0].buttons, PAUSE]
    menu = {"type": "buttons", "buttons": buttons, "direction": "left", "showactive": False}
    menu.update(x=0.0, xanchor="left", y=CONTROLS_Y, yanchor="top", pad={"t": 10, "r": 10})
    figure.update_layout(height=620, updatemenus=[menu], **LAYOUT)
    figure.layout.sliders[0].update(x=0.32, len=0.68, y=CONTROLS_Y, yanchor="top")
    figure.update_layout(margin_b=CONTROLS_MARGIN)
    return figure


def stored_animation(record) -> go.Figure | None:
    """The animation of the deployment stored with the run (None: stored without it)."""
    stored = stored_deployment(record)
    return None if stored is None else deployment_animation(*stored)
