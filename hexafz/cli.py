"""The command line: parse options, call one library function, map the result to an exit code.

Exit codes everywhere: 0 success, 1 a finding or a failed mission, 2 usage or I/O trouble.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from hexafz import __version__
from hexafz.cli_numeric import compile_cmd, eval_cmd, surface_cmd
from hexafz.report import FORMATS, list_codes, render


class UserError(click.ClickException):
    """A mistake of the user's: one line on stderr, exit code 2, no traceback."""

    exit_code = 2

    def show(self, file: object = None) -> None:
        click.echo(f"hexafz: error: {self.message}", err=True)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="hexafz")
def main() -> None:
    """Design, check, compile and fly fuzzy-logic controllers for multirotors."""


@main.command("check")
@click.argument("paths", nargs=-1, type=click.Path())
@click.option("--inputs", "inputs", type=click.Path(), help="Input variables file (_i_).")
@click.option("--outputs", "outputs", type=click.Path(), help="Output variables file (_o_).")
@click.option("--format", "fmt", type=click.Choice(FORMATS), default=None,
              help="Output format (default text, or [tool.hexafz] format).")
@click.option("--strict", is_flag=True, default=None, help="Warnings fail too (exit 1).")
@click.option("--select", default=None, help="Only codes starting with these, comma-separated.")
@click.option("--ignore", default=None, help="Skip codes starting with these, comma-separated.")
@click.option("--list-codes", is_flag=True, help="Document every diagnostic code and exit.")
@click.option("-o", "--output", type=click.Path(dir_okay=False), default=None,
              help="Write the report to a file instead of stdout.")
def check_cmd(paths: tuple[str, ...], inputs: str | None, outputs: str | None,
              fmt: str | None, strict: bool | None, select: str | None, ignore: str | None,
              list_codes: bool, output: str | None) -> None:
    """Check .fz controllers: a file (siblings found beside it), a directory, or several."""
    from hexafz.lint import LintConfigError, code_prefixes, find_config, lint

    if list_codes:
        click.echo(_list_codes(), nl=False)
        return
    if not paths:
        raise UserError("no path given: hexafz check PATH ... (a .fz file or a directory)")
    try:
        config, _ = find_config()
        chosen = code_prefixes(select, "--select") if select is not None else config.select
        skipped = code_prefixes(ignore, "--ignore") if ignore is not None else config.ignore
    except LintConfigError as exc:
        raise UserError(str(exc)) from None
    fmt = fmt or config.format
    run = lint(paths, inputs=inputs, outputs=outputs, select=chosen, ignore=skipped)
    text = render(fmt, run.diagnostics, run.sources)
    if output:
        try:
            Path(output).write_text(text, encoding="utf-8")
        except OSError as exc:
            raise UserError(f"cannot write {output}: {exc.strerror}") from None
    else:
        click.echo(text, nl=False)
    if fmt == "text":
        errors = sum(d.severity.value == "error" for d in run.diagnostics)
        warnings = sum(d.severity.value == "warning" for d in run.diagnostics)
        n = len(run.results)
        click.echo(f"{n} controller{'s' * (n != 1)} checked: {errors} error"
                   f"{'s' * (errors != 1)}, {warnings} warning{'s' * (warnings != 1)}", err=True)
    sys.exit(run.exit_code(strict if strict is not None else config.strict))


def _list_codes() -> str:
    return list_codes()


main.add_command(eval_cmd, "eval")
main.add_command(compile_cmd, "compile")
main.add_command(surface_cmd, "surface")


@main.command("fly")
@click.argument("mission", required=False, type=click.Path())
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default=None,
              help="Output directory (default runs/<name>-<timestamp>/).")
@click.option("--gui", is_flag=True, help="Open the PyBullet window and fly at real-time pace.")
@click.option("--video", type=click.Path(dir_okay=False), default=None,
              help="Record a chase view as an animated GIF.")
@click.option("--camera", is_flag=True, help="Save onboard camera frames (1 per second).")
@click.option("--seed", type=click.IntRange(min=0), default=None,
              help="Override the mission's seed.")
@click.option("--quiet", "-q", is_flag=True, help="No live status line.")
@click.option("--interactive", is_flag=True,
              help="The chapter's panel on stdin: 's x y z' target, 'y x y' heading, 'q'.")
@click.option("--no-plots", is_flag=True, help="Skip the pictures.")
def fly_cmd(mission: str | None, out_dir: str | None, gui: bool, video: str | None,
            camera: bool, seed: int | None, quiet: bool, interactive: bool,
            no_plots: bool) -> None:
    """Fly a mission file (default: the chapter's Table 2 long flight)."""
    from hexafz.flight.app import run_fly

    sys.exit(run_fly(mission, out_dir, gui=gui, video=video, camera=camera, seed=seed,
                     quiet=quiet, interactive=interactive, plots=not no_plots))
