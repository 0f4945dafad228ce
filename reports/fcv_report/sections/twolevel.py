"""Two-level volume rendering (and contour rendering, which imports this section): the generic
section, with the shear-warp's regimes marked on azimuth sweeps."""
import math

from ..load import partition, sweep_value
from . import generic


def azimuth_regimes(ax_e, ax_t, records, spec):
    """Azimuth sweeps (shear-warp): the principal-axis switches at 45° (+ k·90°) and the worst view."""
    if not records[0]["sweep"]["field"].endswith("azimuth"):
        return
    xs = [sweep_value(r) for r in records]
    lo, hi = min(xs), max(xs)
    k = math.ceil((lo - 45) / 90.0)
    while 45 + 90 * k <= hi:
        x = 45 + 90 * k
        for ax in (ax_e, ax_t):
            ax.axvline(x, color="0.4", linestyle=":", linewidth=1.2)
        ax_e.annotate("principal axis switches", (x, 0.05), xycoords=("data", "axes fraction"), fontsize=7,
                      color="0.3", rotation=90, ha="right", va="bottom")
        k += 1
    scored = [r for r in records if r.get("error") is not None and not r.get("failed") and spec.value(r) is not None]
    if scored:
        worst = (min if spec.primary.higher_is_better else max)(scored, key=spec.value)
        ax_e.scatter([sweep_value(worst)], [spec.value(worst)], s=140, facecolors="none", edgecolors="tab:red",
                     zorder=4, label="worst view: %g° (%s)" % (sweep_value(worst), worst["variant"]))


def render(report, ctx, technique, records):
    plain, stability, growth = partition(records, ctx.doc)
    generic.heading(report, ctx, technique)
    generic.summary(report, ctx, technique, plain)
    generic.thread_comparison(report, technique, plain)
    generic.stability_sweeps(report, ctx, technique, stability, decorate=azimuth_regimes)
    generic.growth_sweeps(report, ctx, technique, growth)
