"""From files to a checked controller model: read, parse, resolve names, check sets, build.

``load_controller`` never raises for anything a user can get wrong: every problem comes back as
a diagnostic, and the model is built only when no error was found. The rule-base analysis that
needs the built model (use, duplicates, completeness, coverage) lives in ``hexafz.checks``.
"""

from __future__ import annotations

import gc
import math
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from hexafz import ast
from hexafz import model as m
from hexafz.diagnostics import Diagnostic, Related, did_you_mean, has_errors
from hexafz.discover import ControllerFiles, files_for, sibling
from hexafz.parse import parse
from hexafz.source import SourceError, SourceFile, Span

SETTING_KEYS = {
    "type": m.KINDS,
    "and": m.AND_OPS,
    "or": m.OR_OPS,
    "implication": m.IMPLICATIONS,
    "aggregation": m.AGGREGATIONS,
    "defuzzifier": m.DEFUZZIFIERS,
    "default": None,  # a number
}
VARIABLE_DECL_KEYS = ("range", "unit", "default")
SECTIONS = ("inputs", "outputs", "rules")

#: an outermost end point this many times the inner span away is an open-shoulder placeholder
#: (the original files write shoulders as -1000000, -1001 ...), not the edge of the universe
_PLACEHOLDER_FACTOR = 10.0


@dataclass
class LoadResult:
    files: ControllerFiles
    controller: m.Controller | None
    diagnostics: list[Diagnostic]
    sources: dict[str, SourceFile] = field(default_factory=dict)
    #: parsed files, for tools that want the tree (``--emit ast``)
    trees: dict[str, ast.FzFile] = field(default_factory=dict)


@dataclass
class _VarBuild:
    name: Name
    role: str  # "input" | "output"
    terms: list[ast.TermDef] = field(default_factory=list)
    decls: list[ast.Decl] = field(default_factory=list)


Name = ast.Name


def load_controller(
    path: str | Path, *, inputs: str | None = None, outputs: str | None = None
) -> LoadResult:
    """Load and check the controller that ``path`` names. See ``hexafz.discover``."""
    return load_files(files_for(path, inputs, outputs))


def load_files(files: ControllerFiles) -> LoadResult:
    with cycle_collector_paused():
        result = LoadResult(files, None, [])
        loader = _Loader(result)
        loader.run()
        result.diagnostics.sort(key=lambda d: d.sort_key)
    return result


@contextmanager
def cycle_collector_paused() -> Iterator[None]:
    """Trees and models are many small objects without reference cycles: pausing the cycle
    collector saves its repeated scans of a growing heap (a third of the time on a
    10,000-rule file) and changes nothing else."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


class _Loader:
    def __init__(self, result: LoadResult) -> None:
        self.r = result
        self.diags = result.diagnostics
        self.vars: dict[str, _VarBuild] = {}
        self.var_order: list[str] = []
        self.rules: list[ast.RuleDef] = []
        self.settings: list[ast.Decl] = []
        #: (variable, term) whose definition was broken: rules naming them get no second error
        self.broken: set[tuple[str, str]] = set()
        self._term_ix: dict[str, dict[str, int]] = {}

    def emit(self, code: str, message: str, span: Span, hint: str | None = None,
             related: Iterable[Related] = ()) -> None:
        self.diags.append(Diagnostic(code, message, span, hint, tuple(related)))

    # -- reading -------------------------------------------------------------------------
    def read(self, path: str, missing_code: str = "E001", why: str = "") -> ast.FzFile | None:
        try:
            source = SourceFile.read(path)
        except SourceError as exc:
            code = missing_code if exc.message == "no such file" else exc.code
            self.emit(code, exc.message + why, Span.whole_file(path))
            return None
        self.r.sources[path] = source
        tree, syntax = parse(source)
        self.diags.extend(syntax)
        self.r.trees[path] = tree
        return tree

    def run(self) -> None:
        f = self.r.files
        if f.single:
            tree = self.read(f.rules)
            if tree is None:
                return
            self.collect_single(tree)
        else:
            why = f" (needed beside {Path(f.rules).name})"
            trees = []
            for path, role in ((f.inputs, "input"), (f.outputs, "output"), (f.rules, "rules")):
                assert path is not None
                code = "E001" if path == f.rules else "E005"
                tree = self.read(path, code, why if code == "E005" else "")
                trees.append((tree, role))
            for tree, role in trees:
                if tree is None:
                    continue
                if role == "rules":
                    self.collect_rules(tree.statements, in_single=False)
                else:
                    self.collect_linguistic(tree.statements, role, tree.path)
        if any(d.info.io for d in self.diags):
            return
        self.build()

    # -- collecting statements by file role ----------------------------------------------
    def collect_single(self, tree: ast.FzFile) -> None:
        section: str | None = None
        chunk: list[ast.Statement] = []

        def flush() -> None:
            if section in ("inputs", "outputs"):
                self.collect_linguistic(chunk, section[:-1], tree.path)
            elif section == "rules":
                self.collect_rules(chunk, in_single=True)
            elif section == "invalid":
                return  # the unknown section's header is the one error for its lines
            else:
                for st in chunk:
                    if isinstance(st, ast.Decl) and st.key.text in SETTING_KEYS:
                        self.settings.append(st)
                    else:
                        self.emit("E102", "a statement before the first [inputs], [outputs] or "
                                  "[rules] section", st.span,
                                  "start the file with [inputs]; settings may come first")
        for st in tree.statements:
            if isinstance(st, ast.Section):
                flush()
                chunk = []
                name = st.name.text.lower()
                if name not in SECTIONS:
                    self.emit("E102", f"unknown section [{st.name.text}]", st.name.span,
                              did_you_mean(name, SECTIONS))
                    section = "invalid"
                else:
                    section = name
            else:
                chunk.append(st)
        flush()
        if not any(isinstance(s, ast.Section) for s in tree.statements) and tree.statements:
            self.emit("E102", "a single-file controller needs [inputs], [outputs] and [rules] "
                      "sections", tree.statements[0].span,
                      "or name the files NAME_i_X.fz, NAME_o_X.fz and NAME_r_X.fz")

    def collect_linguistic(self, statements: Iterable[ast.Statement], role: str, path: str) -> None:
        previous: str | None = None
        runs_seen: dict[str, Span] = {}
        for st in statements:
            if isinstance(st, ast.TermDef):
                name = st.variable.text
                vb = self.vars.get(name)
                if vb is None:
                    vb = _VarBuild(st.variable, role)
                    self.vars[name] = vb
                    self.var_order.append(name)
                elif vb.role != role:
                    self.emit("E202", f"variable '{name}' is defined as an {vb.role} and as an "
                              f"{role}", st.variable.span,
                              related=[Related(vb.name.span, "first defined here")])
                    previous = name
                    continue
                elif previous != name and name in runs_seen:
                    self.emit("W205", f"the lines of variable '{name}' are split into two runs; "
                              "the original loader made a second variable of them that no rule "
                              "could reach", st.variable.span,
                              "keep a variable's lines together",
                              [Related(runs_seen[name], "first run starts here")])
                runs_seen.setdefault(name, st.variable.span)
                vb.terms.append(st)
                previous = name
            elif isinstance(st, ast.Decl):
                if st.key.text in SETTING_KEYS and st.key.text not in self.vars:
                    self.emit("E102", f"setting '{st.key.text}' belongs in the rule file",
                              st.span)
                else:
                    self.settings.append(st)  # resolved once every variable is known
            elif isinstance(st, ast.RuleDef):
                self.emit("E102", f"a rule in an {role} file", st.span,
                          "rules belong in the _r_ file or a [rules] section")

    def collect_rules(self, statements: Iterable[ast.Statement], in_single: bool) -> None:
        for st in statements:
            if isinstance(st, ast.RuleDef):
                self.rules.append(st)
            elif isinstance(st, ast.Decl):
                self.settings.append(st)
            elif isinstance(st, ast.TermDef) and not st.params:
                # 'R3 iff x is A': a rule whose 'if' is misspelt reads as NAME NAME NAME
                self.emit("E100", f"unexpected name '{st.term.text}'; expected 'if'",
                          st.term.span, did_you_mean(st.term.text, ["if"]) or
                          "a rule reads 'NAME if var is TERM then out is TERM'")
            elif isinstance(st, ast.TermDef):
                where = "the [inputs] or [outputs] section" if in_single else "an _i_ or _o_ file"
                self.emit("E102", "a membership function among the rules", st.span,
                          f"membership functions belong in {where}")

    # -- building ------------------------------------------------------------------------
    def build(self) -> None:
        settings = self.build_settings()
        decls = self.variable_decls()
        inputs: list[m.Variable] = []
        outputs: list[m.Variable] = []
        for name in self.var_order:
            vb = self.vars[name]
            var = self.build_variable(vb, decls.get(name, []), settings)
            if var is not None:
                (inputs if vb.role == "input" else outputs).append(var)
        rules = self.build_rules(inputs, outputs, settings)
        self.check_empty(inputs, outputs, rules)
        if has_errors(self.diags):
            return
        self.r.controller = m.Controller(
            self.r.files.name, tuple(inputs), tuple(outputs), tuple(rules), settings,
            self.r.files.paths,
        )

    def check_empty(self, inputs: list[m.Variable], outputs: list[m.Variable],
                    rules: list[m.Rule]) -> None:
        f = self.r.files
        if not self.vars or not any(v.role == "input" for v in self.vars.values()):
            self.emit("E006", "no input variables", Span.whole_file(f.inputs or f.rules),
                      "a line reads 'variable TERM a b c d'")
        if not any(v.role == "output" for v in self.vars.values()):
            self.emit("E006", "no output variables", Span.whole_file(f.outputs or f.rules))
        if not self.rules:
            self.emit("E006", "no rules", Span.whole_file(f.rules),
                      "a rule reads 'NAME if var is TERM then out is TERM'")

    def build_settings(self) -> m.Settings:
        values: dict[str, object] = {}
        for d in self.settings:
            key = d.key.text
            if key not in SETTING_KEYS:
                continue
            allowed = SETTING_KEYS[key]
            if len(d.values) != 1:
                self.emit("E113", f"setting '{key}' takes one value, got {len(d.values)}", d.span)
                continue
            (v,) = d.values
            if allowed is None:
                if not isinstance(v, ast.Number):
                    self.emit("E113", f"setting '{key}' takes a number", v.span)
                    continue
                values[key] = v.value
                continue
            text = v.text.lower() if isinstance(v, ast.Name) else ""
            if text not in allowed:
                hint = did_you_mean(text, allowed) or "one of: " + ", ".join(allowed)
                self.emit("E113", f"'{getattr(v, 'text', '')}' is not a value of '{key}'",
                          v.span, hint)
                continue
            values[key] = text
        s = m.Settings()
        return m.Settings(
            kind=str(values.get("type", s.kind)),
            and_op=str(values.get("and", s.and_op)),
            or_op=str(values.get("or", s.or_op)),
            implication=str(values.get("implication", s.implication)),
            aggregation=str(values.get("aggregation", s.aggregation)),
            defuzzifier=str(values.get("defuzzifier", "wavg" if values.get("type") == "sugeno"
                                       else s.defuzzifier)),
            default=float(values.get("default", s.default)),  # type: ignore[arg-type]
        )

    def variable_decls(self) -> dict[str, list[ast.Decl]]:
        out: dict[str, list[ast.Decl]] = {}
        for d in self.settings:
            key = d.key.text
            if key in self.vars:
                out.setdefault(key, []).append(d)
            elif key not in SETTING_KEYS:
                candidates = list(self.vars) + list(SETTING_KEYS)
                self.emit("E208", f"'{key}' is neither a variable nor a setting", d.key.span,
                          did_you_mean(key, candidates))
        return out

    def build_variable(self, vb: _VarBuild, decls: list[ast.Decl],
                       settings: m.Settings) -> m.Variable | None:
        universe: tuple[float, float] | None = None
        unit = ""
        default: float | None = None
        for d in decls:
            items = list(d.values)
            while items:
                head = items.pop(0)
                key = head.text.lower() if isinstance(head, ast.Name) else ""
                if key == "range":
                    nums = [items.pop(0) for _ in range(min(2, len(items)))]
                    if len(nums) != 2 or not all(isinstance(n, ast.Number) for n in nums):
                        self.emit("E113", "'range' takes two numbers: range LOW HIGH", head.span)
                        break
                    lo, hi = (float(n.value) for n in nums if isinstance(n, ast.Number))
                    if not lo < hi:
                        self.emit("E305", f"range {lo:g} {hi:g} is empty or reversed", d.span)
                    else:
                        universe = (lo, hi)
                elif key == "unit":
                    if not items or isinstance(items[0], ast.Number):
                        self.emit("E113", "'unit' takes a name, e.g. unit m/s or unit \"m/s\"",
                                  head.span)
                        break
                    u = items.pop(0)
                    unit = u.text if isinstance(u, ast.Name | ast.String) else ""
                elif key == "default":
                    if vb.role != "output":
                        self.emit("E113", "'default' applies to output variables only",
                                  head.span)
                        break
                    if not items or not isinstance(items[0], ast.Number):
                        self.emit("E113", "'default' takes a number", head.span)
                        break
                    n = items.pop(0)
                    assert isinstance(n, ast.Number)
                    default = n.value
                else:
                    text = getattr(head, "text", str(getattr(head, "value", "")))
                    self.emit("E112", f"unknown declaration '{text}' for variable '{vb.name.text}'",
                              head.span, did_you_mean(text, VARIABLE_DECL_KEYS)
                              or "one of: range, unit, default")
                    break
        terms: list[m.Term] = []
        seen: dict[str, ast.TermDef] = {}
        for td in vb.terms:
            first = seen.get(td.term.text)
            if first is not None:
                self.emit("E203", f"term '{td.term.text}' of '{vb.name.text}' is defined twice",
                          td.term.span, related=[Related(first.term.span, "first defined here")])
                continue
            seen[td.term.text] = td
            shape = self.build_shape(td, vb.role, settings)
            if shape is not None:
                terms.append(m.Term(td.term.text, shape, td.span))
            else:
                self.broken.add((vb.name.text, td.term.text))
        if not terms:
            return None
        declared = universe is not None
        if universe is None:
            universe = derived_universe(terms)
        if declared:
            for t in terms:
                core = _core(t.shape)
                # an open shoulder's plateau may run past the range (-1000 -1000 -1 0 with
                # range -1 1); the set is misplaced only when it reaches 1 nowhere inside
                if core is not None and (core[1] < universe[0] or core[0] > universe[1]):
                    self.emit("W302", f"set '{t.name}' of '{vb.name.text}' peaks outside the "
                              f"declared range [{universe[0]:g}, {universe[1]:g}]", t.span)
        return m.Variable(vb.name.text, tuple(terms), universe, declared, vb.name.span, unit,
                          default)

    def build_shape(self, td: ast.TermDef, role: str, settings: m.Settings) -> m.Shape | None:
        for n in td.params:
            if not math.isfinite(n.value):
                self.emit("E114", f"number {n.text} is not finite", n.span)
                return None
        params = tuple(n.value for n in td.params)
        where = f"set '{td.term.text}' of '{td.variable.text}'"
        if td.shape is None:
            if len(params) != 4:
                self.emit("E110", f"{where} has {len(params)} numbers; a set needs a b c d "
                          "(a trapezoid; a triangle when b == c)", td.span,
                          "or name a shape: 'triangle a b c', 'gaussian mean sigma', ...")
                return None
            kind = "trapezoid"
        else:
            kind = td.shape.text.lower()
            if kind not in m.SHAPE_ARITY:
                self.emit("E111", f"unknown shape '{td.shape.text}'", td.shape.span,
                          did_you_mean(kind, m.SHAPE_ARITY) or
                          "shapes: " + ", ".join(m.SHAPE_ARITY))
                return None
            arity = m.SHAPE_ARITY[kind]
            if arity is not None and len(params) != arity:
                self.emit("E110", f"{kind} takes {arity} parameter{'s' * (arity != 1)}, "
                          f"got {len(params)}", td.span)
                return None
            if arity is None and not params:
                self.emit("E110", "linear takes its coefficients c1 .. cn and c0", td.span)
                return None
        sugeno = kind in m.SUGENO_KINDS
        if sugeno and role == "input":
            self.emit("E102", f"'{kind}' is a Takagi-Sugeno consequent, not an input set",
                      td.shape.span if td.shape else td.span)
            return None
        if sugeno != (settings.kind == "sugeno") and role == "output":
            wanted = "a 'constant' or 'linear' consequent" if not sugeno else "a membership set"
            self.emit("E102", f"{where}: a {settings.kind} controller's outputs take {wanted}",
                      td.span, "set 'type: sugeno' in the rule file" if sugeno else None)
            return None
        if kind == "linear" and role == "output":
            n_in = sum(1 for v in self.vars.values() if v.role == "input")
            if len(params) != n_in + 1:
                self.emit("E410", f"{where}: a linear consequent of {n_in} input"
                          f"{'s' * (n_in != 1)} takes {n_in + 1} coefficients, got "
                          f"{len(params)}", td.span,
                          "write c1 .. cn, one per input in the order they are defined, then c0")
                return None
        if not self.check_order(kind, td):
            return None
        shape = m.Shape(kind, params)
        if kind in ("gaussian", "bell") and params[0 if kind == "bell" else 1] <= 0:
            self.emit("E304", f"{where}: the width must be positive", td.span)
            return None
        if kind == "sigmoid" and params[0] == 0:
            self.emit("E304", f"{where}: a sigmoid with slope 0 is flat", td.span)
            return None
        lo, hi = shape.support()
        if kind in ("trapezoid", "triangle", "rectangle") and lo == hi:
            if role == "output":
                self.emit("E303", f"{where} has zero width, so no area to defuzzify", td.span,
                          "give it a width, or use 'defuzzifier: wavg'")
            else:
                self.emit("E301", f"{where} has zero width, so it is never active", td.span)
            return None
        if role == "output" and kind == "singleton" and settings.defuzzifier != "wavg":
            self.emit("E303", f"{where} is a singleton: no area for the "
                      f"{settings.defuzzifier} defuzzifier", td.span,
                      "use 'defuzzifier: wavg' or give the set a width")
            return None
        return shape

    def check_order(self, kind: str, td: ast.TermDef) -> bool:
        names = {"trapezoid": "abcd", "triangle": "abc", "shoulder_left": "ab",
                 "shoulder_right": "ab", "rectangle": "ab"}.get(kind)
        if names is None:
            return True
        ok = True
        for i in range(len(names) - 1):
            x, y = td.params[i], td.params[i + 1]
            if x.value > y.value:
                self.emit("E300", f"set '{td.term.text}' of '{td.variable.text}': "
                          f"{names[i]} = {x.text} > {names[i + 1]} = {y.text}",
                          Span(x.span.file, x.span.line, x.span.column, y.span.end_line,
                               y.span.end_column),
                          f"the parameters of a {kind} must not decrease")
                ok = False
        return ok

    def build_rules(self, inputs: list[m.Variable], outputs: list[m.Variable],
                    settings: m.Settings) -> list[m.Rule]:
        in_ix = {v.name: i for i, v in enumerate(inputs)}
        out_ix = {v.name: i for i, v in enumerate(outputs)}
        names_seen: dict[str, ast.RuleDef] = {}
        rules: list[m.Rule] = []
        for rd in self.rules:
            first = names_seen.get(rd.name.text)
            if first is not None:
                self.emit("W204", f"rule name '{rd.name.text}' is used twice", rd.name.span,
                          related=[Related(first.name.span, "first used here")])
            else:
                names_seen[rd.name.text] = rd
            premise = self.resolve_expr(rd.premise, inputs, in_ix, out_ix)
            consequents: list[m.Consequent] = []
            ok = premise is not None
            for c in rd.consequents:
                rc = self.resolve_consequent(c, outputs, in_ix, out_ix, settings)
                ok = ok and rc is not None
                if rc is not None:
                    consequents.append(rc)
            weight = 1.0
            if rd.weight is not None:
                weight = rd.weight.value
                if not 0.0 <= weight <= 1.0:
                    self.emit("E408", f"rule weight {rd.weight.text} is outside [0, 1]",
                              rd.weight.span)
                    ok = False
            if ok and premise is not None:
                rules.append(m.Rule(rd.name.text, premise, tuple(consequents), weight, rd.span))
        return rules

    def resolve_expr(self, e: ast.Expr, inputs: list[m.Variable], in_ix: dict[str, int],
                     out_ix: dict[str, int]) -> m.Expr | None:
        if isinstance(e, ast.Premise):
            name = e.variable.text
            if e.negated:
                self.emit("I501", "'not' here: the original hexaplus library could not parse "
                          "negation and stopped loading", e.span)
            if name not in in_ix:
                if name in out_ix:
                    self.emit("E206", f"'{name}' is an output variable; a premise must test an "
                              "input", e.variable.span)
                elif self.vars.get(name, None) is None:
                    self.emit("E200", f"undefined input variable '{name}'", e.variable.span,
                              did_you_mean(name, in_ix))
                return None
            var = inputs[in_ix[name]]
            return self.resolve_term(e, var, in_ix[name])
        items = [self.resolve_expr(i, inputs, in_ix, out_ix) for i in e.items]
        if isinstance(e, ast.OrExpr):
            self.emit("I500", "'or' here: the original hexaplus library evaluated it as 'and' "
                      "(the minimum); hexafz's standard semantics take the maximum", e.span)
        if any(i is None for i in items):
            return None
        clean = tuple(i for i in items if i is not None)
        return m.And(clean, e.span) if isinstance(e, ast.AndExpr) else m.Or(clean, e.span)

    def term_index(self, var: m.Variable) -> dict[str, int]:
        found = self._term_ix.get(var.name)
        if found is None:
            found = self._term_ix[var.name] = {t.name: i for i, t in enumerate(var.terms)}
        return found

    def resolve_term(self, e: ast.Premise, var: m.Variable, vi: int) -> m.Is | None:
        index = self.term_index(var).get(e.term.text)
        if index is not None:
            return m.Is(vi, index, e.negated, e.span)
        names = [t.name for t in var.terms]
        if e.term.text not in names:
            if (var.name, e.term.text) in self.broken:
                return None
            self.emit("E201", f"'{var.name}' has no term '{e.term.text}'", e.term.span,
                      did_you_mean(e.term.text, names) or "terms: " + ", ".join(names))
            return None
        return m.Is(vi, names.index(e.term.text), e.negated, e.span)

    def resolve_consequent(self, c: ast.ConsequentDef, outputs: list[m.Variable],
                           in_ix: dict[str, int], out_ix: dict[str, int],
                           settings: m.Settings) -> m.Consequent | None:
        name = c.variable.text
        if name not in out_ix:
            if name in in_ix:
                self.emit("E207", f"'{name}' is an input variable; a consequent must set an "
                          "output", c.variable.span)
            elif self.vars.get(name, None) is None:
                self.emit("E200", f"undefined output variable '{name}'", c.variable.span,
                          did_you_mean(name, out_ix))
            return None
        var = outputs[out_ix[name]]
        index = self.term_index(var).get(c.term.text)
        if index is not None and not c.negated:
            return m.Consequent(out_ix[name], index, False, c.span)
        names = [t.name for t in var.terms]
        if c.term.text not in names:
            if (name, c.term.text) in self.broken:
                return None
            self.emit("E201", f"'{name}' has no term '{c.term.text}'", c.term.span,
                      did_you_mean(c.term.text, names) or "terms: " + ", ".join(names))
            return None
        if c.negated:
            self.emit("I501", "'not' in a consequent: the original hexaplus library could not "
                      "parse it", c.span)
        return m.Consequent(out_ix[name], names.index(c.term.text), c.negated, c.span)


def _core(shape: m.Shape) -> tuple[float, float] | None:
    p = shape.params
    k = shape.kind
    if k == "trapezoid":
        return (p[1], p[2])
    if k == "triangle":
        return (p[1], p[1])
    if k in ("singleton", "gaussian"):
        return (p[0], p[0])
    if k == "bell":
        return (p[2], p[2])
    if k == "rectangle":
        return (p[0], p[1])
    return None


def derived_universe(terms: Iterable[m.Term]) -> tuple[float, float]:
    """The universe of a variable that declares none: its breakpoints' range, where an outermost
    end point far beyond the rest (the original files' ``-1000000``) counts as an open shoulder.
    """
    points = sorted({x for t in terms for x in t.shape.breakpoints() if math.isfinite(x)})
    if not points:
        return (-1.0, 1.0)
    if len(points) == 1:
        return (points[0] - 1.0, points[0] + 1.0)
    lo, hi = points[0], points[-1]
    if len(points) >= 4:
        inner = points[-2] - points[1]
        if points[1] - points[0] > _PLACEHOLDER_FACTOR * inner:
            lo = points[1]
        if points[-1] - points[-2] > _PLACEHOLDER_FACTOR * inner:
            hi = points[-2]
    return (lo, hi)


def load_path(path: str | Path) -> list[LoadResult]:
    """Every controller a path names: a file (with its siblings) or a directory."""
    from hexafz.discover import find_in_directory

    p = Path(path)
    if p.is_dir():
        found, orphans = find_in_directory(p)
        results = [load_files(f) for f in found]
        for o in orphans:
            results.append(LoadResult(
                files_for(o), None,
                [Diagnostic("E005", f"no rule file {Path(sibling(o, 'r')).name} beside this file",
                            Span.whole_file(o))]))
        if not found and not orphans:
            results.append(LoadResult(
                ControllerFiles(p.name, str(p)), None,
                [Diagnostic("E004", "no controller files (*.fz) in this directory",
                            Span.whole_file(str(p)))]))
        return results
    return [load_controller(p)]
