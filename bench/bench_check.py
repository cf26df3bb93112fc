"""Benchmark `hexafz check`.

(a) the whole process on the five reference controllers, as a subprocess, median of 5 runs
    (target < 0.5 s);
(b) a generated 10,000-rule controller (4 inputs x 10 terms, a complete table) parsed and
    checked in-process (target < 2 s), split into parse / load / checks.

Run: .venv/bin/python bench/bench_check.py [--profile]
"""

from __future__ import annotations

import cProfile
import io
import itertools
import pstats
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT.parent / "shared/reference/hexaplus_tutorial"
HEXAFZ = Path(sys.executable).with_name("hexafz")


def bench_process(runs: int = 5) -> float | None:
    if not REFERENCE.is_dir():
        print(f"(a) skipped: {REFERENCE} not found")
        return None
    cmd = [str(HEXAFZ) if HEXAFZ.exists() else sys.executable, *([] if HEXAFZ.exists()
           else ["-m", "hexafz"]), "check", str(REFERENCE)]
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=False)
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    print(f"(a) hexafz check on the reference (subprocess): median {med:.3f} s of {runs} "
          f"[{', '.join(f'{t:.3f}' for t in times)}]  target < 0.5 s  "
          f"{'OK' if med < 0.5 else 'MISSED'}")
    return med


def write_big(d: Path, n_inputs: int = 4, n_terms: int = 10) -> Path:
    names = [f"x{i}" for i in range(n_inputs)]
    terms = [f"T{j}" for j in range(n_terms)]
    lines = []
    for v in names:
        for j, t in enumerate(terms):
            lines.append(f"{v} {t} {j - 1} {j} {j} {j + 1}")
    (d / "big_i_bench.fz").write_text("\n".join(lines) + "\n")
    (d / "big_o_bench.fz").write_text(
        "\n".join(f"y O{k} {k - 1} {k} {k} {k + 1}" for k in range(n_terms)) + "\n")
    rules = []
    for n, combo in enumerate(itertools.product(range(n_terms), repeat=n_inputs)):
        prem = " and ".join(f"{names[i]} is {terms[c]}" for i, c in enumerate(combo))
        rules.append(f"R{n} if {prem} then y is O{sum(combo) % n_terms}")
    path = d / "big_r_bench.fz"
    path.write_text("\n".join(rules) + "\n")
    return path


def bench_big(profile: bool) -> float:
    from hexafz import parse as parse_mod
    from hexafz.checks import check
    from hexafz.loader import load_controller
    from hexafz.source import SourceFile

    d = Path(tempfile.mkdtemp(prefix="hexafz-bench-"))
    try:
        rules = write_big(d)
        size = rules.stat().st_size
        t0 = time.perf_counter()
        parse_mod.parser()
        t_build = time.perf_counter() - t0

        t0 = time.perf_counter()
        tree, errors = parse_mod.parse(SourceFile.read(rules))
        t_parse = time.perf_counter() - t0
        assert not errors and len(tree.statements) == 10_000

        prof = cProfile.Profile() if profile else None
        t0 = time.perf_counter()
        if prof:
            prof.enable()
        result = load_controller(rules)  # reads and parses all three files again, then builds
        t_load = time.perf_counter() - t0
        t1 = time.perf_counter()
        diags = check(result)
        t_checks = time.perf_counter() - t1
        if prof:
            prof.disable()
        assert result.controller is not None and len(result.controller.rules) == 10_000
        from hexafz.lint import lint

        t0 = time.perf_counter()
        run = lint([str(rules)])  # what `hexafz check` does: load and check, the whole job
        total = time.perf_counter() - t0
        assert not run.diagnostics
        print(f"(b) 10,000-rule controller ({size / 1e3:.0f} kB rule file, {len(diags)} "
              f"diagnostics): parser build {t_build:.3f} s (once per process); "
              f"parse alone {t_parse:.3f} s; load (read+parse+build) {t_load:.3f} s; "
              f"checks {t_checks:.3f} s; lint() load+checks {total:.3f} s  target < 2 s  "
              f"{'OK' if total < 2 else 'MISSED'}")
        if prof:
            out = io.StringIO()
            pstats.Stats(prof, stream=out).sort_stats("cumulative").print_stats(20)
            print(out.getvalue())
        return total
    finally:
        shutil.rmtree(d, ignore_errors=True)


def profile_startup() -> None:
    out = subprocess.run([sys.executable, "-X", "importtime", "-c", "import hexafz.cli"],
                         capture_output=True, text=True, check=False).stderr
    rows = []
    for line in out.splitlines():
        parts = line.split("|")
        if len(parts) == 3 and parts[1].strip().isdigit():
            rows.append((int(parts[1]), parts[2].rstrip()))
    print("slowest imports of hexafz.cli (cumulative us):")
    for us, name in sorted(rows, reverse=True)[:8]:
        print(f"  {us:>8} {name}")


def main() -> int:
    profile = "--profile" in sys.argv
    a = bench_process()
    b = bench_big(profile)
    if profile or (a is not None and a >= 0.5):
        profile_startup()
    return 0 if (a is None or a < 0.5) and b < 2 else 1


if __name__ == "__main__":
    sys.exit(main())
