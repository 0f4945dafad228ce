"""The charts every section can draw: speed against error with the Pareto front, stability
curves (error and time against a swept parameter), growth curves (time and work counters
against problem size on log-log axes, with the fitted exponent). Each returns a matplotlib
figure; Report.chart saves it."""
import json

import matplotlib
matplotlib.use("Agg")
matplotlib.rcParams["svg.hashsalt"] = "fcv-report"  # the same SVG ids every run: reproducible charts
import matplotlib.pyplot as plt  # noqa: E402

from .analysis import fit_exponent, pareto_front  # noqa: E402
from .load import growth_size, median_ms, ordered, sweep_value, variant_label  # noqa: E402

VARIANT_MARKERS = ["o", "s", "^", "D", "v", "P", "X", "<", ">", "*", "h"]


def variant_styles():
    """A function variant -> (marker, colour), the same variant the same style in every chart."""
    assigned = {}
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    def style(variant):
        if variant not in assigned:
            i = len(assigned)
            assigned[variant] = (VARIANT_MARKERS[i % len(VARIANT_MARKERS)], colours[i % len(colours)])
        return assigned[variant]
    return style


def colour_cycle():
    return plt.rcParams["axes.prop_cycle"].by_key()["color"]


def use_log(values):
    return bool(values) and all(v is not None and v > 0 for v in values)


def unique_legend(ax, **kw):
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    if unique:
        ax.legend(unique.values(), unique.keys(), **kw)


def budget_limits(records, metric):
    """The distinct limits the records' budgets put on a metric."""
    budgets = {json.dumps(r.get("budget"), sort_keys=True): r.get("budget") for r in records}
    return ordered((b or {}).get(metric.budget_key()) for b in budgets.values() if (b or {}).get(metric.budget_key()) is not None)


def speed_error_chart(title, records, spec, style):
    """Time per frame (log) against the primary error metric, one marker per variant, peers hollow,
    the Pareto front per case (variants of different scenes do not compete), each reference's
    time as a dotted line, the error budget dash-dotted."""
    metric = spec.primary
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    points = []
    for r in records:
        t = median_ms(r)
        if r.get("failed") or t is None or t <= 0:
            continue
        if r.get("error") is None:  # the reference: exact by definition, a line at its time
            ax.axvline(t, color="0.5", linestyle=":", linewidth=1)
            ax.annotate("reference " + r["case"], (t, 0.02), xycoords=("data", "axes fraction"), rotation=90,
                        fontsize=7, color="0.4", ha="right", va="bottom")
            continue
        e = spec.value(r)
        if e is not None:
            points.append((t, e, r))
    for t, e, r in points:
        marker, colour = style(r["variant"])
        peer = bool(r.get("peer"))
        ax.scatter([t], [e], marker=marker, s=64 if peer else 48, zorder=3,
                   facecolors="none" if peer else colour, edgecolors=colour, linewidths=1.6,
                   label=variant_label(r))
    for case in ordered(r["case"] for _, _, r in points):
        front = pareto_front([(t, e) for t, e, r in points if r["case"] == case], metric.higher_is_better)
        if len(front) > 1:
            ax.plot([p[0] for p in front], [p[1] for p in front], color="tab:red", linewidth=1, linestyle="--",
                    zorder=2, label="Pareto front (per case)")
        elif front:
            ax.scatter([front[0][0]], [front[0][1]], s=180, facecolors="none", edgecolors="tab:red", zorder=2,
                       label="Pareto front (per case)")
    for limit in budget_limits(records, metric):
        ax.axhline(limit, color="tab:orange", linewidth=1, linestyle="-.", label="error budget")
    ax.set_xscale("log")
    log_y = metric.scale != "db" and use_log([p[1] for p in points])
    if log_y:
        ax.set_yscale("log")
    ax.set_xlabel("time per frame (ms, log scale)")
    ax.set_ylabel(metric.axis_label() + (" (log scale)" if log_y else ""))
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    unique_legend(ax, fontsize=8, loc="best")
    return fig


def first_over_budget(records):
    """The first point (by swept value) of one variant's records outside its budget, or None."""
    return next((r for r in sorted(records, key=sweep_value) if not r.get("within_budget")), None)


def stability_chart(group, records, spec, style, decorate=None):
    """Error (top) and time (bottom) against the swept value, one line per variant; where a variant
    first leaves its budget (or fails) a dashed line. `decorate(ax_error, ax_time, records, spec)`
    adds a technique's own marks."""
    metric = spec.primary
    field = records[0]["sweep"]["field"]
    fig, (ax_e, ax_t) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    errors, times = [], []
    for variant in ordered(r["variant"] for r in records):
        rs = sorted((r for r in records if r["variant"] == variant), key=sweep_value)
        marker, colour = style(variant)
        ok = [r for r in rs if not r.get("failed")]
        times += [median_ms(r) for r in ok]
        ax_t.plot([sweep_value(r) for r in ok], [median_ms(r) for r in ok], marker=marker, color=colour, markersize=3,
                  linewidth=1, label=variant_label(rs[0]))
        scored = [(sweep_value(r), spec.value(r)) for r in ok if r.get("error") is not None]
        scored = [p for p in scored if p[1] is not None]
        errors += [p[1] for p in scored]
        if scored:
            ax_e.plot([p[0] for p in scored], [p[1] for p in scored], marker=marker, color=colour, markersize=3,
                      linewidth=1, label=variant_label(rs[0]))
        broken = first_over_budget(rs)  # the reference is always within
        if broken is not None:
            x = sweep_value(broken)
            for ax in (ax_e, ax_t):
                ax.axvline(x, color=colour, linestyle="--", linewidth=1)
            ax_e.annotate("%s breaks down" % variant, (x, 0.95), xycoords=("data", "axes fraction"), fontsize=7,
                          color=colour, rotation=90, ha="right", va="top")
    for limit in budget_limits(records[:1], metric):
        ax_e.axhline(limit, color="tab:orange", linewidth=1, linestyle="-.", label="error budget")
    if metric.scale != "db" and use_log(errors):
        ax_e.set_yscale("log")
    if use_log(times):  # a sweep whose every point failed has no times to put on a log axis
        ax_t.set_yscale("log")
    ax_e.set_ylabel(metric.axis_label())
    ax_t.set_ylabel("time per frame (ms, log)" if use_log(times) else "time per frame (ms)")
    if decorate:
        decorate(ax_e, ax_t, records, spec)
    ax_t.set_xlabel(field)
    ax_e.set_title("stability sweep %s" % group)
    for ax in (ax_e, ax_t):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    return fig


def growth_chart(group, series, size_label):
    """Time (top) and work counters (bottom, when any) against problem size on log-log axes.
    `series`: [(panel "time"|"work", label, xs, ys, PowerFit or None, (marker, colour))]; the fitted
    exponent goes into the legend and the fitted line is drawn dotted."""
    panels = ["time"] + (["work"] if any(s[0] == "work" for s in series) else [])
    fig, axes = plt.subplots(len(panels), 1, figsize=(6.4, 3.4 * len(panels)), sharex=True, squeeze=False)
    axes = {p: axes[i][0] for i, p in enumerate(panels)}
    for panel, label, xs, ys, fit, (marker, colour), *_ in series:
        ax = axes[panel]
        legend = label + (" (∝ size^%.2f)" % fit.exponent if fit else "")
        ax.plot(xs, ys, marker=marker, color=colour, markersize=4, linewidth=1, label=legend)
        if fit:
            lo, hi = min(xs), max(xs)
            ax.plot([lo, hi], [fit(lo), fit(hi)], color=colour, linestyle=":", linewidth=1)
    axes["time"].set_ylabel("time per frame (ms, log)")
    if "work" in axes:
        axes["work"].set_ylabel("work counters (log)")
    axes[panels[-1]].set_xlabel(size_label + " (log)")
    axes["time"].set_title("growth sweep %s" % group)
    for ax in axes.values():
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    return fig


def growth_series(records, counters, style):
    """The series of growth_chart and their fits: time per variant, then each counter per variant;
    each series ends with its variant and quantity ("time" or the counter's name)."""
    out = []
    for variant in ordered(r["variant"] for r in records):
        rs = sorted((r for r in records if r["variant"] == variant and not r.get("failed")
                     and growth_size(r) is not None), key=growth_size)
        if not rs:
            continue
        xs = [growth_size(r) for r in rs]
        quantities = [("time", "time", [median_ms(r) for r in rs])]
        for c in counters:
            ys = [(r.get("counters") or {}).get(c) for r in rs]
            if any(y for y in ys):
                quantities.append(("work", c, ys))
        for panel, quantity, ys in quantities:
            pts = [(x, y) for x, y in zip(xs, ys) if y is not None and y > 0]
            if not pts:
                continue
            label = variant_label(rs[0]) + ("" if panel == "time" else ": " + quantity)
            out.append((panel, label, [p[0] for p in pts], [p[1] for p in pts],
                        fit_exponent([p[0] for p in pts], [p[1] for p in pts]), style(variant), variant, quantity))
    return out
