"""Process visualization (TECHNIQUES.md §6): the issue's figures first (the fast layout per
warm-started frame at 200 instruments, overlap and displacement against the reference's, the
Graphviz peers side by side, a whole frame), then the generic section and the frames and
layouts side by side (a layout as its boxes outlined)."""
from ..fmt import DASH, fmt_met, fmt_ms
from ..load import find_record, median_ms, partition, thread_split
from . import generic

FAST = "spring-hash"
LAYOUT_CASE = "layout-200"




def counter(r, name):
    return (r.get("counters") or {}).get(name) if r else None



def target_rows(records):
    rows = []
    for threads in ("1t", "all"):
        r = find_record(records, "layout-200-rotate", FAST, threads)
        frames = counter(r, "frames")
        t = median_ms(r) / frames if r and frames else None
        rows.append(["fast layout per warm-started frame, 200 instruments, %s" % ("1 thread" if threads == "1t" else "all threads"),
                     "≤ 2 ms", "%s ms" % fmt_ms(t) if t else DASH, fmt_met(t and t <= 2)])
    fast, ref = find_record(records, LAYOUT_CASE, FAST), find_record(records, LAYOUT_CASE, "reference")
    if fast:
        feasible = counter(fast, "feasible")
        overlap = counter(fast, "overlap_area")
        rows.append(["overlap where the total area fits (200 instruments)", "0 px²",
                     "%.0f px² (%s)" % (overlap, "fits" if feasible else "does not fit") if overlap is not None else DASH,
                     fmt_met(None if overlap is None else (overlap == 0 or not feasible))])
    if fast and ref:
        a, b = counter(fast, "mean_displacement"), counter(ref, "mean_displacement")
        r = a / b if a is not None and b else None
        rows.append(["mean displacement from the anchors against the reference's", "within 10%",
                     "%.1f / %.1f px = %.3f" % (a, b, r) if r else DASH, fmt_met(r and abs(r - 1) <= 0.1)])
    for threads in ("1t", "all"):
        r = find_record(records, "frame-200", FAST, threads)
        t = r and median_ms(r)
        rows.append(["a whole frame (LOD, layout, drawing), 200 instruments, %s" % ("1 thread" if threads == "1t" else "all threads"),
                     "≤ 16 ms", "%s ms" % fmt_ms(t) if t else DASH, fmt_met(t and t <= 16)])
    return rows


def peers_table(report, technique, records):
    rows = []
    for r in records:
        if thread_split(r)[0] != LAYOUT_CASE or r.get("failed"):
            continue
        c = r.get("counters") or {}
        rows.append([r["variant"], fmt_ms(median_ms(r)), "%.0f" % c.get("overlap_area", float("nan")),
                     "%.1f" % c.get("mean_displacement", float("nan")), "%.1f" % c.get("max_displacement", float("nan")),
                     "%.2f" % (r.get("error") or {}).get("mean_displacement") if (r.get("error") or {}).get("mean_displacement") is not None else DASH])
    if rows:
        report.heading(3, "Solvers and Graphviz side by side (%s)" % LAYOUT_CASE)
        report.text("Overlap (px²) and displacement of the box centres from their anchors (px), and the mean distance "
                    "of each box from the reference's box (px).")
        report.table(["Variant", "Time (ms)", "Overlap", "Mean displacement", "Max displacement", "From the reference's boxes"],
                     rows, "%s: layouts side by side" % technique, tex="peers-" + technique, text_columns=1)


def render(report, ctx, technique, records):
    plain, stability, growth = partition(records, ctx.doc)
    generic.heading(report, ctx, technique)
    if any(thread_split(r)[0] in (LAYOUT_CASE, "frame-200") for r in plain):
        report.heading(3, "The issue's figures")
        report.text("Medians of the timed frames from this run.")
        report.table(["Figure", "Target", "Measured", "Met"], target_rows(plain), "%s: the issue's figures" % technique,
                     tex="targets-" + technique, text_columns=2)
    peers_table(report, technique, plain)
    generic.summary(report, ctx, technique, plain)
    generic.image_strips(report, ctx, plain, text="Frames (instruments over the projected plant), and layouts as their boxes.")
    generic.thread_comparison(report, technique, plain)
    generic.stability_sweeps(report, ctx, technique, stability)
    generic.growth_sweeps(report, ctx, technique, growth)
