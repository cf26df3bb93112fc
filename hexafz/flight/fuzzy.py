"""Load, check and compile the five flight controllers of a ``.fz`` directory."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from hexafz.checks import check
from hexafz.compile import compile_controller
from hexafz.diagnostics import Severity
from hexafz.flight.controller import CONTROLLERS, Lookup2
from hexafz.loader import load_controller
from hexafz.model import Controller, Semantics
from hexafz.tables import CompiledController


class ControllerSetupError(Exception):
    """The .fz files cannot fly: missing, with errors, or with the wrong variables."""


@dataclass(frozen=True)
class FlightControllers:
    models: dict[str, Controller]
    tables: dict[str, CompiledController]
    lookups: dict[str, Lookup2]
    semantics: Semantics


def rule_file(directory: Path, name: str) -> Path:
    return directory / f"HexaPlus_r_{name}.fz"


def load_flight_controllers(directory: Path, semantics: Semantics) -> FlightControllers:
    models: dict[str, Controller] = {}
    tables: dict[str, CompiledController] = {}
    lookups: dict[str, Lookup2] = {}
    problems: list[str] = []
    for name, (in1, in2, out) in CONTROLLERS.items():
        path = rule_file(directory, name)
        result = load_controller(path)
        errors = [d for d in check(result) if d.severity is Severity.ERROR]
        if errors or result.controller is None:
            problems.extend(str(d) for d in errors or result.diagnostics)
            continue
        c = result.controller
        inputs = tuple(v.name for v in c.inputs)
        outputs = tuple(v.name for v in c.outputs)
        if inputs != (in1, in2) or outputs != (out,):
            problems.append(
                f"{path}: controller {name} must map ({in1}, {in2}) to {out}; it maps "
                f"({', '.join(inputs)}) to {', '.join(outputs)}")
            continue
        compiled = compile_controller(c, semantics=semantics)
        models[name] = c
        tables[name] = compiled
        lookups[name] = compiled.eval_scalar
    if problems:
        raise ControllerSetupError("\n".join(problems))
    return FlightControllers(models, tables, lookups, semantics)
