"""Finding controllers on disk: the three-file layout and single-file controllers.

``HexaPlus_r_stabZ.fz`` is a rule file; its siblings ``HexaPlus_i_stabZ.fz`` (inputs) and
``HexaPlus_o_stabZ.fz`` (outputs) lie beside it. Any other ``.fz`` file is a single-file
controller holding ``[inputs]``, ``[outputs]`` and ``[rules]`` sections.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

_ROLE = re.compile(r"^(?P<prefix>.*)_(?P<role>[ior])_(?P<name>.+)\.fz$")


@dataclass(frozen=True)
class ControllerFiles:
    name: str
    rules: str
    inputs: str | None = None  # None: a single-file controller (everything in ``rules``)
    outputs: str | None = None

    @property
    def single(self) -> bool:
        return self.inputs is None and self.outputs is None

    @property
    def paths(self) -> tuple[str, ...]:
        return tuple(p for p in (self.inputs, self.outputs, self.rules) if p is not None)


def role_of(path: str | Path) -> str | None:
    """'i', 'o' or 'r' for a file of the three-file layout, None otherwise."""
    m = _ROLE.match(Path(path).name)
    return m.group("role") if m else None


def sibling(path: str | Path, role: str) -> str:
    p = Path(path)
    m = _ROLE.match(p.name)
    if not m:
        raise ValueError(f"{p} is not an _i_/_o_/_r_ file")
    return str(p.with_name(f"{m.group('prefix')}_{role}_{m.group('name')}.fz"))


def controller_name(path: str | Path) -> str:
    p = Path(path)
    m = _ROLE.match(p.name)
    return m.group("name") if m else p.stem


def files_for(path: str | Path, inputs: str | None = None, outputs: str | None = None) -> ControllerFiles:
    """The files of the controller that ``path`` names (a rule, input, output or single file)."""
    p = str(path)
    role = role_of(p)
    if role is None and inputs is None and outputs is None:
        return ControllerFiles(controller_name(p), p)
    rules = sibling(p, "r") if role in ("i", "o") else p
    return ControllerFiles(
        controller_name(p),
        rules,
        inputs if inputs is not None else (sibling(p, "i") if role else None),
        outputs if outputs is not None else (sibling(p, "o") if role else None),
    )


def find_in_directory(directory: str | Path) -> tuple[list[ControllerFiles], list[str]]:
    """Controllers in a directory, and the _i_/_o_ files that no rule file claims."""
    d = Path(directory)
    found: list[ControllerFiles] = []
    claimed: set[str] = set()
    fz_files = sorted(d.glob("*.fz"))
    for f in fz_files:
        role = role_of(f)
        if role == "r":
            cf = files_for(f)
            found.append(cf)
            claimed.update(cf.paths)
        elif role is None:
            found.append(ControllerFiles(controller_name(f), str(f)))
    orphans = [str(f) for f in fz_files if role_of(f) in ("i", "o") and str(f) not in claimed]
    return found, orphans
