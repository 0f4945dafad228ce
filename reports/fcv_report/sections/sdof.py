"""Semantic depth of field (TECHNIQUES.md §5): the issue's figures first (the fast path's time at
b = 64 against b = 4, one full-image blur against OpenCV's boxFilter and OIIO's 2D convolution,
a 20-object frame), then the generic section (table, speed against error, thread counts, the
quarter method's and the 8-bit accumulation's error against b with the first point over budget
marked, growth with fitted exponents), and each scene's sharp, reference and fast pictures side
by side (the sharp one from the case "<case>-sharp", the same frame with every blur 0)."""
from ..fmt import DASH, fmt_ms, fmt_ratio
from ..load import find_record, median_ms, partition, thread_split
from . import generic

# The fast path the figures are stated for (accelerated/sdof/running_sums_variant.cpp).
FAST = "running-sums"
SHARP_SUFFIX = "-sharp"




def ratio(a, b):
    ta, tb = a and median_ms(a), b and median_ms(b)
    return ta / tb if ta and tb else None


def target_rows(records):
    rows = []
    for threads in ("1t", "all"):
        label = "1 thread" if threads == "1t" else "all threads"
        b4 = find_record(records, "blur-1024-b4", FAST, threads)
        b64 = find_record(records, "blur-1024-b64", FAST, threads)
        r = ratio(b64, b4)
        rows.append(["%s: time(b = 64) / time(b = 4), 1024² RGBA" % FAST, label, "≤ 1.2",
                     "%s / %s ms = %s" % (fmt_ms(median_ms(b64)) if b64 else DASH, fmt_ms(median_ms(b4)) if b4 else DASH,
                                          "%.2f" % r if r else DASH),
                     DASH if r is None else ("yes" if r <= 1.2 else "**no**")])
        for b in ("5", "63"):
            ours = find_record(records, "peers-1024-b" + b, FAST, threads)
            cv = find_record(records, "peers-1024-b" + b, "opencv-box", threads)
            r = ratio(ours, cv)
            rows.append(["one blur (b = %s) against OpenCV boxFilter" % b, label, "≤ 1.2× its time",
                         "%s / %s ms = %s" % (fmt_ms(median_ms(ours)) if ours else DASH, fmt_ms(median_ms(cv)) if cv else DASH,
                                              "%.2f" % r if r else DASH),
                         DASH if r is None else ("yes" if r <= 1.2 else "**no**")])
        ours = find_record(records, "peers-512-b31", FAST, threads)
        oiio = find_record(records, "peers-512-b31", "oiio-box-2d", threads)
        r = ratio(oiio, ours)
        rows.append(["one blur (b = 31, 512²) against OIIO's 2D convolve", label, "≥ 50× faster",
                     "%s / %s ms = %s" % (fmt_ms(median_ms(oiio)) if oiio else DASH, fmt_ms(median_ms(ours)) if ours else DASH,
                                          fmt_ratio(r) if r else DASH),
                     DASH if r is None else ("yes" if r >= 50 else "**no**")])
    frame = find_record(records, "frame-20-objects", FAST, None)
    t = frame and median_ms(frame)
    rows.append(["a whole frame: 20 objects, 8 distinct b, 1024²", "the run's", "≤ 20 ms",
                 "%s ms" % fmt_ms(t) if t else DASH, DASH if t is None else ("yes" if t <= 20 else "**no**")])
    return rows


def targets(report, technique, records):
    if not any(thread_split(r)[0] in ("blur-1024-b4", "frame-20-objects") for r in records):
        return
    report.heading(3, "The issue's figures")
    report.text("Medians of the timed frames, from this run (compare them within one run only).")
    report.table(["Figure", "Threads", "Target", "Measured", "Met"], target_rows(records),
                 "%s: the issue's figures" % technique, tex="targets-" + technique, text_columns=2)


def render(report, ctx, technique, records):
    plain, stability, growth = partition(records, ctx.doc)
    generic.heading(report, ctx, technique)
    targets(report, technique, plain)
    generic.summary(report, ctx, technique, plain)

    def sharp_first(case):
        path = generic.saved_picture(ctx, case + SHARP_SUFFIX, "reference")
        return [("sharp", path)] if path else []

    generic.image_strips(report, ctx, [r for r in plain if not r["case"].endswith(SHARP_SUFFIX)], lead=sharp_first,
                         text="Each scene unblurred (sharp), then the reference and the fast variants and peers "
                              "(composited over black in the error metrics; PNG shows the premultiplied frame).")
    generic.thread_comparison(report, technique, plain)
    generic.stability_sweeps(report, ctx, technique, stability)
    generic.growth_sweeps(report, ctx, technique, growth)
