"""Error metrics as the records describe them: a record names its output kind ("output"), each
metric of its "error" object ("metrics": unit, which way is better, dB or linear scale, cap) and
the metric that judges it ("primary_metric"). Result files written before those fields existed
get today's guess: PSNR means an image, rms_rel a field."""
from .fmt import DASH, Strong

PSNR_IDENTICAL = 999.0  # result files write +inf PSNR (identical images) as 999


class Metric:
    def __init__(self, name, unit="", better="lower", scale="linear", cap=None):
        self.name, self.unit, self.better, self.scale, self.cap = name, unit, better, scale, cap

    @classmethod
    def from_json(cls, name, d):
        d = d if isinstance(d, dict) else {}
        return cls(name, d.get("unit", ""), d.get("better", "lower"), d.get("scale", "linear"), d.get("cap"))

    @property
    def higher_is_better(self):
        return self.better == "higher"

    def chart_value(self, v):
        """The value drawn and compared: dB metrics beyond their cap (identical outputs) at the cap."""
        if v is None or self.cap is None:
            return v
        return min(v, self.cap) if self.higher_is_better else max(v, -self.cap)

    def fmt(self, v):
        if v is None:
            return DASH
        if self.scale == "db":
            if v >= PSNR_IDENTICAL:
                return "exact"
            return "%.1f %s" % (v, self.unit) if self.unit else "%.1f" % v
        return "%.3g %s" % (v, self.unit) if self.unit else "%.3g" % v

    def axis_label(self):
        label = AXIS_LABELS.get(self.name) or (self.name + (" (%s)" % self.unit if self.unit else ""))
        return label

    def budget_key(self):
        """The budget key that limits this metric (psnr_db_min, rms_rel_max)."""
        return self.name + ("_min" if self.higher_is_better else "_max")


AXIS_LABELS = {"psnr_db": "PSNR against the reference (dB)", "rms_rel": "relative RMS error",
               "ssim": "SSIM", "max_rel": "relative max error"}

# The metrics of result files without "metrics": (output kind, primary metric, descriptions).
_OLD_KINDS = [
    ("image", "psnr_db", {"psnr_db": {"unit": "dB", "better": "higher", "scale": "db", "cap": 100},
                          "ssim": {"better": "higher"}, "rmse": {}, "max_abs": {}}),
    ("field", "rms_rel", {"rms_rel": {}, "max_rel": {}, "mean_rel": {}, "rmse": {}, "max_abs": {}}),
]

# An error cell shows the primary metric and one more: this one where named, else the record's next.
_COMPANION = {"psnr_db": "ssim", "rms_rel": "max_rel"}
# How the metrics of the old reports read in a cell: (prefix, printf format, suffix).
_CELL = {"psnr_db": ("", None, ""), "ssim": ("SSIM ", "%.3f", ""), "rms_rel": ("", "%.3g", " rms"),
         "max_rel": ("", "%.3g", " max")}


class ErrorSpec:
    """What the errors of a set of records are: output kind, primary metric, every metric."""

    def __init__(self, output, primary, metrics):
        self.output, self.primary, self.metrics = output, primary, metrics

    def metric(self, name):
        return self.metrics.get(name) or Metric(name)

    def value(self, r):
        """The primary metric of a record as charted (capped), None without one."""
        e = r.get("error")
        if not isinstance(e, dict) or e.get("nonfinite"):
            return None
        return self.primary.chart_value(e.get(self.primary.name))

    def cell(self, r):
        """The error column of a table."""
        e = r.get("error")
        if r.get("failed"):
            return "failed"
        if e is None:
            return "(reference)"
        nf = e.get("nonfinite")
        if nf:
            return Strong("non-finite output: %s values, first at %s" % (nf.get("count", "?"), nf.get("first", "?")))
        spec = spec_of_record(r) or self  # a record may compare another output kind than its peers
        names = [spec.primary.name]
        companion = _COMPANION.get(spec.primary.name) or next(
            (n for n in list(spec.metrics) + list(e) if n != spec.primary.name and n in e), None)
        if companion:
            names.append(companion)
        parts = []
        for n in names:
            if n not in e:
                continue
            prefix, fmt, suffix = _CELL.get(n, (n + " ", None, ""))
            v = e[n]
            parts.append(prefix + (fmt % v if fmt and v is not None else spec.metric(n).fmt(v)) + suffix)
        return ", ".join(parts) or DASH


def spec_of_record(r):
    """The record's own description, or the old guess from its error's keys; None without error."""
    e = r.get("error")
    if isinstance(r.get("metrics"), dict) and r.get("primary_metric"):
        metrics = {n: Metric.from_json(n, d) for n, d in r["metrics"].items()}
        primary = metrics.get(r["primary_metric"]) or Metric(r["primary_metric"])
        output = r.get("output")
        return ErrorSpec(output[0] if isinstance(output, list) and output else output, primary, metrics)
    if isinstance(e, dict):
        for output, primary, described in _OLD_KINDS:
            if primary in e:
                metrics = {n: Metric.from_json(n, d) for n, d in described.items()}
                return ErrorSpec(output, metrics[primary], metrics)
    return None


def error_spec(records):
    """The spec of the first record that has one; records without any error (references, failed
    variants) read as images, as the old reports did."""
    for r in records:
        s = spec_of_record(r)
        if s is not None:
            return s
    return spec_of_record({"error": {"psnr_db": 0}})


def nonfinite(r):
    e = r.get("error")
    return e.get("nonfinite") if isinstance(e, dict) else None
