"""The parcoords section: the brush table from the reference's counters and DOI histogram, and the
image strips, which link only pictures that exist in the run's images folder."""
import os
import tempfile
import unittest

try:
    import matplotlib  # noqa: F401
    HAVE_MATPLOTLIB = True
except ImportError:
    HAVE_MATPLOTLIB = False

from fcv_report import cli
from fcv_report.sections import generic, parcoords

IMAGE_METRICS = {"psnr_db": {"unit": "dB", "better": "higher", "scale": "linear"}}
ROWS_METRICS = {"max_abs": {"unit": "", "better": "lower", "scale": "log"}}


def record(case, variant, ms, mode, error=None, **extra):
    r = {"case": case, "technique": "parcoords", "variant": variant, "dataset": "cars", "time_ms": {"median": ms},
         "error": error, "within_budget": True, "params": {"mode": mode},
         "output": "rows" if mode == "brush" else "image",
         "primary_metric": "max_abs" if mode == "brush" else "psnr_db",
         "metrics": ROWS_METRICS if mode == "brush" else IMAGE_METRICS, "counters": {}}
    r.update(extra)
    return r


def results():
    hist = [300, 10, 5, 0, 0, 0, 0, 0, 1, 90]
    recs = [record("cars-brush", "reference", 0.04, "brush",
                   counters={"rows": 406, "brush_nodes": 5, "rows_selected": 90, "rows_touched": 106},
                   details={"doi_histogram": hist}),
            record("cars-brush", "blocked", 0.03, "brush", {"max_abs": 0.0}, counters={"rows": 406, "brush_nodes": 5}),
            record("cars-over", "reference", 1100.0, "render"),
            record("cars-over", "scanline", 330.0, "render", {"psnr_db": 41.0}),
            record("cars-over", "vtk-chart", 90.0, "render", {"psnr_db": 19.0}, peer=True)]
    return {"suite": "pc", "machine": {"cpu": "Test CPU", "threads": 2, "git_commit": "abc"},
            "techniques": {"parcoords": {"description": "parallel coordinates", "modes": ["render", "brush"]}},
            "records": recs}


@unittest.skipUnless(HAVE_MATPLOTLIB, "python3-matplotlib missing")
class ParcoordsSection(unittest.TestCase):
    def write(self, images=None):
        out = tempfile.mkdtemp()
        doc = results()
        from fcv_report.charts import variant_styles
        from fcv_report.document import Report
        report = Report(out)
        ctx = cli.Context(doc, variant_styles(), images)
        parcoords.render(report, ctx, "parcoords", doc["records"])
        report.write_index()
        with open(os.path.join(out, "index.md"), encoding="utf-8") as f:
            return f.read()

    def test_the_brush_table_gives_selected_and_touched_rows_with_their_fractions(self):
        md = self.write()
        self.assertIn("### Brushes", md)
        line = next(l for l in md.splitlines() if l.startswith("| cars-brush"))
        self.assertIn("90 (22.17%)", line)    # 90 of 406 rows at DOI 1
        self.assertIn("106 (26.11%)", line)   # 106 with DOI > 0
        self.assertIn("300 at DOI 0, 90 at DOI 1", line)
        # the tallest bar is the largest bin, an empty bin the lowest
        self.assertEqual(parcoords.histogram_cell([0, 1000])[:2], parcoords.BARS[0] + parcoords.BARS[-1])

    def test_image_strips_link_only_the_pictures_the_run_saved(self):
        self.assertNotIn("### Images", self.write(images=None))
        images = tempfile.mkdtemp()
        os.makedirs(os.path.join(images, "cars-over"))
        for v in ("reference", "scanline"):
            open(os.path.join(images, "cars-over", v + ".png"), "wb").close()
        md = self.write(images=images)
        self.assertIn("### Images", md)
        self.assertIn("](images/cars-over/reference.png)", md)
        self.assertIn("](images/cars-over/scanline.png)", md)
        self.assertNotIn("vtk-chart.png", md)  # the peer saved no picture
        # a case whose folder name needs escaping is found under fcv's file name
        self.assertEqual(generic.image_file_name("a b/c@1t"), "a_b_c@1t")



@unittest.skipUnless(HAVE_MATPLOTLIB, "python3-matplotlib missing")
class StabilityChartOfFailedSweeps(unittest.TestCase):
    def test_a_sweep_whose_every_point_failed_still_draws(self):
        import matplotlib
        matplotlib.use("Agg")
        from fcv_report.charts import stability_chart, variant_styles
        from fcv_report.metrics import error_spec
        recs = [dict(record("s@%d" % v, "reference", 0.0, "render"), failed=True, sweep={"group": "s", "field": "dims", "value": v})
                for v in (10, 100)]
        fig = stability_chart("s", recs, error_spec(recs), variant_styles())
        out = tempfile.mkdtemp()
        fig.savefig(os.path.join(out, "s.png"))  # raised "no positive values" on the log time axis
        self.assertNotEqual(fig.axes[1].get_yscale(), "log")


if __name__ == "__main__":
    unittest.main()
