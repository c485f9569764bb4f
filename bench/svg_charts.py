"""Small-multiple line charts as standalone SVG, for the benchmark report (standard library only).

A figure is a grid of panels; each panel has its own axes (linear or logarithmic) and a list of
series. Series keep one style across a figure, so one legend at the top serves every panel.
"""
import math
from dataclasses import dataclass, field
from xml.sax.saxutils import escape

PANEL_W, PANEL_H = 300, 215
MARGIN_L, MARGIN_R, MARGIN_T, MARGIN_B = 62, 14, 28, 42


@dataclass
class Style:
    color: str
    dash: str = ""          # SVG stroke-dasharray, "" for solid
    marker: str = "circle"  # circle or square


@dataclass
class Series:
    label: str
    xs: list
    ys: list
    style: Style


@dataclass
class Panel:
    title: str
    xlabel: str
    ylabel: str
    series: list = field(default_factory=list)
    xlog: bool = False
    ylog: bool = False
    xticks: list = None     # explicit tick positions (data units); None: automatic


def _nice_linear_ticks(lo, hi, count=5):
    if hi <= lo:
        hi = lo + (abs(lo) or 1.0)
    raw = (hi - lo) / count
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.floor(lo / step) * step
    ticks, t = [], first
    while t <= hi + step * 1e-9:
        ticks.append(round(t, 12))
        t += step
    if ticks[-1] < hi:
        ticks.append(ticks[-1] + step)
    return ticks


def _log_ticks(lo, hi):
    a, b = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
    if b == a:
        b = a + 1
    decades = [10 ** e for e in range(a, b + 1)]
    if b - a <= 2:  # a short range: 1, 2, 5 per decade, trimmed to the data
        fine = [m * 10 ** e for e in range(a, b + 1) for m in (1, 2, 5)]
        inside = [t for t in fine if lo <= t <= hi]
        below = [t for t in fine if t < lo]
        above = [t for t in fine if t > hi]
        return ([below[-1]] if below else []) + inside + ([above[0]] if above else [])
    return decades


def _fmt(v):
    if v == 0:
        return "0"
    a = abs(v)
    if a >= 1e5:
        m, e = f"{v:.1e}".split("e")
        return f"{m.rstrip('0').rstrip('.')}e{int(e)}"
    if a < 1e-3:
        return f"{v:.3g}"
    if a >= 100:
        return f"{v:,.0f}"
    return f"{v:g}"


class _Axis:
    def __init__(self, values, log, lo_px, hi_px, ticks=None):
        vals = [v for v in values if v is not None and math.isfinite(v) and (v > 0 or not log)]
        if not vals:
            vals = [1.0]
        lo, hi = min(vals), max(vals)
        if log:
            self.ticks = ticks or _log_ticks(lo, hi)
            lo, hi = min(lo, self.ticks[0]), max(hi, self.ticks[-1])
            if lo == hi:
                lo, hi = lo / 2, hi * 2
            self.f = math.log10
        else:
            if lo > 0 and lo < 0.5 * hi:
                lo = 0.0  # counts and sizes read best from zero
            self.ticks = ticks or _nice_linear_ticks(lo, hi)
            lo, hi = min(lo, self.ticks[0]), max(hi, self.ticks[-1])
            if lo == hi:
                hi = lo + 1
            self.f = lambda v: v
        self.lo, self.hi = self.f(lo), self.f(hi)
        self.lo_px, self.hi_px = lo_px, hi_px

    def __call__(self, v):
        return self.lo_px + (self.f(v) - self.lo) / (self.hi - self.lo) * (self.hi_px - self.lo_px)


def _panel_svg(p, ox, oy):
    out = []
    x0, x1 = ox + MARGIN_L, ox + PANEL_W - MARGIN_R
    y0, y1 = oy + PANEL_H - MARGIN_B, oy + MARGIN_T
    xs = [x for s in p.series for x in s.xs]
    ys = [y for s in p.series for y in s.ys]
    ax = _Axis(xs, p.xlog, x0, x1, p.xticks)
    ay = _Axis(ys, p.ylog, y0, y1)
    out.append(f'<rect x="{x0}" y="{y1}" width="{x1 - x0}" height="{y0 - y1}" fill="#fff" stroke="#999"/>')
    for t in ay.ticks:
        y = ay(t)
        out.append(f'<line x1="{x0}" y1="{y:.1f}" x2="{x1}" y2="{y:.1f}" stroke="#e4e4e4"/>')
        out.append(f'<text x="{x0 - 4}" y="{y + 3.5:.1f}" text-anchor="end">{_fmt(t)}</text>')
    for t in ax.ticks:
        x = ax(t)
        out.append(f'<line x1="{x:.1f}" y1="{y0}" x2="{x:.1f}" y2="{y0 + 4}" stroke="#999"/>')
        out.append(f'<text x="{x:.1f}" y="{y0 + 15}" text-anchor="middle">{_fmt(t)}</text>')
    out.append(f'<text x="{(x0 + x1) / 2:.1f}" y="{y0 + 32}" text-anchor="middle">{escape(p.xlabel)}</text>')
    out.append(f'<text transform="translate({ox + 13},{(y0 + y1) / 2:.1f}) rotate(-90)" '
               f'text-anchor="middle">{escape(p.ylabel)}</text>')
    out.append(f'<text x="{(x0 + x1) / 2:.1f}" y="{oy + 17}" text-anchor="middle" font-weight="bold">'
               f'{escape(p.title)}</text>')
    for s in p.series:
        pts = [(ax(x), ay(y)) for x, y in zip(s.xs, s.ys)
               if y is not None and math.isfinite(y) and (y > 0 or not p.ylog)]
        if not pts:
            continue
        dash = f' stroke-dasharray="{s.style.dash}"' if s.style.dash else ""
        path = " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)
        out.append(f'<polyline points="{path}" fill="none" stroke="{s.style.color}" stroke-width="1.6"{dash}>'
                   f'<title>{escape(s.label)}</title></polyline>')
        for x, y in pts:
            out.append(_marker(s.style, x, y))
    return out


def _marker(style, x, y):
    if style.marker == "square":
        return f'<rect x="{x - 3:.1f}" y="{y - 3:.1f}" width="6" height="6" fill="{style.color}"/>'
    return f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3" fill="{style.color}"/>'


def write_figure(path, title, panels, columns, note=""):
    """Writes panels (row-major, `columns` per row) under one title and one legend."""
    rows = math.ceil(len(panels) / columns)
    legend = {}
    for p in panels:
        for s in p.series:
            legend.setdefault(s.label, s.style)
    legend_rows = math.ceil(len(legend) / 4)
    top = 34 + 18 * legend_rows
    width, height = PANEL_W * columns, top + PANEL_H * rows + (20 if note else 6)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="11">',
           f'<rect width="{width}" height="{height}" fill="#fafafa"/>',
           f'<text x="{width / 2}" y="20" text-anchor="middle" font-size="14" font-weight="bold">{escape(title)}</text>']
    for i, (label, style) in enumerate(legend.items()):
        lx, ly = 20 + (i % 4) * (width - 40) / 4, 38 + 18 * (i // 4)
        dash = f' stroke-dasharray="{style.dash}"' if style.dash else ""
        out.append(f'<line x1="{lx:.1f}" y1="{ly}" x2="{lx + 26:.1f}" y2="{ly}" stroke="{style.color}" '
                   f'stroke-width="1.6"{dash}/>')
        out.append(_marker(style, lx + 13, ly))
        out.append(f'<text x="{lx + 32:.1f}" y="{ly + 4}">{escape(label)}</text>')
    for i, p in enumerate(panels):
        out += _panel_svg(p, (i % columns) * PANEL_W, top + (i // columns) * PANEL_H)
    if note:
        out.append(f'<text x="8" y="{height - 7}" fill="#555">{escape(note)}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
