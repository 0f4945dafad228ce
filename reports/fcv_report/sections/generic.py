"""The section every technique gets: a table of its cases (data set, size, variant, time,
speed-up, error, model size, the technique's report counters, budget), a speed-versus-error chart
per data set, the cases run at several thread counts side by side, its stability sweeps and its
growth sweeps. Technique sections call these pieces and add their own."""
import os
import re

from ..charts import first_over_budget, growth_chart, growth_series, speed_error_chart, stability_chart
from ..fmt import DASH, Strong, file_stem, fmt_bytes, fmt_count, fmt_ms, fmt_ratio, fmt_size
from ..load import (dataset, group_by, is_reference, median_ms, ordered, partition, sweep_value,
                    thread_label, thread_order, thread_split, variant_label)
from ..metrics import error_spec


def render(report, ctx, technique, records):
    plain, stability, growth = partition(records, ctx.doc)
    heading(report, ctx, technique)
    summary(report, ctx, technique, plain)
    thread_comparison(report, technique, plain)
    stability_sweeps(report, ctx, technique, stability)
    growth_sweeps(report, ctx, technique, growth)


def heading(report, ctx, technique):
    report.heading(2, technique)
    description = ctx.info(technique).get("description")
    if description:
        report.text("*%s*" % description)


# ---------------------------------------------------------------- the technique's table

def counter_title(name):
    return name.replace("_", " ").capitalize()


def voxels_rendered(r):
    """Files without technique descriptors: the voxels_processed counter; ray casters that count
    samples instead say so."""
    c = r.get("counters") or {}
    if "voxels_processed" in c:
        return fmt_count(c["voxels_processed"])
    if "samples" in c:
        return fmt_count(c["samples"]) + " samples"
    return DASH


def counter_columns(info):
    """(header, cell function) per counter the technique's descriptor names for its tables."""
    names = info.get("report_counters")
    if not isinstance(names, list):
        return [("Voxels rendered", voxels_rendered)]
    return [(counter_title(n), lambda r, n=n: fmt_count((r.get("counters") or {}).get(n))) for n in names]


def variant_cell(r):
    """The variant's name, marked when it did not run its own path."""
    if r.get("fallback"):
        return Strong("%s: fallback" % variant_label(r))
    return variant_label(r)


def budget_cell(r):
    return "yes" if r.get("within_budget") else Strong("no")


def speedups(records):
    """Case -> the reference's median time."""
    return {r["case"]: median_ms(r) for r in records if is_reference(r)}


def summary(report, ctx, technique, records):
    """The technique's table (index.md and tables/<technique>.tex) and a speed-versus-error chart
    per data set."""
    if not records:
        return
    spec = error_spec(records)
    counters = counter_columns(ctx.info(technique))
    header = (["Data set", "Size", "Case", "Variant", "Time per frame (ms)", "Speed-up", "Error", "Model size"]
              + [h for h, _ in counters] + ["Within budget"])
    refs = speedups(records)
    case_order = {c: i for i, c in enumerate(ordered(r["case"] for r in records))}
    rows = []
    for r in sorted(records, key=lambda r: case_order[r["case"]]):
        t, ref = median_ms(r), refs.get(r["case"])
        speedup = fmt_ratio(ref / t) if t and ref and r.get("error") is not None else DASH
        rows.append([dataset(r) if "dataset" in r else DASH, fmt_size(r.get("dataset_size")), r["case"], variant_cell(r),
                     fmt_ms(t), speedup, spec.cell(r), fmt_bytes(r.get("model_bytes"))]
                    + [cell(r) for _, cell in counters] + [budget_cell(r)])
    report.table(header, rows, "%s: time per frame and error against the reference" % technique,
                 tex=file_stem(technique))
    for ds, rs in group_by(records, dataset):
        fig = speed_error_chart("%s on %s: speed against error" % (technique, ds), rs, spec, ctx.style)
        report.chart(fig, "speed-error-%s-%s" % (file_stem(technique), file_stem(ds)),
                     "%s on %s: speed against error" % (technique, ds))


# ---------------------------------------------------------------- thread counts

def thread_comparison(report, technique, records):
    """Cases run at several thread counts ("<case>@1t", "<case>@all"): each variant's time at
    each, and each fast variant's speed ratio to each peer of the case at each."""
    multi = [(base, rs) for base, rs in group_by([r for r in records if thread_split(r)[1]], lambda r: thread_split(r)[0])
             if len(ordered(thread_split(r)[1] for r in rs)) > 1]
    if not multi:
        return
    every = [r for _, rs in multi for r in rs]
    suffixes = sorted(ordered(thread_split(r)[1] for r in every), key=thread_order)
    labels = [thread_label(s, [r for r in every if thread_split(r)[1] == s]) for s in suffixes]
    header = ["Case", "Variant"] + ["%s (ms)" % l for l in labels] + ["Speed ratio to peers (%s)" % " / ".join(labels)]
    rows = []
    for base, rs in multi:
        times = {(r["variant"], thread_split(r)[1]): median_ms(r) for r in rs if not r.get("failed")}
        peers = ordered(r["variant"] for r in rs if r.get("peer"))
        for variant, vrs in group_by(rs, lambda r: r["variant"]):
            ratios = []
            if not vrs[0].get("peer") and not is_reference(vrs[0]):
                for p in peers:
                    per = [times[(p, s)] / times[(variant, s)] if times.get((p, s)) and times.get((variant, s)) else None
                           for s in suffixes]
                    ratios.append("%s %s" % (p, " / ".join(fmt_ratio(x) for x in per)))
            rows.append([base, variant_label(vrs[0])] + [fmt_ms(times.get((variant, s))) for s in suffixes]
                        + ["; ".join(ratios) or DASH])
    report.heading(3, "%s at 1 thread and at all threads" % technique)
    report.text("Cases run at several thread counts, each variant's time per frame at each. The speed ratio to a "
                "peer is the peer's time over the variant's (above 1: the variant is faster), at each thread count "
                "in the order of the columns.")
    report.table(header, rows, "%s: time per frame at each thread count, and speed ratios to the peers" % technique,
                 tex="threads-" + file_stem(technique), text_columns=2)


# ---------------------------------------------------------------- stability sweeps

def why_over_budget(r, spec):
    if r.get("failed"):
        return "failed: " + r.get("message", "?")
    if r.get("budget_violations"):
        return "; ".join(r["budget_violations"])
    if r.get("fallback"):
        return "fallback: " + r["fallback"]
    return "over budget: " + spec.cell(r)


def stability_sweeps(report, ctx, technique, records, decorate=None):
    """Per sweep group: where each variant leaves its budget, the error and time curves; then one
    table of every point (folded in index.md, tables/stability-<technique>.tex). `decorate`: see
    charts.stability_chart."""
    if not records:
        return
    report.heading(3, "Stability sweeps")
    rows = []
    for group, rs in group_by(records, lambda r: r["sweep"]["group"]):
        spec = error_spec(rs)
        field = rs[0]["sweep"]["field"]
        report.heading(4, "%s (%s, %s, %d cases)" % (group, technique, dataset(rs[0]), len({r["case"] for r in rs})))
        notes = []
        for variant, vrs in group_by(rs, lambda r: r["variant"]):
            broken = first_over_budget(vrs)
            if broken is not None:
                notes.append("`%s` breaks down at %s = %g (%s)" % (variant, field, sweep_value(broken),
                                                                   why_over_budget(broken, spec)))
            elif any(r.get("error") is not None or r.get("failed") for r in vrs):
                notes.append("`%s` stays within the budget over the whole sweep" % variant if rs[0].get("budget") else
                             "`%s`: no error budget (an exploratory sweep; see the chart and table)" % variant)
        report.bullets(notes)
        report.chart(stability_chart(group, rs, spec, ctx.style, decorate), "stability-" + file_stem(group),
                     "stability %s" % group)
        for r in sorted(rs, key=lambda r: (r["variant"], sweep_value(r))):
            rows.append([group, "%g" % sweep_value(r), variant_label(r), fmt_ms(median_ms(r)), spec.cell(r),
                         budget_cell(r)])
    report.table(["Sweep", "Value", "Variant", "Time (ms)", "Error", "Within budget"], rows,
                 "%s: stability sweeps" % technique, tex="stability-" + file_stem(technique),
                 collapsed="Every point of the %s sweeps (%d records)" % (technique, len(rows)))


# ---------------------------------------------------------------- growth sweeps

FALLBACK_GROWTH_COUNTERS = ["voxels_processed", "samples"]


def growth_sweeps(report, ctx, technique, records):
    """Per growth sweep: time and the report counters against problem size on log-log axes, the
    fitted exponents in the legend and in one table (tables/growth-<technique>.tex)."""
    if not records:
        return
    counters = ctx.info(technique).get("report_counters")
    counters = counters if isinstance(counters, list) else FALLBACK_GROWTH_COUNTERS
    report.heading(3, "Growth with problem size")
    report.text("Time per frame and work counters against the problem size, on log-log axes. The exponent is the "
                "slope of the least-squares line through the points on those axes (time ∝ size^exponent); R² is "
                "that line's fit.")
    rows = []
    for group, rs in group_by(records, lambda r: r["sweep"]["group"]):
        numeric = all(isinstance(sweep_value(r), (int, float)) for r in rs)
        size_label = rs[0]["sweep"]["field"] if numeric else "data set elements"
        datasets = ordered(dataset(r) for r in rs)
        report.heading(4, "%s (%s, %s against %s)" % (
            group, technique, datasets[0] if len(datasets) == 1 else "%s … %s" % (datasets[0], datasets[-1]),
            size_label))
        series = growth_series(rs, counters, ctx.style)
        report.chart(growth_chart(group, series, size_label), "growth-" + file_stem(group), "growth %s" % group)
        for _, _, xs, _, fit, _, variant, quantity in series:
            rows.append([group, variant, quantity, "%.2f" % fit.exponent if fit else DASH,
                         "%.3f" % fit.r2 if fit else DASH, str(len(xs)), "%g–%g" % (min(xs), max(xs))])
    report.table(["Sweep", "Variant", "Quantity", "Exponent", "R²", "Points", "Sizes"], rows,
                 "%s: growth exponents (least squares on log-log axes)" % technique,
                 tex="growth-" + file_stem(technique))


# ---------------------------------------------------------------- images

def image_file_name(name):
    """The name `fcv run --images` gives a case's folder or a variant's picture
    (bench/runner/case_runner.cpp file_name_for)."""
    return re.sub(r"[^A-Za-z0-9._@-]", "_", name)


def saved_picture(ctx, case, variant):
    """The report-relative path of the picture `fcv run --images` saved for case x variant, or None."""
    folder = getattr(ctx, "images_dir", None)
    if not folder:
        return None
    rel = os.path.join(image_file_name(case), image_file_name(variant) + ".png")
    return "images/" + rel.replace(os.sep, "/") if os.path.isfile(os.path.join(folder, rel)) else None


def image_strips(report, ctx, records, lead=None, text=None):
    """Each case's pictures side by side (reference first), where the run saved them with
    `fcv run --images` into the context's images folder. `lead(case)` may give (label, path)
    cells to put first (e.g. the same frame unblurred)."""
    folder = getattr(ctx, "images_dir", None)
    if not folder or not os.path.isdir(folder):
        return
    strips = []
    for case, rs in group_by(records, lambda r: r["case"]):
        cells = list(lead(case)) if lead else []
        for variant in ordered(r["variant"] for r in rs):
            path = saved_picture(ctx, case, variant)
            if path:
                cells.append((variant, path))
        if len(cells) > 1:
            strips.append((case, cells))
    if not strips:
        return
    report.heading(3, "Images")
    report.text(text or "Each case's pictures side by side, the reference first (peers included where they drew).")
    for case, cells in strips:
        report.text("**%s**\n\n| %s |\n|%s\n| %s |" % (
            case, " | ".join(v for v, _ in cells), "---|" * len(cells),
            " | ".join("![%s %s](%s)" % (case, v, path) for v, path in cells)))
