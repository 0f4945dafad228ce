"""The command: reads the result file, writes the header, one section per technique (the module
its descriptor names, sections/<name>.py), the records that failed, fell back or wrote non-finite
values, and Google Benchmark tables; into a fresh folder that then replaces --out.

Exit status: 0 done, 2 bad input, 3 matplotlib missing."""
import argparse
import os
import sys

from .document import Report, replace_folder
from .fmt import DASH, Strong
from .load import ReportError, group_by, load_json, load_results, technique_infos, variant_label
from .metrics import nonfinite


class Context:
    """What every section may read: the results document, the technique descriptors, the styles
    that give a variant the same marker and colour in every chart."""

    def __init__(self, doc, style, images_dir=None):
        self.doc = doc
        self.style = style
        self.images_dir = images_dir  # the pictures `fcv run --images` saved, shown by sections that link them
        self.infos = technique_infos(doc)

    def info(self, technique):
        return self.infos.get(technique, {})

    def section_name(self, technique):
        return self.info(technique).get("section") or technique


def cpu_description(machine):
    """"AMD EPYC (family 25, model 1; AVX2; 2 cores)": the model name, and the family/model, vector ISA
    and core count where the file has them (older files name the model only)."""
    parts = []
    if machine.get("cpu_family") is not None and machine.get("cpu_model") is not None:
        parts.append("family %s, model %s" % (machine["cpu_family"], machine["cpu_model"]))
    isa = machine.get("vector_isa")
    if isa:
        parts.append({"avx512": "AVX-512", "avx2": "AVX2+FMA"}.get(isa, isa))
    if machine.get("fcv_isa"):
        parts.append("FCV_ISA=%s" % machine["fcv_isa"])
    if machine.get("cores"):
        parts.append("%s cores" % machine["cores"])
    name = machine.get("cpu", "?")
    return "%s (%s)" % (name, "; ".join(parts)) if parts else name


def code_paths(records):
    """Per variant, the code paths its records ran ("octree-cpu: cpu: avx2+fma, 16 lanes, kernel 48.1
    GFLOP/s per core"), in first-seen order; fallbacks are listed with the failures."""
    seen = {}
    for r in records:
        path = r.get("code_path")
        if not path or r.get("fallback"):
            continue
        key = (r.get("variant", "?"), path)
        rate = (r.get("counters") or {}).get("kernel_gflop_per_s_per_core")
        entry = seen.setdefault(key, [])
        if isinstance(rate, (int, float)):
            entry.append(rate)
    out = []
    for (variant, path), rates in seen.items():
        text = "%s: %s" % (variant, path)
        if rates:
            text += ", kernel %.1f GFLOP/s per core (best record)" % max(rates)
        out.append(text)
    return out


def header(report, doc):
    machine = doc.get("machine") or {}
    commit = machine.get("git_commit")
    report.heading(1, "fcv results: suite `%s`" % doc.get("suite", "?"))
    if not commit:
        report.text("> **Commit unknown.** These results were not measured in a git checkout: no commit "
                    "names the code that produced them.")
    elif commit.endswith("-dirty"):
        report.text("> **⚠ Uncommitted code.** These results were measured on a checkout with uncommitted "
                    "changes (commit `%s`): no commit reproduces them. Rerun from a clean checkout "
                    "(`bash scripts/paper.sh`) before quoting them." % commit)
    report.text("Machine: %s, %s threads; %s; %s; fcv %s%s. Started %s." % (
        cpu_description(machine), machine.get("threads", "?"), machine.get("os", "?"), machine.get("compiler", "?"),
        doc.get("fcv_version", "?"), (", commit `%s`" % commit) if commit else "", doc.get("started", "?")))
    paths = code_paths(doc.get("records") or [])
    if paths:
        report.text("Code paths: " + "; ".join(paths) + ".")
    report.text("Time per frame is the median of the timed runs after one warm-up frame. Errors are against "
                "the case's reference (PSNR and SSIM of images composited over black; relative RMS and max "
                "error of fields). Peers (other libraries) are marked *(peer)* and drawn hollow in the charts.")


def failures(report, records):
    failed = [r for r in records if r.get("failed")]
    if failed:
        report.heading(2, "Failed variants")
        report.table(["Case", "Variant", "Message"], [[r["case"], variant_label(r), r.get("message", "")] for r in failed],
                     "variants that failed", tex="failed", text_columns=3)
    odd = [r for r in records if r.get("fallback") or nonfinite(r)]
    if odd:
        report.heading(2, "Fallbacks and non-finite output")
        report.text("These records did not run their own code path, or wrote non-finite values: none of them "
                    "is within its budget, and their times and errors are not the variant's.")
        rows = []
        for r in odd:
            nf = nonfinite(r)
            what = []
            if r.get("fallback"):
                what.append("fallback: " + r["fallback"])
            if nf:
                what.append("%s non-finite values, first at %s" % (nf.get("count", "?"), nf.get("first", "?")))
            rows.append([r["case"], variant_label(r), r.get("code_path") or DASH, Strong("; ".join(what))])
        report.table(["Case", "Variant", "Code path", "What happened"], rows,
                     "records that fell back or wrote non-finite values", tex="fallbacks")


def benchmark_rows(doc):
    rows = []
    for b in doc.get("benchmarks", []):
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        items = b.get("items_per_second")
        rows.append([b.get("name", "?"), "%.4g %s" % (b.get("real_time", float("nan")), b.get("time_unit", "ns")),
                     "%.4g %s" % (b.get("cpu_time", float("nan")), b.get("time_unit", "ns")),
                     "{:,}".format(int(b["iterations"])) if b.get("iterations") is not None else DASH,
                     "%.4g" % items if items is not None else DASH])
    return rows


def benchmarks(report, docs):
    if docs:
        report.heading(2, "Kernel benchmarks (Google Benchmark)")
        report.table(["Benchmark", "Time", "CPU", "Iterations", "Items/s"], [row for d in docs for row in benchmark_rows(d)],
                     "inner kernels (Google Benchmark)", tex="benchmarks")


def write_report(folder, doc, bench_docs, images_dir=None):
    from . import sections
    from .charts import variant_styles
    report = Report(folder)
    ctx = Context(doc, variant_styles(), images_dir)
    header(report, doc)
    for technique, records in group_by(doc["records"], lambda r: r["technique"]):
        sections.find(ctx.section_name(technique)).render(report, ctx, technique, records)
    failures(report, doc["records"])
    benchmarks(report, bench_docs)
    report.write_index()


def main(argv=None):
    ap = argparse.ArgumentParser(prog="fcv_report", description="paper-style tables and charts of an fcv result file")
    ap.add_argument("results")
    ap.add_argument("--out", required=True, help="the report's folder: index.md, charts/ and tables/ are replaced; "
                                                 "anything else in it (results.json, images/) is kept")
    ap.add_argument("--bench", action="append", default=[], help="Google Benchmark JSON to include")
    args = ap.parse_args(argv)
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        sys.stderr.write("fcv_report: matplotlib is missing: apt-get install python3-matplotlib "
                         "(and run /usr/bin/python3)\n")
        return 3
    try:
        doc = load_results(args.results)
        bench_docs = [load_json(p, "Google Benchmark file") for p in args.bench]
        # the report is built in a fresh folder and then takes --out's place, keeping --out/images
        images = os.path.join(os.path.abspath(args.out), "images")
        replace_folder(args.out, lambda folder: write_report(folder, doc, bench_docs, images))
    except ReportError as e:
        sys.stderr.write("fcv_report: %s\n" % e)
        return 2
    return 0
