"""Plotly animation of the deploying web from the FE snapshots (top view, a frame per snapshot)."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

from workbench.spinweb.fe.model import FEModel
from workbench.spinweb.fe.simulate import FEResult


def _segments(xy: np.ndarray, bars: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bars as one polyline with NaN breaks (x, y)."""
    points = np.full((len(bars), 3, 2), np.nan, dtype=np.float32)
    points[:, 0] = xy[bars[:, 0]]
    points[:, 1] = xy[bars[:, 1]]
    flat = points.reshape(-1, 2)
    return np.round(flat[:, 0], 2), np.round(flat[:, 1], 2)


def animation_figure(model: FEModel, result: FEResult, max_frames: int = 60) -> go.Figure:
    """Top view of bars and hub over time with a play button and a time slider."""
    picks = np.unique(np.linspace(0, len(result.snapshots) - 1, max_frames).astype(int))
    extent = float(np.nanmax(np.abs(result.snapshots[..., :2]))) * 1.05
    angle = np.linspace(0, 2 * np.pi, 73)
    hub = go.Scatter(
        x=model.hub_radius * np.cos(angle) if model.hub_radius else [0],
        y=model.hub_radius * np.sin(angle) if model.hub_radius else [0],
        mode="lines",
        line={"color": "grey"},
        name="hub",
    )
    frames = []
    for k in picks:
        x, y = _segments(result.snapshots[k, :, :2], model.bars)
        tips = result.snapshots[k, model.tip_nodes, :2]
        frames.append(
            go.Frame(
                name=f"{result.snapshot_times[k]:.2f}",
                data=[
                    go.Scatter(x=x, y=y, mode="lines", line={"width": 1}, name="cables"),
                    go.Scatter(x=tips[:, 0], y=tips[:, 1], mode="markers", name="corner masses"),
                ],
            )
        )
    fig = go.Figure(data=[*frames[0].data, hub], frames=frames)
    steps = [
        {"args": [[f.name], {"frame": {"duration": 0}, "mode": "immediate"}], "label": f.name,
         "method": "animate"}
        for f in frames
    ]  # fmt: skip
    fig.update_layout(
        title="FE web deployment (top view)",
        xaxis={"range": [-extent, extent], "title": "x [m]"},
        yaxis={"range": [-extent, extent], "title": "y [m]", "scaleanchor": "x"},
        updatemenus=[
            {
                "type": "buttons",
                "buttons": [
                    {
                        "label": "play",
                        "method": "animate",
                        "args": [None, {"frame": {"duration": 80}, "fromcurrent": True}],
                    }
                ],
            }
        ],  # fmt: skip
        sliders=[{"steps": steps, "currentvalue": {"prefix": "t [s] = "}}],
        height=800,
    )
    return fig
