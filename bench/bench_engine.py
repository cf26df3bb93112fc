"""Benchmark the numeric core on the original stabZ, side by side with pyfuzzylite in one run.

(a) pyfuzzylite 8 (GPL, test-only reference) batch evaluations per second, at its default
    centroid resolution (1000 samples of the output universe);
(b) the exact engine (standard semantics) in batch: target at least 50 x (a);
(c) the default compiled table in batch on 1e6 points: target at least 20 million per second;
(d) one scalar ``eval_scalar`` call (the control tick's path), the median over 200 batches of
    1000 calls: target at most 5 us;
(e) the default table's maximum error as a share of the output range: target at most 0.5 %;
(f) compiling all five original controllers with the defaults: target under 1 s.

Run: .venv/bin/python bench/bench_engine.py
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT.parent / "shared/reference/hexaplus_tutorial"
NAMES = ("stabX", "stabY", "stabZ", "stab_yaw", "hnav")


def best_rate(fn: Callable[[], object], n: int, repeat: int) -> float:
    """Evaluations per second of the fastest of ``repeat`` runs of ``fn`` (``n`` each)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return n / min(times)


def line(label: str, value: str, target: str, ok: bool) -> bool:
    print(f"{label:<44} {value:>18}   target {target:<16} {'PASS' if ok else 'FAIL'}")
    return ok


def main() -> int:
    if not (REFERENCE / "HexaPlus_r_stabZ.fz").is_file():
        print(f"skipped: {REFERENCE} not found (the original controllers are needed)")
        return 0
    sys.path.insert(0, str(ROOT))
    from hexafz.compile import compile_controller
    from hexafz.infer import evaluate
    from hexafz.loader import load_controller
    from hexafz.model import Controller, Semantics

    def load(name: str) -> Controller:
        c = load_controller(REFERENCE / f"HexaPlus_r_{name}.fz").controller
        assert c is not None
        return c

    c = load("stabZ")
    rng = np.random.default_rng(0)

    def points(n: int) -> np.ndarray:
        return np.stack([rng.uniform(*v.universe, n) for v in c.inputs], axis=1)

    ok = True
    try:
        from tests.engine import oracle

        eng = oracle.engine(c)
        x_fl = points(5_000)
        fl_rate = best_rate(lambda: oracle.run(eng, x_fl), x_fl.shape[0], 3)
        ok &= line("(a) pyfuzzylite batch (resolution 1000)", f"{fl_rate:,.0f} /s", "reference",
                   True)
    except ImportError:
        fl_rate = None
        print("(a) pyfuzzylite not installed: (b) has no reference")

    x_ex = points(200_000)
    evaluate(c, x_ex[:10])
    ex_rate = best_rate(lambda: evaluate(c, x_ex), x_ex.shape[0], 3)
    if fl_rate:
        ok &= line("(b) exact engine batch", f"{ex_rate:,.0f} /s", ">= 50 x (a)",
                   ex_rate >= 50 * fl_rate)
        print(f"{'':<44} {ex_rate / fl_rate:>16.0f} x")

    t0 = time.perf_counter()
    table = compile_controller(c)
    t_z = time.perf_counter() - t0
    x_tb = points(1_000_000)
    table.evaluate(x_tb[:10])
    tb_rate = best_rate(lambda: table.evaluate(x_tb), x_tb.shape[0], 5)
    ok &= line("(c) compiled table batch (1e6 points)", f"{tb_rate / 1e6:,.1f} M/s",
               ">= 20 M/s", tb_rate >= 20e6)

    f = table.eval_scalar
    xs = [(float(a), float(b)) for a, b in points(1000)]
    per_call = []
    for _ in range(200):
        t0 = time.perf_counter()
        for a, b in xs:
            f(a, b)
        per_call.append((time.perf_counter() - t0) / len(xs))
    scalar = statistics.median(per_call)
    ok &= line("(d) one eval_scalar call (median)", f"{scalar * 1e6:.2f} us", "<= 5 us",
               scalar <= 5e-6)

    rel = table.report.max_relative
    ok &= line("(e) default table max error (standard)", f"{100 * rel:.3f} %", "<= 0.5 %",
               rel <= 0.005)
    leg = compile_controller(c, Semantics.LEGACY).report.max_relative
    ok &= line("    default table max error (legacy)", f"{100 * leg:.3f} %", "<= 0.5 %",
               leg <= 0.005)
    print(f"    grid {' x '.join(str(g.size) for g in table.grids)}, stabZ compiled in "
          f"{t_z:.3f} s")

    controllers = [load(n) for n in NAMES]
    for sem in (Semantics.STANDARD, Semantics.LEGACY):
        runs = []
        for _ in range(3):
            t0 = time.perf_counter()
            for ctrl in controllers:
                compile_controller(ctrl, sem)
            runs.append(time.perf_counter() - t0)
        t_all = min(runs)
        ok &= line(f"(f) compile all five originals ({sem.value})", f"{t_all:.3f} s", "< 1 s",
                   t_all < 1.0)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
