"""Numbers and tables: one table description gives the Markdown and the LaTeX."""
import unittest

from fcv_report.fmt import Strong, file_stem, fmt_bytes, fmt_count, fmt_size, latex_table, markdown_table, tex_escape


class Numbers(unittest.TestCase):
    def test_bytes_use_binary_units_with_one_decimal(self):
        self.assertEqual(fmt_bytes(524), "524 B")
        self.assertEqual(fmt_bytes(1536), "1.5 KiB")
        self.assertEqual(fmt_bytes(4718592), "4.5 MiB")
        self.assertEqual(fmt_bytes(None), "–")

    def test_counts_and_sizes(self):
        self.assertEqual(fmt_count(22088504.0), "22,088,504")
        self.assertEqual(fmt_size({"dims": [64, 64, 93]}), "64×64×93")
        self.assertEqual(fmt_size({"points": 8499, "cells": 7472}), "8499 points, 7472 cells")
        self.assertEqual(fmt_size({"rows": 10, "columns": 3}), "10 rows × 3 columns")

    def test_file_stems_keep_only_safe_characters(self):
        self.assertEqual(file_stem("marschner-lobb:size=256"), "marschner-lobb_size_256")
        self.assertEqual(file_stem("data/ct/head.nhdr"), "head")


class Tables(unittest.TestCase):
    header = ["Case", "Variant", "Error", "Within budget"]
    rows = [["a_1", "x|y", "50%", Strong("no")], ["b", "z", "1.0 dB", "yes"]]

    def test_markdown_escapes_pipes_and_makes_strong_cells_bold(self):
        md = markdown_table(self.header, self.rows)
        self.assertEqual(md.splitlines(), [
            "| Case | Variant | Error | Within budget |",
            "|---|---|---|---|",
            "| a_1 | x\\|y | 50% | **no** |",
            "| b | z | 1.0 dB | yes |"])

    def test_latex_escapes_specials_aligns_numbers_right_and_bolds_strong_cells(self):
        tex = latex_table(self.header, self.rows, "a 100% caption", text_columns=2)
        self.assertIn(r"\begin{tabular}{llrr}", tex)
        self.assertIn(r"a\_1 & x|y & 50\% & \textbf{no} \\", tex)
        self.assertIn(r"\caption{a 100\% caption}", tex)
        self.assertNotIn("**", tex)
        for token in (r"\toprule", r"\midrule", r"\bottomrule"):
            self.assertEqual(tex.count(token), 1)

    def test_tex_escape_handles_every_special_once(self):
        self.assertEqual(tex_escape("a_b & c%$#{}~^ 2×2 – x"),
                         r"a\_b \& c\%\$\#\{\}\textasciitilde{}\textasciicircum{} 2$\times$2 -- x")
        self.assertEqual(tex_escape("\\"), r"\textbackslash{}")


if __name__ == "__main__":
    unittest.main()
