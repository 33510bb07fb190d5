"""Plots of planning runs (matplotlib, headless): the annealing energy curve."""

from __future__ import annotations

from pathlib import Path

__all__ = ["plot_energy_trace"]


def plot_energy_trace(traces: dict, path: str | Path, title: str = "") -> Path:
    """Plot energy over annealing steps: ``traces`` maps label -> (current, best) arrays."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, (label, (cur, best)) in enumerate(traces.items()):
        color = f"C{i % 10}"
        x = np.arange(1, len(cur) + 1)
        ax.plot(x, cur, color=color, lw=0.6, alpha=0.45)
        ax.plot(x, best, color=color, lw=1.8, label=f"{label} (best)")
    ax.set_xscale("log")
    ax.set_xlabel("annealing step (log scale)")
    ax.set_ylabel("energy (GraspIt units; < 0 = potential force closure)")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or "simulated annealing energy (thin: current state, thick: best)")
    fig.tight_layout()
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p
