"""Build the Dash app: the store it reads, the background-job manager, the pages.

``create_app(db_url)`` is what ``workbench serve`` runs and what the browser tests start.  Pages
live one per module in :mod:`app.pages` and register themselves with ``dash.register_page``;
long runs are background callbacks executed by a diskcache manager (a separate process per job,
at most ``workers`` at once: :mod:`app.jobqueue`) on a private cache folder (:mod:`app.cache`).
Every request passes the Host, login and header checks of :mod:`app.security`.
"""

from __future__ import annotations

import importlib
from pathlib import Path

from dash import Dash, DiskcacheManager

from . import jobqueue, store_access
from .cache import configure as configure_cache
from .layout import frame
from .plotly_bundle import serve_basic_bundle
from .security import PasswordCheck, secure

PAGE_MODULES = (
    "cases",
    "run",
    "runs",
    "trajectories",
    "compare",
    "evidence",
    "laws",
    "web",
    "export",
)
_APP: dict[str, Dash] = {}


#: Seconds a browser may reuse an unfingerprinted script (dcc's async chunks, plotly.min.js)
#: without asking the server again; Dash itself only gives them an ETag, which costs a round
#: trip per chunk on every page load.
CHUNK_MAX_AGE = 600


def _cache_script_chunks(response):
    """Let the browser keep Dash's async script chunks for ``CHUNK_MAX_AGE`` seconds."""
    from flask import request

    if request.path.startswith("/_dash-component-suites/") and response.status_code in (200, 304):
        if not response.cache_control.max_age:
            response.cache_control.public = True
            response.cache_control.max_age = CHUNK_MAX_AGE
    return response


def create_app(
    db_url: str | None = None,
    cache_dir: str | Path | None = None,
    allowed_hosts: tuple[str, ...] = (),
    password: PasswordCheck | None = None,
    workers: int | None = None,
) -> Dash:
    """The dashboard on the store at ``db_url`` (None: ``$WORKBENCH_DB`` or the default file).

    ``allowed_hosts`` are accepted in the Host header besides the loopback names; ``password``
    (see :class:`~app.security.PasswordCheck`) makes every request log in; ``workers`` jobs run
    at once (None: the number of cores).  Dash keeps pages and callbacks in module-level
    registries, so one process holds one app: a second call re-targets the store and returns
    the same app (its security settings are those of the first call).
    """
    store_access.configure(db_url)
    jobqueue.configure(workers)
    if "app" in _APP:
        return _APP["app"]
    cache = configure_cache(cache_dir)
    app = Dash(
        __name__,
        use_pages=True,
        pages_folder="",
        assets_folder=str(Path(__file__).parent / "assets"),
        background_callback_manager=DiskcacheManager(cache),
        suppress_callback_exceptions=True,
        title="Spin-web workbench",
    )
    for name in PAGE_MODULES:
        importlib.import_module(f"app.pages.{name}")
    app.layout = frame
    app.server.after_request(_cache_script_chunks)
    serve_basic_bundle(app, CHUNK_MAX_AGE)
    secure(app, allowed_hosts, password)
    _APP["app"] = app
    return app
