"""The numeric commands: ``hexafz eval``, ``hexafz compile`` and ``hexafz surface``.

Exit codes: 0 success; 1 the surface moved beyond the tolerance (``surface --compare``); 2 bad
input, always one line on stderr: a missing file, a controller that does not load (the line
names its first error and how many there are; ``hexafz check`` lists them all), an unknown
variable, not a number, a value outside the universe, an unreadable baseline or table.
"""

from __future__ import annotations

import json
import math
import sys
from typing import Any

import click

from hexafz.model import Controller, Semantics

#: --resolution beyond this many table nodes in all is refused (memory and minutes)
MAX_TABLE_NODES = 4_000_000


class UserError(click.ClickException):
    """A one-line message and exit code 2."""

    exit_code = 2

    def show(self, file: Any = None) -> None:
        click.echo(f"hexafz: error: {self.message}", err=True)


def _load(path: str) -> Controller:
    from pathlib import Path

    from hexafz.loader import load_controller

    if not Path(path).is_file():
        raise UserError(f"{path}: no such file")
    try:
        result = load_controller(path)
    except OSError as exc:
        raise UserError(f"{path}: {exc.strerror or exc}") from None
    errors = [d for d in result.diagnostics if d.severity.value == "error"]
    if errors or result.controller is None:
        more = f" (and {len(errors) - 1} more; see hexafz check {path})" if len(errors) > 1 else ""
        first = str(errors[0]) if errors else f"{path}: no controller"
        raise UserError(f"cannot load the controller: {first}{more}")
    return result.controller


def _semantics(value: str) -> Semantics:
    return Semantics(value)


def _number(text: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise UserError(f"{what}: '{text}' is not a number") from None
    if not math.isfinite(v):
        raise UserError(f"{what}: '{text}' is not a finite number")
    return v


def _assignments(items: tuple[str, ...], ctrl: Controller, what: str) -> dict[str, float]:
    names = [v.name for v in ctrl.inputs]
    out: dict[str, float] = {}
    for item in items:
        if "=" not in item:
            raise UserError(f"{what}: expected VAR=VALUE, got '{item}'")
        name, _, text = item.partition("=")
        name = name.strip()
        if name not in names:
            hint = ""
            import difflib

            close = difflib.get_close_matches(name, names, 1)
            if close:
                hint = f"; did you mean '{close[0]}'?"
            raise UserError(f"{what}: unknown input '{name}' (inputs: {', '.join(names)}){hint}")
        if name in out:
            raise UserError(f"{what}: '{name}' given twice")
        value = _number(text.strip(), f"{what} {name}")
        lo, hi = ctrl.inputs[names.index(name)].universe
        if not lo <= value <= hi:
            raise UserError(f"{what}: {name}={value:g} is outside its universe [{lo:g}, {hi:g}]")
        out[name] = value
    return out


SEMANTICS = click.option(
    "--semantics", type=click.Choice(["standard", "legacy"]), default="standard",
    show_default=True, help="standard: fuzzylite/MATLAB Mamdani; legacy: the original C++ library.")


@click.command("eval")
@click.argument("path", type=click.Path(dir_okay=False))
@click.argument("values", nargs=-1)
@SEMANTICS
@click.option("--trace", "show_trace", is_flag=True, help="Show the rules that fired.")
@click.option("--format", "fmt", type=click.Choice(["text", "json"]), default="text",
              show_default=True)
def eval_cmd(path: str, values: tuple[str, ...], semantics: str, show_trace: bool,
             fmt: str) -> None:
    """Evaluate a controller at one point: hexafz eval PATH var=value ... (like evalfis)."""
    from hexafz.infer import trace

    ctrl = _load(path)
    vals = _assignments(values, ctrl, "eval")
    missing = [v.name for v in ctrl.inputs if v.name not in vals]
    if missing:
        raise UserError(f"eval: give a value for every input; missing {', '.join(missing)}")
    tr = trace(ctrl, vals, _semantics(semantics))
    if fmt == "json":
        d = tr.to_dict()
        if not show_trace:
            d = {k: d[k] for k in ("controller", "semantics", "inputs", "outputs")}
            d["outputs"] = {k: v["value"] for k, v in tr.to_dict()["outputs"].items()}
        click.echo(json.dumps(d, indent=2))
        return
    if show_trace:
        click.echo(tr.format_text())
    else:
        for o in tr.outputs:
            click.echo(f"{o.name} = {o.value:.6g}" + (
                f"  (no rule fired: default {o.default:g})" if o.default_used else ""))


@click.command("compile")
@click.argument("path", type=click.Path(dir_okay=False))
@click.option("-o", "--output", "out", required=True, type=click.Path(dir_okay=False),
              help="The table file (.npz).")
@click.option("--resolution", type=int, default=None, help="Nodes per input axis.")
@click.option("--tolerance", type=float, default=None,
              help="Largest acceptable error, in the output's unit.")
@SEMANTICS
def compile_cmd(path: str, out: str, resolution: int | None, tolerance: float | None,
                semantics: str) -> None:
    """Compile a controller to lookup tables and print the error report."""
    from hexafz.compile import compile_controller

    if resolution is not None and tolerance is not None:
        raise UserError("compile: give --resolution or --tolerance, not both")
    if resolution is not None and resolution < 2:
        raise UserError("compile: --resolution must be at least 2")
    if tolerance is not None and not (math.isfinite(tolerance) and tolerance > 0):
        raise UserError("compile: --tolerance must be a positive number")
    ctrl = _load(path)
    if resolution is not None and resolution ** len(ctrl.inputs) > MAX_TABLE_NODES:
        raise UserError(f"compile: --resolution {resolution} makes {resolution}^"
                        f"{len(ctrl.inputs)} nodes, more than {MAX_TABLE_NODES:,}")
    try:
        cc = compile_controller(ctrl, _semantics(semantics), resolution, tolerance)
    except ValueError as exc:
        raise UserError(f"compile: {exc}") from None
    try:
        cc.save(out)
    except OSError as exc:
        raise UserError(f"cannot write {out}: {exc.strerror or exc}") from None
    click.echo(f"wrote {out} ({semantics} semantics)")
    click.echo(cc.report.format_text(cc.input_names))
    if tolerance is not None:
        missed = [o for o in cc.report.outputs if o.max_abs > tolerance]
        for o in missed:
            click.echo(f"{o.name}: --tolerance {tolerance:g} not reached: max error "
                       f"{o.max_abs:.3g} with {cc.values[..., 0].size:,} nodes: the compiler's node "
                       f"budget ran out", err=True)
        if missed:
            sys.exit(1)


@click.command("surface")
@click.argument("path", type=click.Path(dir_okay=False))
@click.option("--x", "xname", default=None, help="First varying input (default: the first).")
@click.option("--y", "yname", default=None, help="Second varying input.")
@click.option("--fix", "fixes", multiple=True, metavar="VAR=VALUE",
              help="Hold an input at a value (needed beyond two inputs).")
@click.option("-o", "--output", "out", default=None, type=click.Path(dir_okay=False),
              help="Write the samples (csv, npz or json by suffix).")
@click.option("--format", "fmt", type=click.Choice(["csv", "npz", "json"]), default=None)
@click.option("--plot", "plot", default=None, type=click.Path(dir_okay=False),
              help="Draw the surface and every variable's sets to a PNG.")
@SEMANTICS
@click.option("--exact", is_flag=True, help="Use the exact engine instead of the table.")
@click.option("--resolution", type=int, default=101, show_default=True,
              help="Samples per varying input.")
@click.option("--compare", "baseline", default=None, type=click.Path(dir_okay=False),
              help="A baseline csv: exit 1 where the surface moved beyond --tolerance.")
@click.option("--tolerance", type=float, default=1e-6, show_default=True)
def surface_cmd(path: str, xname: str | None, yname: str | None, fixes: tuple[str, ...],
                out: str | None, fmt: str | None, plot: str | None, semantics: str, exact: bool,
                resolution: int, baseline: str | None, tolerance: float) -> None:
    """Sample the control surface; dump it, draw it, or check it against a baseline."""
    import numpy as np

    from hexafz import surface as sf

    if resolution < 2:
        raise UserError("surface: --resolution must be at least 2")
    if plot and not plot.lower().endswith(".png"):
        raise UserError(f"surface: --plot {plot}: only .png is drawn")
    if xname and xname == yname:
        raise UserError(f"surface: --x and --y both name {xname}: choose two different inputs")
    if not (math.isfinite(tolerance) and tolerance >= 0):
        raise UserError("surface: --tolerance must be a non-negative number")
    ctrl = _load(path)
    sem = _semantics(semantics)
    fixed = _assignments(fixes, ctrl, "--fix")
    if exact:
        from hexafz.infer import evaluate

        def ev(p: np.ndarray) -> np.ndarray:
            return evaluate(ctrl, p, sem)
    else:
        from hexafz.compile import compile_controller

        table = compile_controller(ctrl, sem)

        def ev(p: np.ndarray) -> np.ndarray:
            return table.evaluate(p)

    varying = [n for n in (xname, yname) if n]
    try:
        s = sf.sample(ctrl, ev, varying, fixed, resolution, source="exact" if exact else "table")
        if out:
            s.save(out, fmt)
            click.echo(f"wrote {out} ({s.points.shape[0]} points)")
        if plot:
            from hexafz.plots import plot_surface

            plot_surface(s, ctrl, plot)
            click.echo(f"wrote {plot}")
        if baseline:
            cmp = sf.compare_baseline(ctrl, ev, baseline, tolerance)
    except sf.SurfaceError as exc:
        raise UserError(str(exc)) from None
    except OSError as exc:
        raise UserError(f"{exc.filename or 'a file'}: {exc.strerror or exc}") from None
    if baseline:
        if cmp.ok:
            click.echo(f"surface matches {baseline} within {tolerance:g} "
                       f"({cmp.points} points, max difference {cmp.max_delta:.3g})")
            return
        names = [v.name for v in ctrl.inputs]
        click.echo(f"surface moved beyond {tolerance:g} at {len(cmp.differences)} of "
                   f"{cmp.points} points (max {cmp.max_delta:.3g}):", err=True)
        for d in cmp.differences[:20]:
            at = ", ".join(f"{n}={v:g}" for n, v in zip(names, d.point, strict=True))
            click.echo(f"  {d.output} at {at}: baseline {d.baseline:.6g}, now {d.current:.6g} "
                       f"(difference {d.delta:.3g})", err=True)
        if len(cmp.differences) > 20:
            click.echo(f"  ... and {len(cmp.differences) - 20} more", err=True)
        sys.exit(1)
    if not out and not plot:
        # nothing asked for: a short summary on stdout
        for o, name in enumerate(s.output_names):
            col = s.values[:, o]
            click.echo(f"{name}: min {np.nanmin(col):.6g}, max {np.nanmax(col):.6g} over "
                       f"{s.points.shape[0]} points")
