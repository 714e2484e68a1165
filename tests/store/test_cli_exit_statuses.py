"""Exit statuses of the command line: 2 for bad input, 3 for a store that failed."""

import typer
from typer.testing import CliRunner

from workbench.cli import app
from workbench.commands.exits import exits_on_error
from workbench.errors import ExitStatus, InputError, StoreError

runner = CliRunner()


def _app_raising(error: Exception) -> typer.Typer:
    demo = typer.Typer()

    @demo.command()
    @exits_on_error
    def command(count: int = typer.Option(1, help="how many")) -> None:
        """Raise the error."""
        raise error

    return demo


def test_input_error_exits_2_and_store_error_exits_3_with_one_line():
    for error, status in (
        (InputError("--count", "must be positive", "give 1 or more"), ExitStatus.BAD_INPUT),
        (StoreError("store x", "disk full", "free disk space"), ExitStatus.SYSTEM_FAILURE),
    ):
        result = runner.invoke(_app_raising(error), ["--count", "2"])
        assert result.exit_code == status
        assert result.stderr.strip() == f"error: {error}"


def test_the_wrapped_command_keeps_its_options_and_help():
    result = runner.invoke(_app_raising(InputError("", "x")), ["--help"])
    assert "--count" in result.stdout and "Raise the error." in result.stdout


def test_root_help_names_every_exit_status():
    text = " ".join(runner.invoke(app, ["--help"]).stdout.split())
    for status in ("0 success", "1 a result that failed", "2 bad input", "3 the store"):
        assert status in text
