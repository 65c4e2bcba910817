"""Trend sparklines: a list of numbers to a small inline SVG.

Plain data in, a string out: the run report (or any HTML page) drops the
string in where the trend should appear.
"""

from __future__ import annotations

import html
import math

__all__ = ["sparkline_svg"]

_STATUS_COLOUR = {"FAIL": "#c62828", "KNOWN": "#b7791f"}


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _segments(values, xs, ys) -> list[list[tuple[float, float]]]:
    """Runs of consecutive finite values (a gap where a value is missing)."""
    segs, cur = [], []
    for v, x, y in zip(values, xs, ys):
        if _finite(v):
            cur.append((x, y))
        elif cur:
            segs.append(cur)
            cur = []
    if cur:
        segs.append(cur)
    return segs


def _coords(values, width: float, height: float, pad: float):
    finite = [v for v in values if _finite(v)]
    lo, hi = min(finite), max(finite)
    n = len(values)
    xs = [pad + (width - 2 * pad) * (i / (n - 1) if n > 1 else 0.5) for i in range(n)]
    span = hi - lo
    ys = [height / 2 if not _finite(v) or span == 0 else
          height - pad - (height - 2 * pad) * (v - lo) / span for v in values]
    return xs, ys, lo, hi


def _default_title(values) -> str:
    finite = [v for v in values if _finite(v)]
    last = next((v for v in reversed(values) if _finite(v)), None)
    return (f"{len(finite)} values, min {min(finite):.6g}, max {max(finite):.6g}, "
            f"last {last:.6g}")


def sparkline_svg(values, *, width: int = 120, height: int = 24, statuses=None,
                  title: str | None = None, stroke: str = "#33658a") -> str:
    """An inline SVG line of ``values`` (oldest first), the last point marked.

    Parameters
    ----------
    values : sequence of float or None
        The series; None (or a non-finite value) leaves a gap.
    width, height : int
        Size in CSS pixels.
    statuses : sequence of str, optional
        A status per value: ``FAIL`` points are drawn red, ``KNOWN`` amber.
    title : str, optional
        Tooltip and accessible name; default the count, range and last value.
    stroke : str
        Line colour.

    Returns
    -------
    str
        ``<svg ...>...</svg>``; with no finite value, an empty frame titled
        "no data".

    Examples
    --------
    >>> s = sparkline_svg([1.0, 2.0, None, 3.0])
    >>> s.startswith("<svg") and s.count("<polyline") == 2
    True
    """
    values = list(values)
    head = (f'<svg xmlns="http://www.w3.org/2000/svg" class="sparkline" width="{width}" '
            f'height="{height}" viewBox="0 0 {width} {height}" role="img"')
    if not any(_finite(v) for v in values):
        return f'{head} aria-label="no data"><title>no data</title></svg>'
    label = html.escape(title if title is not None else _default_title(values), quote=True)
    xs, ys, _, _ = _coords(values, width, height, pad=3.0)
    parts = [f'{head} aria-label="{label}"><title>{label}</title>']
    for seg in _segments(values, xs, ys):
        pts = " ".join(f"{x:.1f},{y:.1f}" for x, y in seg)
        if len(seg) == 1:
            parts.append(f'<polyline points="{pts}" fill="none" stroke="{stroke}"/>')
        else:
            parts.append(f'<polyline points="{pts}" fill="none" stroke="{stroke}" '
                         f'stroke-width="1.5" stroke-linejoin="round"/>')
    for i, (v, x, y) in enumerate(zip(values, xs, ys)):
        colour = _STATUS_COLOUR.get((statuses or [None] * len(values))[i]) if statuses else None
        if _finite(v) and (colour or i == len(values) - 1):
            parts.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="2" fill="{colour or stroke}"/>')
    parts.append("</svg>")
    return "".join(parts)
