"""``workbench serve``: the Dash dashboard on the results store, on a production WSGI server.

The dashboard runs on waitress (``--debug``: Dash's development server, loopback only).  It
listens on localhost by default; an interface other machines can reach needs ``--auth`` (the
password from ``$WORKBENCH_PASSWORD``, kept hashed; there is no default password).  The Host
header must name an allowed host (loopback names, ``--host``, ``--allowed-host``); at most
``--workers`` jobs run at once.  See docs/security.md.
"""

from __future__ import annotations

import os

import typer

from workbench.commands.exits import exits_on_error
from workbench.errors import InputError

PASSWORD_VARIABLE = "WORKBENCH_PASSWORD"
MIN_PASSWORD = 12


def _password(auth: bool):
    from app.security import PasswordCheck

    if not auth:
        return None
    password = os.environ.get(PASSWORD_VARIABLE, "")
    if len(password) < MIN_PASSWORD:
        raise InputError(
            "--auth",
            f"needs a password of at least {MIN_PASSWORD} characters in ${PASSWORD_VARIABLE}",
            f"export {PASSWORD_VARIABLE}=... (there is no default)",
        )
    return PasswordCheck.of(password)


def register(app: typer.Typer) -> None:
    @app.command("serve")
    @exits_on_error
    def serve_command(
        host: str = typer.Option("127.0.0.1", help="interface to listen on (localhost default)"),
        port: int = typer.Option(8050, min=1, max=65535, help="TCP port"),
        db: str | None = typer.Option(
            None, help="store URL (default: $WORKBENCH_DB, else sqlite:///workbench.db)"
        ),
        auth: bool = typer.Option(
            False,
            "--auth",
            help=f"require a login (user 'workbench', password ${PASSWORD_VARIABLE})",
        ),
        allowed_host: list[str] | None = typer.Option(
            None, "--allowed-host", help="a host name clients use (Host header); repeatable"
        ),
        workers: int | None = typer.Option(
            None, min=1, max=256, help="jobs run at once (default: the number of cores)"
        ),
        threads: int = typer.Option(8, min=1, max=64, help="request threads of the server"),
        debug: bool = typer.Option(False, help="Dash's development server (loopback only)"),
    ) -> None:
        """Serve the dashboard: cases, runs, trajectories, laws, FE web, exports."""
        from app.main import create_app
        from app.security import is_loopback
        from app.store_access import get_store
        from workbench.store.engine import make_url_text, resolve_url

        local = is_loopback(host)
        if not local and not auth:
            raise InputError(
                "--host",
                f"{host} can be reached from other machines and the dashboard has no login",
                f"add --auth (password in ${PASSWORD_VARIABLE}) or serve on 127.0.0.1",
            )
        if debug and not local:
            raise InputError("--debug", "the development server is for localhost only", "drop it")
        password = _password(auth)
        hosts = (*(allowed_host or ()), *(() if host in ("0.0.0.0", "::") else (host,)))
        dashboard = create_app(db, allowed_hosts=hosts, password=password, workers=workers)
        get_store()  # open (and migrate) the store now: a bad --db fails here, in one line
        store = make_url_text(resolve_url(db))  # a password shown as ***
        typer.echo(f"workbench dashboard on http://{host}:{port}/ (store {store})", err=True)
        if not local:
            typer.echo(
                "warning: plain HTTP; put a TLS proxy in front to keep the password private",
                err=True,
            )
        if debug:
            dashboard.run(host=host, port=port, debug=True)
            return
        import waitress

        waitress.serve(dashboard.server, host=host, port=port, threads=threads, ident="workbench")
