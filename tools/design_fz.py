"""Write the rule tables of the project's five controllers (fz/) from their design laws.

Each controller is a fuzzy PD-like map of two inputs. The sets are written by hand below; each
rule's consequent is the output term nearest to the design law evaluated at the rule's term
centres. The law is the designer's intent; the fuzzy controller is what flies. Run it after
changing a law or a set, then `hexafz check --strict fz/` and review the surfaces:

    python tools/design_fz.py && hexafz check --strict fz/
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

FZ = Path(__file__).resolve().parents[1] / "fz"


@dataclass(frozen=True)
class Var:
    name: str
    unit: str
    range: tuple[float, float]
    terms: tuple[tuple[str, str, tuple[float, ...]], ...]  # (name, shape, params)

    def centre(self, term: str) -> float:
        for name, shape, p in self.terms:
            if name == term:
                if shape == "triangle":
                    return p[1]
                if shape == "shoulder_left":
                    return p[0]
                if shape == "shoulder_right":
                    return p[1]
        raise KeyError(term)

    def lines(self) -> list[str]:
        lo, hi = self.range
        out = [f'{self.name}: range {lo:g} {hi:g} unit "{self.unit}"']
        for name, shape, p in self.terms:
            out.append(f"{self.name} {name:<7} {shape:<14} " + " ".join(f"{x:g}" for x in p))
        return out


def ladder(name: str, unit: str, rng: tuple[float, float], labels: list[str],
           centres: list[float]) -> Var:
    """Triangles between neighbouring centres, open shoulders at both ends."""
    terms = []
    n = len(labels)
    for i, (label, c) in enumerate(zip(labels, centres, strict=True)):
        if i == 0:
            terms.append((label, "shoulder_left", (c, centres[1])))
        elif i == n - 1:
            terms.append((label, "shoulder_right", (centres[-2], c)))
        else:
            terms.append((label, "triangle", (centres[i - 1], c, centres[i + 1])))
    return Var(name, unit, rng, tuple(terms))


def output(name: str, unit: str, labels: list[str], centres: list[float]) -> Var:
    """Output triangles; the outermost reach symmetrically past their centre."""
    terms = []
    for i, (label, c) in enumerate(zip(labels, centres, strict=True)):
        left = centres[i - 1] if i > 0 else c - (centres[1] - c)
        right = centres[i + 1] if i < len(centres) - 1 else c + (c - centres[-2])
        terms.append((label, "triangle", (left, c, right)))
    lo = terms[0][2][0]
    hi = terms[-1][2][2]
    return Var(name, unit, (lo, hi), tuple(terms))


SEVEN = ["NMAX", "NMID", "NMIN", "ZERO", "PMIN", "PMID", "PMAX"]


def clip(x: float, lo: float, hi: float) -> float:
    return min(max(x, lo), hi)


def write(ctl: str, title: str, a: Var, b: Var, out: Var, law: Callable[[float, float], float],
          prefix: str, settings: str = "") -> None:
    header = f"# {title}\n# Written for the hexafz F550-class vehicle; see fz/README.md.\n"
    (FZ / f"HexaPlus_i_{ctl}.fz").write_text(
        header + "\n".join(a.lines()) + "\n#\n" + "\n".join(b.lines()) + "\n", encoding="utf-8")
    (FZ / f"HexaPlus_o_{ctl}.fz").write_text(header + "\n".join(out.lines()) + "\n",
                                             encoding="utf-8")
    rules = [header + "type: mamdani\nand: min\nimplication: min\naggregation: max\n"
             "defuzzifier: centroid\n" + settings]
    for ta, _, _ in a.terms:
        rules.append("#")
        for i, (tb, _, _) in enumerate(b.terms, start=1):
            value = law(a.centre(ta), b.centre(tb))
            best = min(out.terms, key=lambda t: abs(t[2][1] - value))[0]
            rules.append(f"{prefix}_{ta}_{i:02d} if {a.name} is {ta} and {b.name} is {tb} "
                         f"then {out.name} is {best}")
    (FZ / f"HexaPlus_r_{ctl}.fz").write_text("\n".join(rules) + "\n", encoding="utf-8")


def main() -> None:
    FZ.mkdir(exist_ok=True)
    err7 = ["NFAR", "NNEAR", "NCLOSE", "ZERO", "PCLOSE", "PNEAR", "PFAR"]
    speed5 = ["NFAST", "NSLOW", "ZERO", "PSLOW", "PFAST"]

    # stabZ: climb-speed law v_des = clip(1.2 e, -1, 1.5) m/s, throttle 0.4 per m/s of
    # speed error, as a fraction of hover thrust. The authority (+-45 %) covers a payload that
    # rests on the ground (the feed-forward hover thrust carries it) and still descends.
    write("stabZ", "stabZ: altitude error and vertical speed -> collective throttle",
          ladder("uavZ_error", "m", (-10, 10), ["NFAR", "NMID", "NNEAR", "ZERO", "PNEAR",
                                                 "PMID", "PFAR"], [-2, -1, -0.3, 0, 0.3, 1, 2]),
          ladder("speed_uavZ", "m/s", (-4, 4), speed5, [-1.5, -0.75, 0, 0.75, 1.5]),
          output("Othrottle", "hover_fraction", SEVEN, [-0.45, -0.28, -0.1, 0, 0.1, 0.28, 0.45]),
          lambda e, v: clip(0.4 * (clip(1.2 * e, -1.0, 1.5) - v), -0.45, 0.45), "STABZ")

    # stabX / stabY: attitude PD, omega_n 8 rad/s, zeta 0.8 on the F550 roll inertia.
    att_out = [-0.08, -0.04, -0.015, 0, 0.015, 0.04, 0.08]
    for ctl, axis, out_name in (("stabX", "roll", "Oroll"), ("stabY", "pitch", "Opitch")):
        write(ctl, f"{ctl}: {axis} error and {axis} rate -> {axis} torque command",
              ladder(f"{axis}_error", "rad", (-1.2, 1.2), err7,
                     [-0.4, -0.2, -0.07, 0, 0.07, 0.2, 0.4]),
              ladder(f"{axis}_rate", "rad/s", (-6, 6), speed5, [-2, -0.8, 0, 0.8, 2]),
              output(out_name, "thrust_fraction", SEVEN, att_out),
              lambda e, r: clip(-(0.19 * e + 0.039 * r), -0.08, 0.08), ctl.upper())

    # yaw: heading PD, omega_n 1.5 rad/s, critically damped on the yaw inertia.
    write("stab_yaw", "yaw: heading error and yaw rate -> yaw torque command",
          ladder("yaw_error", "rad", (-math.pi, math.pi), err7,
                 [-1.2, -0.5, -0.15, 0, 0.15, 0.5, 1.2]),
          ladder("yaw_rate", "rad/s", (-3, 3), speed5, [-0.8, -0.3, 0, 0.3, 0.8]),
          output("Oyaw", "thrust_fraction", SEVEN, [-0.1, -0.05, -0.02, 0, 0.02, 0.05, 0.1]),
          lambda e, r: clip(-(0.12 * e + 0.16 * r), -0.1, 0.1), "YAW")

    # hnav: approach-speed law v_des = min(0.6 d, 2.5) m/s, tilt 0.2 rad per m/s of
    # closing-speed error, plus a position term of up to 0.05 rad within 0.3 m of the goal
    # (it holds station against a steady wind: there is no integral action). Near the goal
    # that is a position gain of about 0.29 rad/m against 0.2 rad/(m/s): damping ratio ~0.6.
    # At d = 0 it is odd in the speed, so it also brakes the cross-track velocity.
    write("hnav", "hnav: goal distance and closing speed -> tilt toward the goal",
          Var("uav_goal_dist", "m", (0, 100), (
              ("ZERO", "shoulder_left", (0.0, 0.3)),
              ("NEAR", "triangle", (0.0, 0.3, 1.2)),
              ("MID", "triangle", (0.3, 1.2, 3.5)),
              ("FAR", "shoulder_right", (1.2, 3.5)),
          )),
          ladder("speed_goal", "m/s", (-5, 5), ["NFAST", "NSLOW", "ZERO", "SLOW", "FAST", "WARP"],
                 [-1.5, -0.6, 0, 0.6, 1.5, 2.5]),
          output("Opitch_nav", "rad", SEVEN, [-0.25, -0.12, -0.05, 0, 0.05, 0.12, 0.25]),
          lambda d, v: clip(0.2 * (min(0.6 * d, 2.5) - v) + 0.05 * min(d / 0.3, 1.0),
                            -0.25, 0.25), "HNAV")


if __name__ == "__main__":
    main()
