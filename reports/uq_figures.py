"""Figures of sweeps and Monte Carlo studies, drawn from the studies' figure data.

The computation (:mod:`cases.uq.study`) gives plain figure data, dicts with a
``kind``: ``histogram``, ``convergence``, ``sensitivity_bars``,
``sweep_curve``; :func:`panels_plot` draws a list of them of one kind as one
PNG, one panel per output (Agg backend).
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator, NullLocator  # noqa: E402
import numpy as np  # noqa: E402

from .figures import save  # noqa: E402

__all__ = ["panels_plot", "panels_png", "FIGURE_KINDS"]

FIGURE_KINDS = ("histogram", "convergence", "sensitivity_bars", "sweep_curve")


def _label(d: dict) -> str:
    unit = d.get("unit") or ""
    return f"{d['output']} [{unit}]" if unit else d["output"]


def _histogram(ax, d: dict) -> None:
    edges, counts = np.asarray(d["edges"], float), np.asarray(d["counts"], float)
    if edges.size < 2:
        ax.text(0.5, 0.5, "no finite value", ha="center", va="center", transform=ax.transAxes)
        return
    ax.stairs(counts, edges, fill=True, alpha=0.6)
    ax.axvline(d["mean"], color="k", lw=1.0, label="mean")
    for name, v in d.get("percentiles", {}).items():
        if v is not None and math.isfinite(v):
            ax.axvline(v, color="C3", lw=0.8, ls="--")
    # at most five ticks along the values: a narrow scatter's labels carry five digits
    # each, and more of them ran into one another
    ax.xaxis.set_major_locator(MaxNLocator(nbins=4))
    ax.set_xlabel(_label(d), fontsize=7)
    ax.set_ylabel("samples", fontsize=7)


def _convergence(ax, d: dict) -> None:
    n = np.asarray(d["n"], float)
    m = np.asarray(d["mean"], float)
    s = np.nan_to_num(np.asarray(d["sem"], float))
    ax.semilogx(n, m, "o-", ms=3, lw=1.0)
    ax.fill_between(n, m - 2 * s, m + 2 * s, alpha=0.25, lw=0)
    # the sample sizes themselves as the ticks (at most eight of them), in plain numbers:
    # a log axis of the doublings 8, 16, ..., 512 labels only its decades, and one of
    # less than a decade (a quick run's 8 and 16) only its minor ticks
    if n.size:
        ticks = n[::int(math.ceil(n.size / 8))]
        ax.set_xticks(ticks, [f"{v:g}" for v in ticks])
        ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xlabel("samples N", fontsize=7)
    ax.set_ylabel(f"mean ± 2 sem, {_label(d)}", fontsize=6)


def _sensitivity(ax, d: dict) -> None:
    names = d["parameters"]
    x = np.arange(len(names))
    for j, (k, c) in enumerate((("S1", "S1_conf"), ("ST", "ST_conf"))):
        y = np.nan_to_num(np.asarray(d[k], float))
        e = np.nan_to_num(np.asarray(d[c], float))
        ax.bar(x + (j - 0.5) * 0.38, y, width=0.38, yerr=e, capsize=2, label=k)
    ax.set_xticks(x)
    ax.set_xticklabels(names, fontsize=6, rotation=30, ha="right")
    ax.set_ylabel(f"Sobol index, {d['output']}", fontsize=6)
    ax.axhline(0.0, color="k", lw=0.6)


def _sweep(ax, d: dict) -> None:
    ys = [v for s in d["series"] for v in s["y"] if v is not None and math.isfinite(v)]
    log_y = bool(ys) and min(ys) > 0 and max(ys) / min(ys) >= 10
    for s in d["series"]:
        ax.plot(s["x"], s["y"], "o-", ms=3, lw=1.0, label=s["label"])
    if d.get("log_x"):
        ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    ax.set_xlabel(d["x_name"], fontsize=7)
    ax.set_ylabel(_label(d), fontsize=7)
    if len(d["series"]) > 1:
        ax.legend(fontsize=5)


_DRAW = {"histogram": _histogram, "convergence": _convergence,
         "sensitivity_bars": _sensitivity, "sweep_curve": _sweep}


def panels_png(figures: list[dict], *, title: str, ncols: int = 3) -> bytes:
    """:func:`panels_plot`'s PNG as bytes (for a worker process to draw and return)."""
    import io

    buf = io.BytesIO()
    panels_plot(buf, figures, title=title, ncols=ncols)
    return buf.getvalue()


def panels_plot(path, figures: list[dict], *, title: str, ncols: int = 3) -> None:
    """One PNG of figure data of one kind, a panel per entry (per output); ``path``
    a file name or a binary file object."""
    kinds = {d["kind"] for d in figures}
    if len(kinds) != 1 or not kinds <= set(_DRAW):
        raise ValueError(f"expected figure data of one kind of {FIGURE_KINDS}, got {kinds}")
    draw = _DRAW[kinds.pop()]
    n = len(figures)
    ncols = max(1, min(ncols, n))
    nrows = int(math.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.3 * ncols, 2.5 * nrows), squeeze=False)
    for ax, d in zip(axes.flat, figures):
        draw(ax, d)
        ax.set_title(d["output"], fontsize=8)
        # minor ticks too: a log axis of less than a decade labels only those (a quick
        # run's 8 and 16 samples), at 10 points they ran into one another; and the
        # offset ("1e-5") at the size of the labels it scales, clear of the title
        ax.tick_params(which="both", labelsize=6)
        ax.xaxis.get_offset_text().set_fontsize(6)
        ax.yaxis.get_offset_text().set_fontsize(6)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    if figures[0]["kind"] == "sensitivity_bars":
        axes.flat[0].legend(fontsize=6)
    fig.suptitle(title, fontsize=10)
    save(fig, path)
