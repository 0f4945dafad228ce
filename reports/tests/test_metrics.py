"""Error metrics read from the record, with the old guess for files without descriptions."""
import unittest

from fcv_report.metrics import error_spec, spec_of_record

ROWS_RECORD = {
    "error": {"rmse": 0.02, "max_abs": 0.5, "mismatch_fraction": 0.1},
    "output": "rows", "primary_metric": "mismatch_fraction",
    "metrics": {"rmse": {"unit": "", "better": "lower", "scale": "linear"},
                "max_abs": {"unit": "", "better": "lower", "scale": "linear"},
                "mismatch_fraction": {"unit": "", "better": "lower", "scale": "linear"}}}


class Specs(unittest.TestCase):
    def test_the_records_own_description_wins_over_the_guess(self):
        spec = spec_of_record(ROWS_RECORD)
        self.assertEqual((spec.output, spec.primary.name), ("rows", "mismatch_fraction"))
        self.assertFalse(spec.primary.higher_is_better)
        self.assertEqual(spec.cell(ROWS_RECORD), "mismatch_fraction 0.1, rmse 0.02")

    def test_old_files_guess_images_from_psnr_and_fields_from_rms_rel(self):
        image = spec_of_record({"error": {"psnr_db": 38.79, "ssim": 0.98957, "rmse": 0.01}})
        self.assertEqual((image.output, image.primary.name, image.primary.cap), ("image", "psnr_db", 100))
        self.assertTrue(image.primary.higher_is_better)
        field = spec_of_record({"error": {"rms_rel": 1.2e-5, "max_rel": 3.58e-4}})
        self.assertEqual((field.output, field.primary.name), ("field", "rms_rel"))
        self.assertIsNone(spec_of_record({"error": None}))

    def test_error_cells_read_as_the_old_reports(self):
        spec = error_spec([{"error": None}, {"error": {"psnr_db": 38.79, "ssim": 0.98957}}])
        self.assertEqual(spec.cell({"error": {"psnr_db": 38.79, "ssim": 0.98957}}), "38.8 dB, SSIM 0.990")
        self.assertEqual(spec.cell({"error": {"psnr_db": 999, "ssim": 1.0}}), "exact, SSIM 1.000")
        self.assertEqual(spec.cell({"error": None}), "(reference)")
        self.assertEqual(spec.cell({"error": None, "failed": True}), "failed")
        field = {"error": {"rms_rel": 1.22e-5, "max_rel": 3.58e-4}}
        self.assertEqual(spec.cell(field), "1.22e-05 rms, 0.000358 max")  # the record's own kind, not the group's

    def test_the_cap_bounds_charted_values_and_nonfinite_output_has_no_value(self):
        spec = spec_of_record({"error": {"psnr_db": 999}})
        self.assertEqual(spec.value({"error": {"psnr_db": 999}}), 100)
        self.assertEqual(spec.value({"error": {"psnr_db": 42.0}}), 42.0)
        bad = {"error": {"psnr_db": 999, "nonfinite": {"count": 12, "first": "pixel (3, 7) channel G"}}}
        self.assertIsNone(spec.value(bad))
        cell = spec.cell(bad)
        self.assertIn("non-finite output: 12 values, first at pixel (3, 7) channel G", cell)
        self.assertEqual(type(cell).__name__, "Strong")

    def test_budget_keys_follow_the_direction(self):
        self.assertEqual(spec_of_record({"error": {"psnr_db": 1}}).primary.budget_key(), "psnr_db_min")
        self.assertEqual(spec_of_record({"error": {"rms_rel": 1}}).primary.budget_key(), "rms_rel_max")


if __name__ == "__main__":
    unittest.main()
