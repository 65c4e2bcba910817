"""reports.figures.save: one drawing in savefig, the same PNG to the byte."""

import io

import numpy as np

import reports.figures as figures
from reports.uq_figures import panels_plot


def _panels():
    rng = np.random.default_rng(3)
    out = []
    for i in range(6):
        v = rng.normal(1e-5, 1e-7, 16)
        counts, edges = np.histogram(v, 8)
        out.append({"kind": "histogram", "output": f"P{i}", "unit": "W",
                    "edges": edges.tolist(), "counts": counts.tolist(), "mean": float(v.mean()),
                    "percentiles": {"p5": float(np.percentile(v, 5))}})
    return out


def _as_before(fig, path):
    """save as it was: the placeholder engine tight_layout leaves kept for savefig."""
    figures.lighten_log_ticks(fig)
    fig.tight_layout()
    fig.savefig(path, dpi=figures._DPI)
    figures.plt.close(fig)


def _png(monkeypatch, save):
    import reports.uq_figures as uq

    monkeypatch.setattr(uq, "save", save)
    buf = io.BytesIO()
    panels_plot(buf, _panels(), title="t")
    return buf.getvalue()


def test_save_draws_once_and_writes_the_same_png(monkeypatch):
    draws = []
    real = figures.plt.Figure.draw

    def counted(self, renderer):
        draws.append(1)
        return real(self, renderer)

    before = _png(monkeypatch, _as_before)
    monkeypatch.setattr(figures.plt.Figure, "draw", counted)
    after = _png(monkeypatch, figures.save)
    assert len(draws) == 1
    assert after == before and after.startswith(b"\x89PNG")
