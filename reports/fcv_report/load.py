"""Reading a result file and partitioning its records: by technique, data set, case, sweep
group; stability sweeps against growth sweeps; cases run at several thread counts."""
import json
import re


class ReportError(Exception):
    """Bad input: the message names the file and what was expected (exit status 2)."""


def load_json(path, what):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise ReportError("%s: cannot read %s: %s" % (path, what, e.strerror))
    except json.JSONDecodeError as e:
        raise ReportError("%s:%d:%d: not JSON: %s" % (path, e.lineno, e.colno, e.msg))


def load_results(path):
    doc = load_json(path, "result file")
    if not isinstance(doc, dict) or not isinstance(doc.get("records"), list):
        raise ReportError("%s: records: expected an array of result records" % path)
    for i, r in enumerate(doc["records"]):
        if not isinstance(r, dict):
            raise ReportError("%s: records[%d]: expected an object" % (path, i))
        for key in ("case", "technique", "variant"):
            if not isinstance(r.get(key), str):
                raise ReportError("%s: records[%d].%s: expected a string" % (path, i, key))
        if "sweep" in r and not (isinstance(r["sweep"], dict) and isinstance(r["sweep"].get("group"), str)):
            raise ReportError("%s: records[%d].sweep: expected an object with a \"group\" string" % (path, i))
    return doc


def technique_infos(doc):
    """The document's "techniques" descriptors by name ({} for files written before them); the
    registry writes an object keyed by name, `fcv list techniques --json` a list with "name"."""
    t = doc.get("techniques")
    if isinstance(t, list):
        return {d["name"]: d for d in t if isinstance(d, dict) and isinstance(d.get("name"), str)}
    return {k: v for k, v in t.items() if isinstance(v, dict)} if isinstance(t, dict) else {}


def ordered(values):
    """Distinct values in order of first appearance."""
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return out


def group_by(records, key):
    """[(key value, records)] in order of first appearance."""
    groups = {}
    for r in records:
        groups.setdefault(key(r), []).append(r)
    return list(groups.items())


def dataset(r):
    return r.get("dataset", "?")


def median_ms(r):
    t = r.get("time_ms")
    return t.get("median") if isinstance(t, dict) else None


def is_reference(r):
    """The record each case's others are measured against: the one without an error."""
    return r.get("error") is None and not r.get("failed")


def variant_label(r):
    return r["variant"] + (" (peer)" if r.get("peer") else "")


# ---------------------------------------------------------------- sweeps

def is_growth(r, doc=None):
    """A growth sweep point: its sweep says "kind": "growth" (the suite case's sweep carries it), or
    the whole document does (a results file of a suite with "kind": "growth")."""
    s = r.get("sweep")
    if not isinstance(s, dict):
        return False
    return s.get("kind") == "growth" or (doc or {}).get("kind") == "growth"


def partition(records, doc=None):
    """(plain records, stability sweep records, growth sweep records)."""
    plain = [r for r in records if "sweep" not in r]
    growth = [r for r in records if "sweep" in r and is_growth(r, doc)]
    stability = [r for r in records if "sweep" in r and not is_growth(r, doc)]
    return plain, stability, growth


def sweep_value(r):
    return r["sweep"].get("value")


def growth_size(r):
    """The problem size of a growth point: the swept value when it is a number, else the data
    set's element count (voxels, points, rows) from dataset_size."""
    v = sweep_value(r)
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    size = r.get("dataset_size") or {}
    if "dims" in size:
        n = 1
        for d in size["dims"]:
            n *= d
        return float(n)
    for key in ("points", "rows"):
        if key in size:
            return float(size[key])
    return None


# ---------------------------------------------------------------- thread counts

_THREAD_SUFFIX = re.compile(r"^(.*)@(\d+t|all)$")


def thread_split(r):
    """(case without its thread suffix, suffix) for cases run at several thread counts
    ("tooth-dvr-512@1t", "…@all"), else (case, None)."""
    m = _THREAD_SUFFIX.match(r["case"])
    return (m.group(1), m.group(2)) if m else (r["case"], None)


ANY_THREADS = object()


def find_record(records, case, variant, threads=ANY_THREADS):
    """The first record of `case` (without its thread suffix) x `variant` that did not fail, run at
    `threads` ("1t", "all", None for a case run once; any by default), or None."""
    for r in records:
        base, suffix = thread_split(r)
        if base == case and r["variant"] == variant and not r.get("failed") and (threads is ANY_THREADS or suffix == threads):
            return r
    return None


def thread_order(suffix):
    """1t, 2t, … then all."""
    return (1, 0) if suffix == "all" else (0, int(suffix[:-1]))


def thread_label(suffix, records):
    """"1 thread", "2 threads", "all threads (16)" (the count the records ran with)."""
    if suffix == "all":
        counts = ordered(r.get("threads") for r in records if r.get("threads"))
        return "all threads" + (" (%s)" % ", ".join(str(c) for c in counts) if counts else "")
    n = int(suffix[:-1])
    return "%d thread%s" % (n, "" if n == 1 else "s")
