"""The Pareto front and the power-law fit."""
import math
import unittest

from fcv_report.analysis import fit_exponent, pareto_front


class ParetoFront(unittest.TestCase):
    def test_lower_is_better_keeps_only_undominated_points_in_time_order(self):
        pts = [(4.0, 0.1), (1.0, 0.5), (2.0, 0.6), (3.0, 0.2), (3.0, 0.3), (5.0, 0.1)]
        # (2, 0.6) is slower and worse than (1, 0.5); (3, 0.3) loses to (3, 0.2) at the same time;
        # (5, 0.1) is slower than (4, 0.1) with no better error.
        self.assertEqual(pareto_front(pts, higher_is_better=False), [(1.0, 0.5), (3.0, 0.2), (4.0, 0.1)])

    def test_higher_is_better_reverses_the_error_direction(self):
        pts = [(1.0, 30.0), (2.0, 28.0), (3.0, 40.0), (3.0, 35.0)]
        self.assertEqual(pareto_front(pts, higher_is_better=True), [(1.0, 30.0), (3.0, 40.0)])
        # The same points judged the other way: a front that ignored the direction would agree.
        self.assertEqual(pareto_front(pts, higher_is_better=False), [(1.0, 30.0), (2.0, 28.0)])

    def test_extra_items_are_ignored_and_empty_input_gives_no_front(self):
        self.assertEqual(pareto_front([(2.0, 1.0, "a"), (1.0, 2.0, "b")], False), [(1.0, 2.0), (2.0, 1.0)])
        self.assertEqual(pareto_front([], False), [])


class ExponentFit(unittest.TestCase):
    def test_an_exact_power_law_gives_its_exponent_and_prefactor(self):
        xs = [64, 128, 256, 512]
        fit = fit_exponent(xs, [3e-6 * x ** 3 for x in xs])
        self.assertAlmostEqual(fit.exponent, 3.0, places=9)
        self.assertAlmostEqual(fit.prefactor, 3e-6, places=12)
        self.assertAlmostEqual(fit.r2, 1.0, places=9)
        self.assertAlmostEqual(fit(100), 3.0, places=6)

    def test_the_fit_is_on_log_log_axes_not_linear_ones(self):
        # y = x^2 on 1..4: a linear least-squares slope would be 5, the log-log one is 2.
        fit = fit_exponent([1, 2, 3, 4], [1, 4, 9, 16])
        self.assertAlmostEqual(fit.exponent, 2.0, places=9)

    def test_noise_lowers_r2_and_the_slope_is_the_least_squares_one(self):
        xs = [1, 2, 4, 8]
        ys = [1, 2.2, 3.6, 8.8]
        fit = fit_exponent(xs, ys)
        lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
        mx, my = sum(lx) / 4, sum(ly) / 4
        slope = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)
        self.assertAlmostEqual(fit.exponent, slope, places=12)
        self.assertLess(fit.r2, 1.0)
        self.assertGreater(fit.r2, 0.9)

    def test_non_positive_values_are_dropped_and_one_size_gives_no_fit(self):
        self.assertIsNone(fit_exponent([8, 8, 8], [1, 2, 3]))
        self.assertIsNone(fit_exponent([1, 2], [0, 5]))
        fit = fit_exponent([1, 2, 4, 8], [None, 4, 16, 0])
        self.assertAlmostEqual(fit.exponent, 2.0, places=9)
        self.assertEqual(fit.points, 2)


if __name__ == "__main__":
    unittest.main()
