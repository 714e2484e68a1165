"""Serve plotly.js's basic bundle (scatter, bar and pie traces; 1.2 MB instead of the full 4.8 MB
bundle) to dcc.Graph: the app draws scatter traces only, and every full page load evaluates the
bundle again.

Dash's renderer points dcc.Graph at ``_dash-component-suites/plotly/package_data/plotly.min.js``
(``window._dashPlotlyJSURL``; the Graph loads it when ``window.Plotly`` is not defined yet, on the
first page with a plot); this answers that URL with the vendored bundle, the npm package
``plotly.js-basic-dist-min`` of the same plotly.js version as the plotly package.
"""

from __future__ import annotations

import re
from pathlib import Path

VENDOR = Path(__file__).parent / "vendor"
BUNDLE = VENDOR / "plotly-basic.min.js"
#: The trace types the basic bundle draws (plotly.js-basic-dist-min's README).
TRACE_TYPES = ("bar", "pie", "scatter")
PLOTLY_PATH = "_dash-component-suites/plotly/package_data/plotly.min.js"


def bundle_version() -> str:
    """The plotly.js version in the bundle's banner ("plotly.js (basic - minified) v4.1.1")."""
    banner = BUNDLE.read_text(encoding="utf-8")[:300]
    return re.search(r"plotly\.js \(basic - minified\) v(\S+)", banner).group(1)


def serve_basic_bundle(app, max_age: int) -> None:
    """Answer Dash's plotly.js URL with the basic bundle (cached ``max_age`` seconds)."""
    from flask import request, send_file

    url = app.config.routes_pathname_prefix + PLOTLY_PATH

    def basic_bundle():
        if request.path == url:
            return send_file(BUNDLE, mimetype="application/javascript", max_age=max_age)
        return None

    app.server.before_request(basic_bundle)
