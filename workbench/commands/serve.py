"""``workbench serve``: the Dash dashboard on the results store (localhost by default)."""

from __future__ import annotations

import typer

from workbench.commands.exits import exits_on_error


def register(app: typer.Typer) -> None:
    @app.command("serve")
    @exits_on_error
    def serve_command(
        host: str = typer.Option("127.0.0.1", help="interface to listen on (localhost default)"),
        port: int = typer.Option(8050, min=1, max=65535, help="TCP port"),
        db: str | None = typer.Option(
            None, help="store URL (default: $WORKBENCH_DB, else sqlite:///workbench.db)"
        ),
        debug: bool = typer.Option(False, help="Dash debug mode (reloader, error pop-ups)"),
    ) -> None:
        """Serve the dashboard: cases, runs, trajectories, laws, FE web, exports."""
        from app.main import create_app
        from app.store_access import get_store

        dashboard = create_app(db)
        get_store()  # open (and migrate) the store now: a bad --db fails here, in one line
        typer.echo(f"workbench dashboard on http://{host}:{port}/", err=True)
        dashboard.run(host=host, port=port, debug=debug)
