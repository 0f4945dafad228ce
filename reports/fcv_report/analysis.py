"""The numbers behind the charts: the Pareto front of speed against error, and the exponent of
a power law fitted on log-log axes. Pure functions, no matplotlib (reports/tests test them)."""
import math


def pareto_front(points, higher_is_better):
    """The (time, error) points no other point beats: none at most as slow has at least as good an
    error. Sorted by time; of points with equal time and error one is kept. `points` may carry
    more items after (time, error); the front holds (time, error) pairs."""
    def key(p):
        return (p[0], -p[1] if higher_is_better else p[1])
    front = []
    for t, e, *_ in sorted(points, key=key):
        if not front:
            front.append((t, e))
            continue
        best = front[-1][1]
        if (e > best) if higher_is_better else (e < best):
            front.append((t, e))
    return front


class PowerFit:
    """y ≈ prefactor · x^exponent, least squares on (ln x, ln y); r2 on the log-log axes."""

    def __init__(self, exponent, prefactor, r2, points):
        self.exponent, self.prefactor, self.r2, self.points = exponent, prefactor, r2, points

    def __call__(self, x):
        return self.prefactor * x ** self.exponent


def fit_exponent(xs, ys):
    """The power law through the positive (x, y) pairs, or None with fewer than two distinct x."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys)
           if x is not None and y is not None and x > 0 and y > 0]
    if len({p[0] for p in pts}) < 2:
        return None
    n = len(pts)
    mx = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    sxy = sum((p[0] - mx) * (p[1] - my) for p in pts)
    syy = sum((p[1] - my) ** 2 for p in pts)
    slope = sxy / sxx
    r2 = 1.0 if syy == 0 else (sxy * sxy) / (sxx * syy)
    return PowerFit(slope, math.exp(my - slope * mx), r2, n)
