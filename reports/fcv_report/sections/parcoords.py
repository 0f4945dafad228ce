"""Parallel coordinates (TECHNIQUES.md §4): the generic section (table, speed against error, thread
counts, stability, growth), then the rendered images of each case side by side (reference, fast
variants, peers; where the run saved them with `fcv run --images`), and the brush table: for
each brush case, the rows selected (DOI = 1), the rows touched (DOI > 0) and the DOI histogram
that the reference records (reference/parcoords/parcoords_reference.cpp)."""
from ..fmt import DASH, file_stem, fmt_count, fmt_ms
from ..load import dataset, median_ms, partition
from . import generic

# The block characters of the histogram cells, lowest to highest.
BARS = "▁▂▃▄▅▆▇█"


def mode(r):
    return (r.get("params") or {}).get("mode", "render")


def histogram_cell(counts):
    """Counts as a row of bars scaled to the largest (log scale: one selected row among 10^6
    still shows), with the counts of the first and last bin."""
    if not counts:
        return DASH
    import math
    top = math.log1p(max(counts)) or 1.0
    bars = "".join(BARS[min(len(BARS) - 1, int(round(math.log1p(c) / top * (len(BARS) - 1))))] for c in counts)
    return "%s (%s at DOI 0, %s at DOI 1)" % (bars, fmt_count(counts[0]), fmt_count(counts[-1]))


def brush_table(report, technique, records):
    refs = [r for r in records if mode(r) == "brush" and not r.get("failed") and (r.get("counters") or {}).get("rows")]
    refs = [r for r in refs if "rows_selected" in r["counters"]]
    if not refs:
        return
    rows = []
    for r in refs:
        c = r["counters"]
        n = c["rows"]
        rows.append([r["case"], dataset(r), fmt_count(n), fmt_count(c.get("brush_nodes")),
                     "%s (%.2f%%)" % (fmt_count(c["rows_selected"]), 100.0 * c["rows_selected"] / n),
                     "%s (%.2f%%)" % (fmt_count(c["rows_touched"]), 100.0 * c["rows_touched"] / n),
                     histogram_cell((r.get("details") or {}).get("doi_histogram")), fmt_ms(median_ms(r))])
    report.heading(3, "Brushes")
    report.text("Per brush case, from the reference's DOI column: the rows fully selected (DOI = 1), the rows "
                "touched (DOI > 0) and the DOI histogram in ten equal bins over [0, 1] (bar heights on a log scale).")
    report.table(["Case", "Data set", "Rows", "Brush nodes", "Selected", "Touched", "DOI histogram",
                  "Reference time (ms)"], rows, "%s: brushes" % technique, tex="brushes-" + file_stem(technique))


def render(report, ctx, technique, records):
    plain, stability, growth = partition(records, ctx.doc)
    generic.heading(report, ctx, technique)
    generic.summary(report, ctx, technique, plain)
    brush_table(report, technique, plain)
    generic.image_strips(report, ctx, [r for r in plain if mode(r) != "brush"])
    generic.thread_comparison(report, technique, plain)
    generic.stability_sweeps(report, ctx, technique, stability)
    generic.growth_sweeps(report, ctx, technique, growth)
