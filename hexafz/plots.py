"""Pictures: a control surface (3-D and heat map, or a curve) and every variable's sets."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from hexafz.membership import membership
from hexafz.model import Controller, Variable
from hexafz.surface import Surface, default_range


def _label(v: Variable) -> str:
    return f"{v.name} [{v.unit}]" if v.unit else v.name


def _plot_sets(ax: Any, var: Variable) -> None:
    lo, hi = default_range(var)
    x = np.linspace(lo, hi, 801)
    bps = [b for t in var.terms for b in t.shape.breakpoints() if lo < b < hi]
    x = np.unique(np.concatenate([x, np.array(bps, dtype=np.float64)]))
    for t in var.terms:
        if t.shape.kind in ("constant", "linear"):
            continue
        if t.shape.kind == "singleton":
            ax.vlines(t.shape.params[0], 0, 1, label=t.name)
            continue
        ax.plot(x, membership(t.shape, x), label=t.name)
    ax.set_xlabel(_label(var))
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel("degree")
    ax.legend(fontsize=6, loc="upper right", ncol=2)


def plot_surface(surface: Surface, controller: Controller, path: str | Path) -> None:
    """Write a PNG: the surface (3-D and heat map for two inputs, a curve for one) of every
    output, then the membership functions of every variable, labelled with names and units."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n_out = len(surface.output_names)
    two = len(surface.varying) == 2
    variables = [*controller.inputs, *controller.outputs]
    n_sets = len(variables)
    rows = n_out + (n_sets + 2) // 3
    fig = plt.figure(figsize=(12, 3.6 * rows))
    gs = fig.add_gridspec(rows, 6)
    ins = controller.inputs
    for o in range(n_out):
        ov = controller.outputs[o]
        if two:
            xa, ya = surface.axes
            z = surface.grid(o)
            xv, yv = ins[surface.varying[0]], ins[surface.varying[1]]
            ax3 = fig.add_subplot(gs[o, 0:3], projection="3d")
            xx, yy = np.meshgrid(xa, ya, indexing="ij")
            ax3.plot_surface(xx, yy, z, cmap="viridis", linewidth=0)
            ax3.set_xlabel(_label(xv))
            ax3.set_ylabel(_label(yv))
            ax3.set_zlabel(_label(ov))
            axh = fig.add_subplot(gs[o, 3:6])
            mesh = axh.pcolormesh(xa, ya, z.T, shading="auto", cmap="viridis")
            fig.colorbar(mesh, ax=axh, label=_label(ov))
            axh.set_xlabel(_label(xv))
            axh.set_ylabel(_label(yv))
        else:
            ax = fig.add_subplot(gs[o, :])
            ax.plot(surface.axes[0], surface.values[:, o])
            ax.set_xlabel(_label(ins[surface.varying[0]]))
            ax.set_ylabel(_label(ov))
            ax.grid(True, alpha=0.3)
        fixed = ", ".join(f"{k}={v:g}" for k, v in surface.fixed.items())
        title = f"{controller.name}: {ov.name} ({surface.source})"
        fig.axes[-1].set_title(title + (f", {fixed}" if fixed else ""), fontsize=9)
    for i, var in enumerate(variables):
        r, c = divmod(i, 3)
        ax = fig.add_subplot(gs[n_out + r, 2 * c : 2 * c + 2])
        _plot_sets(ax, var)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
