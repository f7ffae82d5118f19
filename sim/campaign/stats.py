"""Statistics of a campaign: percentiles, empirical CDF, the pass rate's confidence interval and
rank correlation (which dispersed value a figure depends on most)."""
import math
from statistics import NormalDist

import numpy as np


def percentiles(values, ps=(50, 95, 99)):
    """numpy's default (linear interpolation between order statistics, 'type 7')."""
    v = np.asarray([x for x in values if math.isfinite(x)], dtype=float)
    if v.size == 0:
        return {p: float("nan") for p in ps}
    return {p: float(np.percentile(v, p)) for p in ps}


def ecdf(values):
    """(sorted x, F(x) = i/n for the i-th smallest)."""
    v = np.sort(np.asarray([x for x in values if math.isfinite(x)], dtype=float))
    return v, np.arange(1, v.size + 1) / max(v.size, 1)


def wilson_interval(successes, n, confidence=0.95):
    """Wilson score interval of a binomial proportion (Wilson 1927; Newcombe 1998, method 3):
    (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)."""
    if n <= 0:
        return (0.0, 1.0)
    if not 0 <= successes <= n:
        raise ValueError(f"successes {successes} not in [0, {n}]")
    z = NormalDist().inv_cdf(0.5 + confidence / 2)
    p = successes / n
    denom = 1 + z * z / n
    centre = p + z * z / (2 * n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (max(0.0, (centre - half) / denom), min(1.0, (centre + half) / denom))


def _ranks(v):
    order = np.argsort(v, kind="mergesort")
    r = np.empty(len(v), dtype=float)
    r[order] = np.arange(len(v), dtype=float)
    # ties share their mean rank
    vs = v[order]
    i = 0
    while i < len(vs):
        j = i
        while j + 1 < len(vs) and vs[j + 1] == vs[i]:
            j += 1
        if j > i:
            r[order[i:j + 1]] = (i + j) / 2
        i = j + 1
    return r


def spearman(x, y):
    """Spearman's rank correlation over the pairs where both are finite (nan when undefined)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size < 3:
        return float("nan")
    rx, ry = _ranks(x), _ranks(y)
    sx, sy = rx.std(), ry.std()
    if sx == 0 or sy == 0:
        return float("nan")
    return float(((rx - rx.mean()) * (ry - ry.mean())).mean() / (sx * sy))
