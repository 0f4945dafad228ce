"""The whole report on a small result file of a toy technique that has no report code: the
generic section, counters from the technique's descriptor, metrics from the records, thread
comparisons, growth exponents, fallbacks, the dirty-commit banner, and the output folder
replaced as a whole."""
import copy
import json
import os
import tempfile
import unittest

try:
    import matplotlib  # noqa: F401
    HAVE_MATPLOTLIB = True
except ImportError:
    HAVE_MATPLOTLIB = False

from fcv_report import cli, sections
from fcv_report.document import replace_folder

ROWS_METRICS = {"mismatch_fraction": {"unit": "", "better": "lower", "scale": "linear"},
                "rmse": {"unit": "", "better": "lower", "scale": "linear"}}


def record(case, variant, ms, error=None, **extra):
    r = {"case": case, "technique": "toy", "variant": variant, "dataset": "toy-table", "time_ms": {"median": ms},
         "error": error, "within_budget": True, "output": "rows", "primary_metric": "mismatch_fraction",
         "metrics": ROWS_METRICS, "counters": {"rows_visited": 1000}}
    r.update(extra)
    return r


def toy_results(commit="0123abc"):
    err = {"mismatch_fraction": 0.01, "rmse": 0.002}
    recs = [record("toy-a", "reference", 100.0), record("toy-a", "toy-fast", 10.0, err),
            record("toy-a", "toy-gpu", 50.0, err, fallback="no OpenCL device", code_path="cpu", within_budget=False),
            record("toy-a", "toy-broken", 9.0, {"nonfinite": {"count": 3, "first": "row 7"}}, within_budget=False)]
    for suffix, threads, fast, peer in (("1t", 1, 2.0, 4.0), ("all", 16, 1.0, 4.0)):
        case = "toy-t@" + suffix
        recs += [record(case, "reference", 50.0, threads=threads),
                 record(case, "toy-fast", fast, err, threads=threads),
                 record(case, "toy-peer", peer, err, threads=threads, peer=True)]
    for v in (16, 32, 64, 128):
        sweep = {"group": "toy-growth", "field": "dataset.size", "value": v, "kind": "growth"}
        recs += [record("toy-growth@%d" % v, "reference", 1e-3 * v ** 3, sweep=sweep,
                        counters={"rows_visited": v ** 3}),
                 record("toy-growth@%d" % v, "toy-fast", 1e-4 * v ** 2, err, sweep=sweep,
                        counters={"rows_visited": 4 * v})]
    for v, frac in ((1, 0.05), (2, 0.1), (3, 0.5)):
        sweep = {"group": "toy-noise", "field": "noise", "value": v}
        budget = {"mismatch_fraction_max": 0.2}
        recs += [record("toy-noise@%d" % v, "reference", 5.0, sweep=sweep, budget=budget),
                 record("toy-noise@%d" % v, "toy-fast", 1.0, {"mismatch_fraction": frac, "rmse": 0.1}, sweep=sweep,
                        budget=budget, within_budget=frac <= 0.2,
                        budget_violations=[] if frac <= 0.2 else ["mismatch_fraction %g > mismatch_fraction_max 0.2" % frac])]
    return {"suite": "toy", "machine": {"cpu": "Test CPU", "threads": 16, "git_commit": commit},
            "techniques": {"toy": {"description": "a toy technique of the report tests", "modes": ["render"],
                                   "report_counters": ["rows_visited"], "section": "toy"}},
            "records": recs}


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


@unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib missing (run /usr/bin/python3)")
class ToyTechniqueReport(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "report")
        cls.results = os.path.join(cls.tmp.name, "toy.json")
        with open(cls.results, "w") as f:
            json.dump(toy_results(), f)
        assert cli.main([cls.results, "--out", cls.out]) == 0
        cls.md = read(os.path.join(cls.out, "index.md"))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_an_unknown_technique_gets_the_generic_section(self):
        self.assertIs(sections.find("toy"), sections.find("generic"))
        self.assertIsNot(sections.find("rbf"), sections.find("generic"))
        self.assertIn("## toy\n", self.md)
        self.assertIn("*a toy technique of the report tests*", self.md)
        self.assertIn("charts/speed-error-toy-toy-table.png", self.md)
        self.assertTrue(os.path.isfile(os.path.join(self.out, "tables", "toy.tex")))

    def test_the_table_shows_the_descriptors_counters_and_the_records_metric(self):
        self.assertIn("| Rows visited | Within budget |", self.md)
        self.assertNotIn("Voxels rendered", self.md)
        self.assertIn("| toy-table | – | toy-a | toy-fast | 10 | 10.00× | mismatch_fraction 0.01, rmse 0.002 |", self.md)

    def test_fallbacks_and_nonfinite_output_are_marked_and_listed(self):
        self.assertIn("| **toy-gpu: fallback** |", self.md)
        self.assertIn("**non-finite output: 3 values, first at row 7**", self.md)
        listed = self.md[self.md.index("## Fallbacks and non-finite output"):]
        self.assertIn("| toy-a | toy-gpu | cpu | **fallback: no OpenCL device** |", listed)
        self.assertIn("| toy-a | toy-broken | – | **3 non-finite values, first at row 7** |", listed)
        self.assertNotIn("toy-fast", listed.split("\n## ")[0])

    def test_thread_variants_are_side_by_side_with_peer_ratios_at_each(self):
        self.assertIn("| Case | Variant | 1 thread (ms) | all threads (16) (ms) |", self.md)
        self.assertIn("| toy-t | toy-fast | 2 | 1 | toy-peer 2.00× / 4.00× |", self.md)
        self.assertIn("| toy-t | toy-peer (peer) | 4 | 4 | – |", self.md)
        self.assertIn("| toy-t | reference | 50 | 50 | – |", self.md)

    def test_growth_sweeps_give_the_fitted_exponents(self):
        self.assertIn("| toy-growth | reference | time | 3.00 | 1.000 | 4 | 16–128 |", self.md)
        self.assertIn("| toy-growth | toy-fast | time | 2.00 |", self.md)
        self.assertIn("| toy-growth | toy-fast | rows_visited | 1.00 |", self.md)
        self.assertIn("charts/growth-toy-growth.png", self.md)
        self.assertTrue(os.path.isfile(os.path.join(self.out, "tables", "growth-toy.tex")))
        self.assertNotIn("growth-toy-growth", self.md[:self.md.index("### Growth")])  # not a stability sweep

    def test_stability_sweeps_mark_the_breakdown(self):
        self.assertIn("`toy-fast` breaks down at noise = 3 (mismatch_fraction 0.5 > mismatch_fraction_max 0.2)", self.md)
        self.assertTrue(os.path.isfile(os.path.join(self.out, "charts", "stability-toy-noise.svg")))

    def test_a_clean_commit_carries_no_banner(self):
        self.assertIn("commit `0123abc`", self.md)
        self.assertNotIn("Uncommitted code", self.md)


@unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib missing (run /usr/bin/python3)")
class DirtyCommit(unittest.TestCase):
    def test_results_of_uncommitted_code_are_marked_before_anything_else(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "r.json")
            with open(path, "w") as f:
                json.dump(toy_results(commit="0123abc-dirty"), f)
            self.assertEqual(cli.main([path, "--out", os.path.join(tmp, "out")]), 0)
            md = read(os.path.join(tmp, "out", "index.md"))
            self.assertIn("Uncommitted code", md)
            self.assertLess(md.index("Uncommitted code"), md.index("Machine:"))


class OutputFolder(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.tmp.name, "paper")
        for sub in ("charts", "tables", "images/case"):
            os.makedirs(os.path.join(self.out, sub))
        for name, text in (("charts/stale.png", "old"), ("tables/stale.tex", "old"), ("index.md", "old report"),
                           ("results.json", "{\"records\": []}"), ("images/case/reference.png", "pixels")):
            with open(os.path.join(self.out, name), "w") as f:
                f.write(text)

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_run_replaces_what_it_wrote_and_keeps_the_callers_files(self):
        def build(folder):
            with open(os.path.join(folder, "index.md"), "w") as f:
                f.write("new report")
        replace_folder(self.out, build)
        self.assertEqual(read(os.path.join(self.out, "index.md")), "new report")
        self.assertFalse(os.path.exists(os.path.join(self.out, "charts", "stale.png")))
        self.assertFalse(os.path.exists(os.path.join(self.out, "tables", "stale.tex")))
        self.assertEqual(read(os.path.join(self.out, "results.json")), "{\"records\": []}")
        self.assertEqual(read(os.path.join(self.out, "images", "case", "reference.png")), "pixels")
        self.assertEqual(sorted(os.listdir(self.tmp.name)), ["paper"])  # no temporary folder left

    def test_a_failed_run_leaves_the_old_report_as_it_was(self):
        def build(folder):
            with open(os.path.join(folder, "index.md"), "w") as f:
                f.write("half")
            raise RuntimeError("chart failed")
        with self.assertRaises(RuntimeError):
            replace_folder(self.out, build)
        self.assertEqual(read(os.path.join(self.out, "index.md")), "old report")
        self.assertTrue(os.path.exists(os.path.join(self.out, "charts", "stale.png")))
        self.assertEqual(sorted(os.listdir(self.tmp.name)), ["paper"])

    def test_bad_input_is_exit_two_and_touches_nothing(self):
        bad = os.path.join(self.tmp.name, "bad.json")
        with open(bad, "w") as f:
            json.dump({"suite": "x"}, f)
        self.assertEqual(cli.main([bad, "--out", self.out]), 2)
        self.assertEqual(read(os.path.join(self.out, "index.md")), "old report")
        broken = copy.deepcopy(toy_results())
        broken["records"][0]["sweep"] = 3
        with open(bad, "w") as f:
            json.dump(broken, f)
        self.assertEqual(cli.main([bad, "--out", self.out]), 2)


if __name__ == "__main__":
    unittest.main()
