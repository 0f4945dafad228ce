#!/usr/bin/python3
"""fcv report generator: paper-style tables and charts of an `fcv run` result file.

    /usr/bin/python3 reports/fcv_report.py RESULTS.json --out DIR [--bench GBENCH.json ...]

Writes
  DIR/index.md                      tables per technique (data set, size, variant, time per
                                    frame, error, model size, voxels rendered), stability
                                    sweeps, failures, Google Benchmark tables
  DIR/charts/speed-error-<technique>-<dataset>.png|svg
                                    time per frame (log) against error, Pareto front marked,
                                    one marker per variant, peers hollow
  DIR/charts/stability-<sweep>.png|svg
                                    error and time against the swept parameter, the point
                                    where the error leaves the budget marked
  DIR/charts/rbf-encoding-trajectories.png|svg
                                    RBF encoders' error against RBF count round by round
                                    (cases with "mode": "encode"), the paper's counts marked;
                                    encoding sweeps draw RBFs/error/time against the value
  DIR/tables/<technique>.tex, rbf-reconstruction.tex, rbf-encoding.tex, stability.tex,
  benchmarks.tex                    the same tables for LaTeX (booktabs)

`fcv report` runs this script; see reports/README.md. Exit status: 0 done, 2 bad input,
3 matplotlib missing.
"""
import argparse
import json
import math
import os
import re
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("fcv_report.py: matplotlib is missing: apt-get install python3-matplotlib "
                     "(and run /usr/bin/python3)\n")
    sys.exit(3)

PSNR_IDENTICAL = 999.0  # result files write +inf PSNR (identical images) as 999


# ---------------------------------------------------------------- reading

def fail(msg):
    sys.stderr.write("fcv_report.py: " + msg + "\n")
    sys.exit(2)


def load_json(path, what):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        fail("%s: cannot read %s: %s" % (path, what, e.strerror))
    except json.JSONDecodeError as e:
        fail("%s:%d:%d: not JSON: %s" % (path, e.lineno, e.colno, e.msg))


def load_results(path):
    doc = load_json(path, "result file")
    if not isinstance(doc, dict) or not isinstance(doc.get("records"), list):
        fail("%s: records: expected an array of result records" % path)
    for i, r in enumerate(doc["records"]):
        for key in ("case", "technique", "variant"):
            if not isinstance(r.get(key), str):
                fail("%s: records[%d].%s: expected a string" % (path, i, key))
    return doc


# ---------------------------------------------------------------- formatting

def fmt_ms(x):
    return "%.3g" % x if x is not None else "–"


def fmt_size(size):
    if not isinstance(size, dict):
        return "–"
    if "dims" in size:
        return "×".join(str(d) for d in size["dims"])
    if "points" in size:
        return "%d points, %d cells" % (size["points"], size.get("cells", 0))
    if "rows" in size:
        return "%d rows × %d columns" % (size["rows"], size.get("columns", 0))
    return "–"


def fmt_bytes(b):
    if b is None:
        return "–"
    units = ["B", "KiB", "MiB", "GiB", "TiB"]
    u = 0
    b = float(b)
    while b >= 1024 and u < len(units) - 1:
        b /= 1024
        u += 1
    return "%.0f %s" % (b, units[u]) if u == 0 else "%.1f %s" % (b, units[u])


def fmt_count(n):
    return "{:,}".format(int(round(n))) if n is not None else "–"


def error_kind(records):
    """'image' when the records carry PSNR, 'field' when rms_rel, None when no error at all."""
    for r in records:
        e = r.get("error")
        if isinstance(e, dict):
            if "psnr_db" in e:
                return "image"
            if "rms_rel" in e:
                return "field"
    return None


def fmt_error(r, kind):
    e = r.get("error")
    if r.get("failed"):
        return "failed"
    if e is None:
        return "(reference)"
    if kind == "image":
        p = e.get("psnr_db")
        psnr = "exact" if p is not None and p >= PSNR_IDENTICAL else "%.1f dB" % p
        return "%s, SSIM %.3f" % (psnr, e.get("ssim", float("nan")))
    return "%.3g rms, %.3g max" % (e.get("rms_rel", float("nan")), e.get("max_rel", float("nan")))


def median_ms(r):
    t = r.get("time_ms")
    return t.get("median") if isinstance(t, dict) else None


def voxels_rendered(r):
    """The voxels_processed counter; ray casters that count samples instead say so."""
    c = r.get("counters") or {}
    if "voxels_processed" in c:
        return fmt_count(c["voxels_processed"])
    if "samples" in c:
        return fmt_count(c["samples"]) + " samples"
    return "–"


def variant_label(r):
    return r["variant"] + (" (peer)" if r.get("peer") else "")


def file_stem(s):
    if "/" in s:
        s = os.path.splitext(os.path.basename(s))[0]
    return re.sub(r"[^A-Za-z0-9_.@-]", "_", s)


def tex_escape(s):
    s = str(s)
    for a, b in (("\\", r"\textbackslash{}"), ("&", r"\&"), ("%", r"\%"), ("$", r"\$"), ("#", r"\#"),
                 ("_", r"\_"), ("{", r"\{"), ("}", r"\}"), ("~", r"\textasciitilde{}"), ("^", r"\textasciicircum{}")):
        s = s.replace(a, b)
    return s.replace("×", r"$\times$").replace("–", "--")


def markdown_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out) + "\n"


def latex_table(header, rows, caption):
    cols = "l" * 3 + "r" * (len(header) - 3)
    out = [r"\begin{table}[t]", r"\centering", r"\begin{tabular}{%s}" % cols, r"\toprule",
           " & ".join(tex_escape(h) for h in header) + r" \\", r"\midrule"]
    out += [" & ".join(tex_escape(c) for c in row) + r" \\" for row in rows]
    out += [r"\bottomrule", r"\end{tabular}", r"\caption{%s}" % tex_escape(caption), r"\end{table}"]
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- technique tables

TECHNIQUE_HEADER = ["Data set", "Size", "Case", "Variant", "Time per frame (ms)", "Speed-up",
                    "Error", "Model size", "Voxels rendered", "Within budget"]


def technique_rows(records, kind):
    refs = {r["case"]: median_ms(r) for r in records if r.get("error") is None and not r.get("failed")}
    case_order = {}
    for r in records:
        case_order.setdefault(r["case"], len(case_order))
    rows = []
    for r in sorted(records, key=lambda r: case_order[r["case"]]):
        t = median_ms(r)
        ref = refs.get(r["case"])
        speedup = "%.2f×" % (ref / t) if t and ref and r.get("error") is not None else "–"
        rows.append([r.get("dataset", "–"), fmt_size(r.get("dataset_size")), r["case"], variant_label(r), fmt_ms(t),
                     speedup, fmt_error(r, kind), fmt_bytes(r.get("model_bytes")), voxels_rendered(r),
                     "yes" if r.get("within_budget") else "**no**"])
    return rows


# ---------------------------------------------------------------- charts

VARIANT_MARKERS = ["o", "s", "^", "D", "v", "P", "X", "<", ">", "*", "h"]


def save_chart(fig, charts_dir, stem):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(charts_dir, stem + "." + ext), dpi=120, bbox_inches="tight",
                    metadata={"Date": None} if ext == "svg" else None)
    plt.close(fig)


def error_value(r, kind):
    e = r.get("error") or {}
    if kind == "image":
        p = e.get("psnr_db")
        return None if p is None else min(p, 100.0)
    return e.get("rms_rel")


def pareto_front(points, kind):
    """Points (time, error) not beaten by a faster point with at most their error."""
    better = (lambda a, b: a >= b) if kind == "image" else (lambda a, b: a <= b)
    front = []
    for t, e, *_ in sorted(points, key=lambda p: (p[0], -p[1] if kind == "image" else p[1])):
        if not front or (better(e, front[-1][1]) and e != front[-1][1]):
            front.append((t, e))
    return front


def speed_error_chart(technique, dataset, records, kind, charts_dir, variant_style):
    stem = "speed-error-%s-%s" % (file_stem(technique), file_stem(dataset))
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
        e = error_value(r, kind)
        if e is None:
            continue
        points.append((t, e, r))
    for t, e, r in points:
        marker, colour = variant_style(r["variant"])
        peer = bool(r.get("peer"))
        ax.scatter([t], [e], marker=marker, s=64 if peer else 48, zorder=3,
                   facecolors="none" if peer else colour, edgecolors=colour, linewidths=1.6,
                   label=variant_label(r))
    cases = []  # a front per case: variants of different scenes do not compete
    for _, _, r in points:
        if r["case"] not in cases:
            cases.append(r["case"])
    for case in cases:
        front = pareto_front([(t, e) for t, e, r in points if r["case"] == case], kind)
        if len(front) > 1:
            ax.plot([p[0] for p in front], [p[1] for p in front], color="tab:red", linewidth=1, linestyle="--",
                    zorder=2, label="Pareto front (per case)")
        elif front:
            ax.scatter([front[0][0]], [front[0][1]], s=180, facecolors="none", edgecolors="tab:red", zorder=2,
                       label="Pareto front (per case)")
    budgets = {json.dumps(r.get("budget"), sort_keys=True): r.get("budget") for r in records}
    for b in budgets.values():
        limit = (b or {}).get("psnr_db_min" if kind == "image" else "rms_rel_max")
        if limit is not None:
            ax.axhline(limit, color="tab:orange", linewidth=1, linestyle="-.", label="error budget")
    ax.set_xscale("log")
    if kind == "field":
        ax.set_yscale("log")
    ax.set_xlabel("time per frame (ms, log scale)")
    ax.set_ylabel("PSNR against the reference (dB)" if kind == "image" else "relative RMS error (log scale)")
    ax.set_title("%s on %s: speed against error" % (technique, dataset))
    ax.grid(True, which="both", alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    if unique:
        ax.legend(unique.values(), unique.keys(), fontsize=8, loc="best")
    save_chart(fig, charts_dir, stem)
    return stem


def mark_azimuth_regimes(ax_e, ax_t, records, kind):
    """Azimuth sweeps (shear-warp): the principal-axis switches at 45° (+ k·90°) and the worst view."""
    xs = [r["sweep"]["value"] for r in records]
    lo, hi = min(xs), max(xs)
    k = math.ceil((lo - 45) / 90.0)
    while 45 + 90 * k <= hi:
        x = 45 + 90 * k
        for ax in (ax_e, ax_t):
            ax.axvline(x, color="0.4", linestyle=":", linewidth=1.2)
        ax_e.annotate("principal axis switches", (x, 0.05), xycoords=("data", "axes fraction"), fontsize=7,
                      color="0.3", rotation=90, ha="right", va="bottom")
        k += 1
    scored = [r for r in records if r.get("error") is not None and not r.get("failed") and error_value(r, kind) is not None]
    if scored:
        worst = (min if kind == "image" else max)(scored, key=lambda r: error_value(r, kind))
        ax_e.scatter([worst["sweep"]["value"]], [error_value(worst, kind)], s=140, facecolors="none",
                     edgecolors="tab:red", zorder=4, label="worst view: %g° (%s)" % (worst["sweep"]["value"], worst["variant"]))


def stability_chart(group, records, charts_dir, variant_style):
    """Error and time against the swept value; returns (stem, field, breakdowns)."""
    field = records[0]["sweep"]["field"]
    kind = error_kind(records) or "image"
    by_variant = {}
    for r in records:
        by_variant.setdefault(r["variant"], []).append(r)
    fig, (ax_e, ax_t) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    breakdowns = []
    for variant, rs in by_variant.items():
        rs.sort(key=lambda r: r["sweep"]["value"])
        marker, colour = variant_style(variant)
        ok = [r for r in rs if not r.get("failed")]
        xs = [r["sweep"]["value"] for r in ok]
        ax_t.plot(xs, [median_ms(r) for r in ok], marker=marker, color=colour, markersize=3, linewidth=1,
                  label=variant_label(rs[0]))
        with_error = [r for r in ok if r.get("error") is not None]
        if with_error:
            ax_e.plot([r["sweep"]["value"] for r in with_error], [error_value(r, kind) for r in with_error],
                      marker=marker, color=colour, markersize=3, linewidth=1, label=variant_label(rs[0]))
        broken = next((r for r in rs if not r.get("within_budget")), None)  # the reference is always within
        if broken is not None:
            x = broken["sweep"]["value"]
            for ax in (ax_e, ax_t):
                ax.axvline(x, color=colour, linestyle="--", linewidth=1)
            ax_e.annotate("%s breaks down" % variant, (x, 0.95), xycoords=("data", "axes fraction"), fontsize=7,
                          color=colour, rotation=90, ha="right", va="top")
            why = ("failed: " + broken.get("message", "?") if broken.get("failed")
                   else "; ".join(broken.get("budget_violations", [])) or "over budget: " + fmt_error(broken, kind))
            breakdowns.append((variant, x, why))
    budget = records[0].get("budget") or {}
    limit = budget.get("psnr_db_min" if kind == "image" else "rms_rel_max")
    if limit is not None:
        ax_e.axhline(limit, color="tab:orange", linewidth=1, linestyle="-.", label="error budget")
    if kind == "field":
        ax_e.set_yscale("log")
    ax_t.set_yscale("log")
    ax_e.set_ylabel("PSNR (dB)" if kind == "image" else "relative RMS error")
    ax_t.set_ylabel("time per frame (ms, log)")
    if field.endswith("azimuth"):
        mark_azimuth_regimes(ax_e, ax_t, records, kind)
    ax_t.set_xlabel(field)
    ax_e.set_title("stability sweep %s" % group)
    for ax in (ax_e, ax_t):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    stem = "stability-" + file_stem(group)
    save_chart(fig, charts_dir, stem)
    return stem, field, breakdowns


# ---------------------------------------------------------------- RBF encoding and reconstruction

# RBF paper (VisSym 2004) §7: RBF counts at a mean error "just under 2%" of the value range.
PAPER_RBFS = {"neghip": 812, "bluntfin": 695}
# ... and frame rates on its 2003 GPU (400² viewport): neghip 32 slices, blunt fin 64 slices.
PAPER_FPS = {"neghip": 2.6, "bluntfin": 3.7}


def is_encoding(r):
    return (r.get("params") or {}).get("mode") == "encode"


def encoder_settings(r):
    p = r.get("params") or {}
    return "%s ≤ %g" % (p.get("criterion", "rms"), p.get("tolerance", float("nan")))


ENCODING_HEADER = ["Data set", "Case", "Input points", "Criterion", "RBFs", "Paper's RBFs", "Mean error",
                   "RMS error", "Max error", "Encoding time (s)", "Model bytes", "Input bytes", "Model / input"]


def encoding_rows(records):
    rows = []
    for r in records:
        if r.get("error") is None and not r.get("failed"):
            continue  # the input itself (the reference of encoding cases)
        c = r.get("counters") or {}
        e = r.get("error") or {}
        pct = lambda k: "%.2f%%" % (100 * e[k]) if k in e else "–"
        t = median_ms(r)
        inb = c.get("input_bytes")
        mb = r.get("model_bytes")
        paper = PAPER_RBFS.get(r.get("dataset"))
        rows.append([r.get("dataset", "–"), r["case"], fmt_count(c.get("input_points")), encoder_settings(r),
                     "failed" if r.get("failed") else fmt_count(c.get("rbfs")), fmt_count(paper) if paper else "–",
                     pct("mean_rel"), pct("rms_rel"), pct("max_rel"), "%.1f" % (t / 1000) if t else "–",
                     fmt_bytes(mb), fmt_bytes(inb), "%.1f%%" % (100.0 * mb / inb) if mb and inb else "–"])
    return rows


def trajectory_chart(records, charts_dir):
    """The encoders' error-vs-RBF-count trajectories (one line per case), the paper's counts marked."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    drawn = 0
    for i, r in enumerate(records):
        traj = ((r.get("details") or {}).get("trajectory")) or []
        traj = [t for t in traj if t.get("rbfs", 0) > 0]
        if not traj:
            continue
        colour = colours[i % len(colours)]
        xs = [t["rbfs"] for t in traj]
        ax.plot(xs, [t.get("mean_rel") for t in traj], color=colour, marker="o", markersize=3, linewidth=1.2,
                label="%s: mean" % r["case"])
        ax.plot(xs, [t.get("rms_rel") for t in traj], color=colour, linestyle="--", linewidth=1,
                label="%s: RMS" % r["case"])
        paper = PAPER_RBFS.get(r.get("dataset"))
        if paper:
            ax.scatter([paper], [0.0195], marker="*", s=120, color=colour, zorder=4,
                       label="paper: %s, %d RBFs at ~2%% mean" % (r.get("dataset"), paper))
        drawn += 1
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("RBFs (log scale)")
    ax.set_ylabel("error relative to the value range (log scale)")
    ax.set_title("RBF encoding: error against model size, round by round")
    ax.grid(True, which="both", alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys(), fontsize=7, loc="best")
    save_chart(fig, charts_dir, "rbf-encoding-trajectories")
    return "rbf-encoding-trajectories"


def encoding_sweep_chart(group, records, charts_dir):
    """RBFs, reached error and encoding time against the swept encoder parameter (e.g. the tolerance)."""
    rs = sorted([r for r in records if r.get("error") is not None and not r.get("failed")],
                key=lambda r: r["sweep"]["value"])
    if not rs:
        return None
    field = rs[0]["sweep"]["field"]
    xs = [r["sweep"]["value"] for r in rs]
    fig, (ax_n, ax_t) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
    ax_n.plot(xs, [(r.get("counters") or {}).get("rbfs") for r in rs], marker="o", color="tab:blue", label="RBFs")
    ax_e = ax_n.twinx()
    ax_e.plot(xs, [r["error"].get("rms_rel") for r in rs], marker="s", color="tab:red", linewidth=1,
              linestyle="--", label="RMS error reached")
    ax_e.plot(xs, [r["error"].get("mean_rel") for r in rs], marker="^", color="tab:orange", linewidth=1,
              linestyle=":", label="mean error reached")
    ax_t.plot(xs, [median_ms(r) / 1000 for r in rs], marker="o", color="tab:green", label="encoding time")
    for ax in (ax_n, ax_e, ax_t):
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax_n.set_ylabel("RBFs (log)")
    ax_e.set_ylabel("relative error (log)")
    ax_t.set_ylabel("encoding time (s, log)")
    ax_t.set_xlabel(field + " (log)")
    ax_n.set_title("encoding sweep %s" % group)
    h1, l1 = ax_n.get_legend_handles_labels()
    h2, l2 = ax_e.get_legend_handles_labels()
    ax_n.legend(h1 + h2, l1 + l2, fontsize=8, loc="best")
    for ax in (ax_n, ax_t):
        ax.grid(True, which="both", alpha=0.3)
    stem = "stability-" + file_stem(group)
    save_chart(fig, charts_dir, stem)
    return stem


def octree_front_chart(dataset, records, charts_dir):
    """Time against max error over every swept octree setting (ε, n per cell, h, ...) of one data set,
    each sweep a series, the Pareto front over all of them dashed: the speed-versus-error front."""
    pts = [(median_ms(r), (r.get("error") or {}).get("max_rel"), r) for r in records
           if not r.get("failed") and r.get("error") is not None and median_ms(r)]
    pts = [p for p in pts if p[1] is not None and p[1] > 0]
    if len(pts) < 2:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    groups = []
    for _, _, r in pts:
        key = (r["sweep"]["group"], r["variant"])
        if key not in groups:
            groups.append(key)
    for k, (group, variant) in enumerate(groups):
        mine = sorted([p for p in pts if (p[2]["sweep"]["group"], p[2]["variant"]) == (group, variant)],
                      key=lambda p: p[2]["sweep"]["value"])
        ax.plot([p[0] for p in mine], [p[1] for p in mine], marker=VARIANT_MARKERS[k % len(VARIANT_MARKERS)],
                markersize=4, linewidth=0.8, label="%s (%s, %s)" % (group, variant, mine[0][2]["sweep"]["field"]))
    front = pareto_front([(t, e) for t, e, _ in pts], "field")
    ax.plot([p[0] for p in front], [p[1] for p in front], color="tab:red", linestyle="--", linewidth=1.2,
            label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time per frame (ms, log)")
    ax.set_ylabel("max error against the full sum (relative, log)")
    ax.set_title("RBF octree on %s: speed against error over its settings" % dataset)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, loc="best")
    stem = "octree-front-" + file_stem(dataset)
    save_chart(fig, charts_dir, stem)
    return stem


RBF_RENDER_HEADER = ["Data set", "Case", "Variant", "RBFs", "Cells", "Max per cell", "Slices", "Viewport",
                     "Frames/s", "Gaussians evaluated", "Fewer than full sum", "Gaussians/s", "Max error"]


def rbf_render_rows(records):
    """The RBF paper's results table (§7): octree size, evaluation counts and frame rates per case."""
    refs = {r["case"]: r for r in records if r.get("error") is None and not r.get("failed")}
    rows = []
    for r in records:
        if r.get("failed"):
            continue
        c = r.get("counters") or {}
        ref = refs.get(r["case"]) or {}
        rc = ref.get("counters") or {}
        p = r.get("params") or {}
        t = median_ms(r)
        g = c.get("gaussians_evaluated")
        full = rc.get("gaussians_evaluated")
        mode = p.get("mode", "slices")
        image = p.get("image") or []
        e = r.get("error")
        rows.append([r.get("dataset", "–"), r["case"], variant_label(r), fmt_count(rc.get("rbfs")),
                     fmt_count(c.get("cells")), fmt_count(c.get("max_rbfs_per_cell")),
                     str(p.get("slices", 32)) if mode == "slices" else mode,
                     "%d×%d" % tuple(image[:2]) if len(image) >= 2 else "–",
                     "%.1f" % (1000.0 / t) if t else "–", fmt_count(g),
                     "%.1f×" % (full / g) if g and full and e is not None else "–",
                     "%.3g G" % (g / t / 1e6) if g and t else "–",
                     "(reference)" if e is None else "%.2g" % e.get("max_rel", float("nan"))])
    return rows


# ---------------------------------------------------------------- Google Benchmark

def benchmark_rows(doc):
    rows = []
    for b in doc.get("benchmarks", []):
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        items = b.get("items_per_second")
        rows.append([b.get("name", "?"), "%.4g %s" % (b.get("real_time", float("nan")), b.get("time_unit", "ns")),
                     "%.4g %s" % (b.get("cpu_time", float("nan")), b.get("time_unit", "ns")),
                     fmt_count(b.get("iterations")), "%.4g" % items if items is not None else "–"])
    return rows


# ---------------------------------------------------------------- the report

def variant_styles():
    assigned = {}
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    def style(variant):
        if variant not in assigned:
            i = len(assigned)
            assigned[variant] = (VARIANT_MARKERS[i % len(VARIANT_MARKERS)], colours[i % len(colours)])
        return assigned[variant]
    return style


def main():
    ap = argparse.ArgumentParser(description="paper-style tables and charts of an fcv result file")
    ap.add_argument("results")
    ap.add_argument("--out", required=True)
    ap.add_argument("--bench", action="append", default=[], help="Google Benchmark JSON to include")
    args = ap.parse_args()

    doc = load_results(args.results)
    charts_dir = os.path.join(args.out, "charts")
    tables_dir = os.path.join(args.out, "tables")
    os.makedirs(charts_dir, exist_ok=True)
    os.makedirs(tables_dir, exist_ok=True)
    style = variant_styles()
    records = doc["records"]
    encoding = [r for r in records if is_encoding(r) and "sweep" not in r]
    encoding_swept = [r for r in records if is_encoding(r) and "sweep" in r]
    plain = [r for r in records if "sweep" not in r and not is_encoding(r)]
    swept = [r for r in records if "sweep" in r and not is_encoding(r)]

    machine = doc.get("machine", {})
    md = ["# fcv results: suite `%s`\n" % doc.get("suite", "?"),
          "Machine: %s, %s threads; %s; %s; fcv %s%s. Started %s.\n" % (
              machine.get("cpu", "?"), machine.get("threads", "?"), machine.get("os", "?"),
              machine.get("compiler", "?"), doc.get("fcv_version", "?"),
              (", commit `%s`" % machine["git_commit"]) if machine.get("git_commit") else "", doc.get("started", "?")),
          "Time per frame is the median of the timed runs after one warm-up frame. Errors are against "
          "the case's reference (PSNR and SSIM of images composited over black; relative RMS and max "
          "error of fields). Peers (other libraries) are marked *(peer)* and drawn hollow in the charts.\n"]

    techniques = []
    for r in plain:
        if r["technique"] not in techniques:
            techniques.append(r["technique"])
    for technique in techniques:
        rs = [r for r in plain if r["technique"] == technique]
        kind = error_kind(rs) or "image"
        rows = technique_rows(rs, kind)
        md.append("## %s\n" % technique)
        md.append(markdown_table(TECHNIQUE_HEADER, rows))
        with open(os.path.join(tables_dir, file_stem(technique) + ".tex"), "w", encoding="utf-8") as f:
            f.write(latex_table(TECHNIQUE_HEADER, [[c.replace("**", "") for c in row] for row in rows],
                                "%s: time per frame and error against the reference" % technique))
        datasets = []
        for r in rs:
            if r.get("dataset", "?") not in datasets:
                datasets.append(r.get("dataset", "?"))
        for dataset in datasets:
            stem = speed_error_chart(technique, dataset, [r for r in rs if r.get("dataset", "?") == dataset], kind,
                                     charts_dir, style)
            md.append("![%s on %s: speed against error](charts/%s.png)\n" % (technique, dataset, stem))
            md.append("[SVG](charts/%s.svg)\n" % stem)
        if technique == "rbf":
            rows = rbf_render_rows(rs)
            md.append("### RBF reconstruction in the style of the RBF paper's results table\n")
            md.append("Frames/s = 1000 / time per frame; Gaussians/s counts every RBF term evaluated (octree cells' "
                      "lists, or all RBFs for the full sum); max error relative to the reference field's range. "
                      "The paper reached %s frames/s on its 2003 GPU.\n" % ", ".join(
                          "%s %g" % kv for kv in sorted(PAPER_FPS.items())))
            md.append(markdown_table(RBF_RENDER_HEADER, rows))
            with open(os.path.join(tables_dir, "rbf-reconstruction.tex"), "w", encoding="utf-8") as f:
                f.write(latex_table(RBF_RENDER_HEADER, rows, "RBF reconstruction: octree and frame rates"))

    if encoding or encoding_swept:
        md.append("## RBF encoding\n")
        md.append("Time is the whole encoding (one run); errors are the model's full sum at every input point "
                  "against the input, relative to its value range. The paper's counts are at a mean error "
                  "\"just under 2%\" (§7).\n")
        if encoding:
            rows = encoding_rows(encoding)
            md.append(markdown_table(ENCODING_HEADER, rows))
            with open(os.path.join(tables_dir, "rbf-encoding.tex"), "w", encoding="utf-8") as f:
                f.write(latex_table(ENCODING_HEADER, rows, "RBF encoding: model size, error and time"))
            stem = trajectory_chart([r for r in encoding if r.get("error") is not None], charts_dir)
            if stem:
                md.append("![RBF encoding trajectories](charts/%s.png)\n" % stem)
                md.append("[SVG](charts/%s.svg)\n" % stem)
        groups = []
        for r in encoding_swept:
            if r["sweep"]["group"] not in groups:
                groups.append(r["sweep"]["group"])
        for group in groups:
            rs = [r for r in encoding_swept if r["sweep"]["group"] == group]
            md.append("### %s (%s, %d values)\n" % (group, rs[0].get("dataset", "?"), len({r["case"] for r in rs})))
            md.append(markdown_table(ENCODING_HEADER, encoding_rows(sorted(rs, key=lambda r: r["sweep"]["value"]))))
            stem = encoding_sweep_chart(group, rs, charts_dir)
            if stem:
                md.append("![encoding sweep %s](charts/%s.png)\n" % (group, stem))
                md.append("[SVG](charts/%s.svg)\n" % stem)

    if swept:
        md.append("## Stability sweeps\n")
        groups = []
        for r in swept:
            if r["sweep"]["group"] not in groups:
                groups.append(r["sweep"]["group"])
        stab_rows = []
        for group in groups:
            rs = [r for r in swept if r["sweep"]["group"] == group]
            stem, field, breakdowns = stability_chart(group, rs, charts_dir, style)
            md.append("### %s (%s, %s, %d cases)\n" % (group, rs[0]["technique"], rs[0].get("dataset", "?"),
                                                         len({r["case"] for r in rs})))
            for variant, x, why in breakdowns:
                md.append("- `%s` breaks down at %s = %g (%s)\n" % (variant, field, x, why))
            variants = {r["variant"] for r in rs if r.get("error") is not None or r.get("failed")}
            for variant in sorted(variants - {b[0] for b in breakdowns}):
                if rs[0].get("budget"):
                    md.append("- `%s` stays within the budget over the whole sweep\n" % variant)
                else:
                    md.append("- `%s`: no error budget (an exploratory sweep; see the chart and table)\n" % variant)
            md.append("\n![stability %s](charts/%s.png)\n" % (group, stem))
            md.append("[SVG](charts/%s.svg)\n" % stem)
            kind = error_kind(rs) or "image"
            for r in sorted(rs, key=lambda r: (r["variant"], r["sweep"]["value"])):
                stab_rows.append([group, "%g" % r["sweep"]["value"], variant_label(r), fmt_ms(median_ms(r)),
                                  fmt_error(r, kind), "yes" if r.get("within_budget") else "no"])
        octree_sweeps = [r for r in swept if r["technique"] == "rbf" and r["sweep"]["field"].startswith("octree.")]
        for dataset in sorted({r.get("dataset", "?") for r in octree_sweeps}):
            stem = octree_front_chart(dataset, [r for r in octree_sweeps if r.get("dataset", "?") == dataset], charts_dir)
            if stem:
                md.append("### RBF octree on %s: the speed-versus-error front over its settings\n" % dataset)
                md.append("![octree front %s](charts/%s.png)\n" % (dataset, stem))
                md.append("[SVG](charts/%s.svg)\n" % stem)
        with open(os.path.join(tables_dir, "stability.tex"), "w", encoding="utf-8") as f:
            f.write(latex_table(["Sweep", "Value", "Variant", "Time (ms)", "Error", "Within budget"], stab_rows,
                                "stability sweeps"))

    failed = [r for r in records if r.get("failed")]
    if failed:
        md.append("## Failed variants\n")
        md.append(markdown_table(["Case", "Variant", "Message"],
                                 [[r["case"], variant_label(r), r.get("message", "").replace("|", "\\|")]
                                  for r in failed]))

    bench_rows = []
    for path in args.bench:
        bench_rows += benchmark_rows(load_json(path, "Google Benchmark file"))
    if args.bench:
        header = ["Benchmark", "Time", "CPU", "Iterations", "Items/s"]
        md.append("## Kernel benchmarks (Google Benchmark)\n")
        md.append(markdown_table(header, bench_rows))
        with open(os.path.join(tables_dir, "benchmarks.tex"), "w", encoding="utf-8") as f:
            f.write(latex_table(header, bench_rows, "inner kernels (Google Benchmark)"))

    with open(os.path.join(args.out, "index.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(md))


if __name__ == "__main__":
    main()
