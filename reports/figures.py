"""Matplotlib figures of the report (PNG, Agg backend), one function per figure kind."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["deviation_plot", "shapes_plot", "bars_plot", "spectra_plot", "save"]

_DPI = 110


def save(fig, path) -> None:
    """Lay out, write as PNG and close a figure (:func:`lighten_log_ticks` first).

    ``tight_layout`` leaves a placeholder layout engine on the figure, and
    ``savefig`` then draws the whole figure once more before the real drawing,
    for a layout that has nothing left to do; with the engine removed after the
    layout it draws once. The PNG is the same to the byte
    (``tests/test_figure_save.py``), a fifth less time (an 18-panel Monte Carlo
    figure: 1.30 -> 1.03 s).
    """
    lighten_log_ticks(fig)
    fig.tight_layout()
    fig.set_layout_engine(None)  # the layout is done: no second drawing in savefig
    fig.savefig(path, dpi=_DPI)
    plt.close(fig)


def lighten_log_ticks(fig) -> None:
    """Minor ticks at 2 and 5 times the powers of ten only, on the logarithmic axes
    that span a decade or more.

    Matplotlib puts minor ticks at 2, 3, ..., 9 times every power of ten, and a
    tick is a handful of artists, each laid out twice (once by tight_layout): on
    the report's figures of many log-scale panels that was most of the drawing
    time (a 15-panel log-log figure of two decades: 1.75 s, 1.0 s with these
    ticks). An axis of less than a decade keeps matplotlib's own minor ticks:
    they carry its only labels. An axis whose figure turned its minor ticks off
    (``NullLocator``) keeps them off.
    """
    from matplotlib.ticker import LogLocator, NullLocator

    for ax in fig.axes:
        for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            lo, hi = sorted(abs(v) for v in lim)
            if (axis.get_scale() == "log" and lo > 0 and hi / lo >= 10.0
                    and not isinstance(axis.get_minor_locator(), NullLocator)):
                axis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))


def deviation_plot(path, x, series: dict, *, title: str, xlabel: str, ylabel: str,
                   band: float | None = None):
    """Relative deviations per mode, one marker line per series."""
    fig, ax = plt.subplots(figsize=(7.0, 3.6))
    for i, (name, y) in enumerate(series.items()):
        ax.plot(x, y, marker="os^dv<>"[i % 7], label=name)
    ax.axhline(0.0, color="k", lw=0.8)
    if band is not None:
        ax.axhspan(-band, band, color="0.9", zorder=0, label=f"±{band:g}")
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
    ax.set_xticks(x)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, path)


def shapes_plot(path, x_mm, panels: list[dict], *, title: str, ylabel: str, ncols: int = 2):
    """Mode shapes: one panel per mode; each panel a dict with 'title' and
    'lines' = [(label, y, style)]."""
    n = len(panels)
    nrows = int(np.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 2.1 * nrows), squeeze=False,
                             sharex=True)
    for ax, panel in zip(axes.flat, panels):
        for label, y, style in panel["lines"]:
            ax.plot(x_mm, y, style, label=label, lw=1.2)
        ax.set_title(panel["title"], fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=6, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("x [mm]", fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.supylabel(ylabel, fontsize=8)
    save(fig, path)


def bars_plot(path, x, series: dict, *, title: str, xlabel: str, ylabel: str,
              xticklabels=None):
    """Grouped bars per mode (loss factors)."""
    fig, ax = plt.subplots(figsize=(7.0, 3.6))
    k = len(series)
    w = 0.8 / max(k, 1)
    for i, (name, y) in enumerate(series.items()):
        ax.bar(np.asarray(x) + (i - (k - 1) / 2) * w, y, width=w, label=name)
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
    ax.set_xticks(x)
    if xticklabels is not None:
        ax.set_xticklabels(xticklabels, fontsize=7, rotation=45, ha="right")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    save(fig, path)


def spectra_plot(path, f_hz, series: dict, *, title: str, ylabel: str = "power [dB re 1 W]",
                 db: bool = True):
    """Power spectra on log frequency, in dB re 1 W (or W)."""
    fig, ax = plt.subplots(figsize=(7.0, 3.8))
    for name, y in series.items():
        y = np.asarray(y, dtype=float)
        ax.semilogx(f_hz, 10 * np.log10(np.maximum(y, 1e-30)) if db else y, label=name, lw=1.1)
    ax.set(title=title, xlabel="frequency [Hz]", ylabel=ylabel)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    save(fig, path)
