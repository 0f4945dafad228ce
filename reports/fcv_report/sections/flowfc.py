"""Flow focus+context, part 1 (TECHNIQUES.md §3): the issue's figures first (the redirection
table against the fastest peer per voxel at 512 along the longest side, the share of voxels in
the reference's cell, the table's memory against the peers' locators, the composite brush over
10^6 cells, the DOI lookup's bandwidth), then the generic section (table, speed against error,
thread counts, stability sweeps, growth with fitted exponents) and each case's pictures side by
side: for a resampled grid the middle z slice (cells, each attribute, the DOI), for the
scatterplot the linked view."""
from ..fmt import DASH, fmt_met, fmt_bytes, fmt_ms, fmt_ratio
from ..load import find_record, median_ms, partition, thread_split
from . import generic

# The fast variant the headline is stated for (accelerated/flowfc/span_table_variant.cpp).
FAST = "span-table"
PEERS = ("embree-bvh", "vtk-probe", "vtk-resample-to-image")
# This machine's memory bandwidth the issue states the lookup against (GB/s).
MACHINE_GB_PER_S = 60




def per_voxel_us(r):
    t, v = r and median_ms(r), r and (r.get("counters") or {}).get("voxels")
    return 1000.0 * t / v if t and v else None



def target_rows(records):
    rows = []
    fast = find_record(records, "flow-1m-512", FAST)
    peers = [p for p in (find_record(records, "flow-1m-512", v) for v in PEERS) if p]
    best = min(peers, key=per_voxel_us, default=None)
    f_us, p_us = per_voxel_us(fast), per_voxel_us(best)
    r = p_us / f_us if f_us and p_us else None
    rows.append(["%s against the fastest peer per voxel (10^6 cells, 512 x 256 x 256, all threads)" % FAST, "≥ 10×",
                 "%s µs (%s) / %s µs = %s" % ("%.3f" % p_us if p_us else DASH, best["variant"] if best else DASH,
                                              "%.3f" % f_us if f_us else DASH, fmt_ratio(r) if r else DASH), fmt_met(r and r >= 10)])
    if fast and fast.get("error"):
        e = fast["error"]
        same = 1 - (e.get("cell_mismatch_fraction") or 0) - (e.get("tie_mismatch_fraction") or 0)
        rows.append(["voxels in the reference's cell (the rest on faces)", "≥ 99.9%",
                     "%.4f%% (off faces %.2g, on faces %.2g)" % (100 * same, e.get("cell_mismatch_fraction") or 0,
                                                                 e.get("tie_mismatch_fraction") or 0), fmt_met(same >= 0.999)])
    if fast:
        c = fast.get("counters") or {}
        locators = []
        for case in ("flow-1m-512", "flow-1m-256"):
            for v in PEERS:
                p = find_record(records, case, v)
                if p and (p.get("counters") or {}).get("locator_bytes") and v not in [x[0] for x in locators]:
                    locators.append((v, p["counters"]["locator_bytes"]))
        rows.append(["memory: the table against the peers' locators", "stated",
                     "table %s; %s" % (fmt_bytes(c.get("table_bytes")) if c.get("table_bytes") else DASH,
                                       ", ".join("%s %s" % (v, fmt_bytes(b)) for v, b in locators) or DASH), DASH])
        gbs = c.get("doi_lookup_gb_per_s")
        rows.append(["DOI of the grid by lookup", "≈ memory bandwidth (%d GB/s)" % MACHINE_GB_PER_S,
                     "%.1f GB/s (%.0f%%)" % (gbs, 100 * gbs / MACHINE_GB_PER_S) if gbs else DASH, fmt_met(gbs and gbs >= 0.5 * MACHINE_GB_PER_S)])
    for threads in ("1t", "all"):
        b = find_record(records, "flow-1m-brush", "blocked-brush", threads)
        t = b and median_ms(b)
        rows.append(["composite brush (3 smooth brushes) over 10^6 cells, %s" % ("1 thread" if threads == "1t" else "all threads"),
                     "≤ 5 ms", "%s ms" % fmt_ms(t) if t else DASH, fmt_met(t and t <= 5)])
    return rows


def targets(report, technique, records):
    if not any(thread_split(r)[0] in ("flow-1m-512", "flow-1m-brush") for r in records):
        return
    report.heading(3, "The issue's figures")
    report.text("Medians of the timed frames from this run (the 512 case renders one frame per variant).")
    report.table(["Figure", "Target", "Measured", "Met"], target_rows(records), "%s: the issue's figures" % technique,
                 tex="targets-" + technique, text_columns=2)


def render(report, ctx, technique, records):
    plain, stability, growth = partition(records, ctx.doc)
    generic.heading(report, ctx, technique)
    targets(report, technique, plain)
    generic.summary(report, ctx, technique, plain)
    generic.image_strips(report, ctx, [r for r in plain if (r.get("params") or {}).get("mode") != "brush"],
                         text="Resampled grids: the middle z slice, left to right the cell IDs (a colour per cell), each "
                              "looked-up attribute and the DOI (each on its own range). Scatterplots: the linked view.")
    generic.thread_comparison(report, technique, plain)
    generic.stability_sweeps(report, ctx, technique, stability)
    generic.growth_sweeps(report, ctx, technique, growth)
