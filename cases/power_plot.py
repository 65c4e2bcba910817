"""Figures of power flow spectra (matplotlib, no screen needed)."""

from __future__ import annotations

from pathlib import Path

from sandwich.errors import CaseError

__all__ = ["plot_power"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_power(results: dict, path: Path, keys=None, title: str = "") -> None:
    """Log-log spectra of the powers of one or more results (label -> PowerResult)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    styles = ["-", "--", ":", "-."]
    for j, (label, r) in enumerate(results.items()):
        for k in keys or list(r.power_w):
            ax.loglog(r.frequency_hz, r.power_w[k], styles[j % len(styles)],
                      label=f"{k}" if len(results) == 1 else f"{k} {label}")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("time-averaged power [W]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    _save(fig, path, plt)


def _save(fig, path: Path, plt) -> None:
    try:
        fig.tight_layout()
        fig.set_layout_engine(None)  # laid out: savefig draws once (reports.figures.save)
        fig.savefig(path, dpi=120)
    except OSError as exc:
        raise CaseError("command line", "--plot", f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        plt.close(fig)
