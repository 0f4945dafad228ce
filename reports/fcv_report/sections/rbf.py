"""RBF encoding and reconstruction (VisSym 2004): the generic section, plus the RBF paper's
results table (octree size, Gaussians evaluated, frame rates), the encoding cases ("mode":
"encode": model size and error against the paper's counts, error-vs-RBF-count trajectories,
encoding sweeps) and the octree's speed-versus-error front over its swept settings."""
from ..analysis import pareto_front
from ..charts import VARIANT_MARKERS, colour_cycle, plt, unique_legend
from ..fmt import DASH, file_stem, fmt_bytes, fmt_count
from ..load import dataset, group_by, median_ms, ordered, partition, sweep_value, variant_label
from . import generic

# RBF paper (VisSym 2004) §7: RBF counts at a mean error "just under 2%" of the value range.
PAPER_RBFS = {"neghip": 812, "bluntfin": 695}
# ... and frame rates on its 2003 GPU (400² viewport): neghip 32 slices, blunt fin 64 slices.
PAPER_FPS = {"neghip": 2.6, "bluntfin": 3.7}


def is_encoding(r):
    return (r.get("params") or {}).get("mode") == "encode"


def render(report, ctx, technique, records):
    encoding = [r for r in records if is_encoding(r)]
    plain, stability, growth = partition([r for r in records if not is_encoding(r)], ctx.doc)
    generic.heading(report, ctx, technique)
    generic.summary(report, ctx, technique, plain)
    reconstruction_table(report, plain)
    generic.thread_comparison(report, technique, plain)
    encoding_section(report, encoding)
    generic.stability_sweeps(report, ctx, technique, stability)
    octree_fronts(report, stability)
    generic.growth_sweeps(report, ctx, technique, growth)


# ---------------------------------------------------------------- reconstruction

RECONSTRUCTION_HEADER = ["Data set", "Case", "Variant", "RBFs", "Cells", "Max per cell", "Slices", "Viewport",
                         "Frames/s", "Gaussians evaluated", "Fewer than full sum", "Gaussians/s", "Max error"]


def reconstruction_rows(records):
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
        rows.append([r.get("dataset", DASH), r["case"], variant_label(r), fmt_count(rc.get("rbfs")),
                     fmt_count(c.get("cells")), fmt_count(c.get("max_rbfs_per_cell")),
                     str(p.get("slices", 32)) if mode == "slices" else mode,
                     "%d×%d" % tuple(image[:2]) if len(image) >= 2 else DASH,
                     "%.1f" % (1000.0 / t) if t else DASH, fmt_count(g),
                     "%.1f×" % (full / g) if g and full and e is not None else DASH,
                     "%.3g G" % (g / t / 1e6) if g and t else DASH,
                     "(reference)" if e is None else "%.2g" % e.get("max_rel", float("nan"))])
    return rows


def reconstruction_table(report, records):
    if not records:
        return
    report.heading(3, "RBF reconstruction in the style of the RBF paper's results table")
    report.text("Frames/s = 1000 / time per frame; Gaussians/s counts every RBF term evaluated (octree cells' "
                "lists, or all RBFs for the full sum); max error relative to the reference field's range. "
                "The paper reached %s frames/s on its 2003 GPU." % ", ".join(
                    "%s %g" % kv for kv in sorted(PAPER_FPS.items())))
    report.table(RECONSTRUCTION_HEADER, reconstruction_rows(records), "RBF reconstruction: octree and frame rates",
                 tex="rbf-reconstruction")


# ---------------------------------------------------------------- encoding

ENCODING_HEADER = ["Data set", "Case", "Input points", "Criterion", "RBFs", "Paper's RBFs", "Mean error",
                   "RMS error", "Max error", "Encoding time (s)", "Model bytes", "Input bytes", "Model / input"]


def encoder_settings(r):
    p = r.get("params") or {}
    return "%s ≤ %g" % (p.get("criterion", "rms"), p.get("tolerance", float("nan")))


def encoding_rows(records):
    rows = []
    for r in records:
        if r.get("error") is None and not r.get("failed"):
            continue  # the input itself (the reference of encoding cases)
        c = r.get("counters") or {}
        e = r.get("error") or {}

        def pct(k):
            return "%.2f%%" % (100 * e[k]) if k in e else DASH
        t = median_ms(r)
        inb = c.get("input_bytes")
        mb = r.get("model_bytes")
        paper = PAPER_RBFS.get(r.get("dataset"))
        rows.append([r.get("dataset", DASH), r["case"], fmt_count(c.get("input_points")), encoder_settings(r),
                     "failed" if r.get("failed") else fmt_count(c.get("rbfs")), fmt_count(paper) if paper else DASH,
                     pct("mean_rel"), pct("rms_rel"), pct("max_rel"), "%.1f" % (t / 1000) if t else DASH,
                     fmt_bytes(mb), fmt_bytes(inb), "%.1f%%" % (100.0 * mb / inb) if mb and inb else DASH])
    return rows


def encoding_section(report, records):
    if not records:
        return
    single = [r for r in records if "sweep" not in r]
    swept = [r for r in records if "sweep" in r]
    report.heading(3, "RBF encoding")
    report.text("Time is the whole encoding (one run); errors are the model's full sum at every input point "
                "against the input, relative to its value range. The paper's counts are at a mean error "
                "\"just under 2%\" (§7).")
    if single:
        report.table(ENCODING_HEADER, encoding_rows(single), "RBF encoding: model size, error and time",
                     tex="rbf-encoding")
        fig = trajectory_chart([r for r in single if r.get("error") is not None])
        if fig:
            report.chart(fig, "rbf-encoding-trajectories", "RBF encoding trajectories")
    for group, rs in group_by(swept, lambda r: r["sweep"]["group"]):
        rs = sorted(rs, key=sweep_value)
        report.heading(4, "%s (%s, %d values)" % (group, dataset(rs[0]), len({r["case"] for r in rs})))
        report.table(ENCODING_HEADER, encoding_rows(rs), "RBF encoding sweep %s" % group,
                     tex="rbf-encoding-" + file_stem(group))
        fig = encoding_sweep_chart(group, rs)
        if fig:
            report.chart(fig, "stability-" + file_stem(group), "encoding sweep %s" % group)


def trajectory_chart(records):
    """The encoders' error-vs-RBF-count trajectories (one line per case), the paper's counts marked."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    colours = colour_cycle()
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
    unique_legend(ax, fontsize=7, loc="best")
    return fig


def encoding_sweep_chart(group, records):
    """RBFs, reached error and encoding time against the swept encoder parameter (e.g. the tolerance)."""
    rs = [r for r in records if r.get("error") is not None and not r.get("failed")]
    if not rs:
        return None
    field = rs[0]["sweep"]["field"]
    xs = [sweep_value(r) for r in rs]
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
    return fig


# ---------------------------------------------------------------- the octree's front

def octree_fronts(report, records):
    """Per data set, time against max error over every swept octree setting."""
    octree = [r for r in records if r["sweep"]["field"].startswith("octree.")]
    for ds in sorted(ordered(dataset(r) for r in octree)):
        fig = octree_front_chart(ds, [r for r in octree if dataset(r) == ds])
        if fig:
            report.heading(4, "RBF octree on %s: the speed-versus-error front over its settings" % ds)
            report.chart(fig, "octree-front-" + file_stem(ds), "octree front %s" % ds)


def octree_front_chart(ds, records):
    """Time against max error over every swept octree setting (ε, n per cell, h, ...) of one data set,
    each sweep a series, the Pareto front over all of them dashed: the speed-versus-error front."""
    pts = [(median_ms(r), (r.get("error") or {}).get("max_rel"), r) for r in records
           if not r.get("failed") and r.get("error") is not None and median_ms(r)]
    pts = [p for p in pts if p[1] is not None and p[1] > 0]
    if len(pts) < 2:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    groups = ordered((r["sweep"]["group"], r["variant"]) for _, _, r in pts)
    for k, (group, variant) in enumerate(groups):
        mine = sorted([p for p in pts if (p[2]["sweep"]["group"], p[2]["variant"]) == (group, variant)],
                      key=lambda p: sweep_value(p[2]))
        ax.plot([p[0] for p in mine], [p[1] for p in mine], marker=VARIANT_MARKERS[k % len(VARIANT_MARKERS)],
                markersize=4, linewidth=0.8, label="%s (%s, %s)" % (group, variant, mine[0][2]["sweep"]["field"]))
    front = pareto_front([(t, e) for t, e, _ in pts], higher_is_better=False)
    ax.plot([p[0] for p in front], [p[1] for p in front], color="tab:red", linestyle="--", linewidth=1.2,
            label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time per frame (ms, log)")
    ax.set_ylabel("max error against the full sum (relative, log)")
    ax.set_title("RBF octree on %s: speed against error over its settings" % ds)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, loc="best")
    return fig
