"""reports.uq_figures: what a reader sees on the Monte Carlo panels (labels that do not
run into one another)."""

import pytest

import reports.uq_figures as uq_figures


def _drawn(monkeypatch, figures):
    """The figure :func:`reports.uq_figures.panels_png` lays out, drawn, not closed."""
    kept = []

    def save(fig, path):
        from reports.figures import lighten_log_ticks

        lighten_log_ticks(fig)
        fig.tight_layout()
        fig.canvas.draw()
        kept.append(fig)

    monkeypatch.setattr(uq_figures, "save", save)
    uq_figures.panels_png(figures, title="t")
    return kept[0]


def _convergence(n):
    return {"kind": "convergence", "output": "P1_band_50_300", "unit": "W Hz", "n": n,
            "mean": [7.5e-5 + 1e-7 * i for i in range(len(n))],
            "sem": [1e-6 / (i + 1) for i in range(len(n))]}


@pytest.mark.parametrize("n, ticks", [
    ([8, 16], ["8", "16"]),  # a quick run: less than a decade, once labelled by minor ticks only
    ([8, 16, 32, 64, 128, 256, 512], ["8", "16", "32", "64", "128", "256", "512"]),
    ([2 ** k for k in range(3, 15)], [f"{2 ** k}" for k in range(3, 15, 2)]),  # at most eight
])
def test_convergence_panels_label_the_sample_sizes(monkeypatch, n, ticks):
    fig = _drawn(monkeypatch, [_convergence(n), _convergence(n)])
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ticks
    assert not ax.xaxis.get_minorticklocs().size
    try:
        for a in fig.axes[:2]:
            labels = a.get_xticklabels(which="both") + a.get_yticklabels(which="both")
            assert {t.get_fontsize() for t in labels} == {6.0}
            # the scale of the values ("1e-5"): as small as the labels it scales, not
            # the default 10 points that ran into the panel's title
            assert a.yaxis.get_offset_text().get_fontsize() == 6.0
            assert a.yaxis.get_offset_text().get_text() != ""
    finally:
        import matplotlib.pyplot as plt

        plt.close(fig)
