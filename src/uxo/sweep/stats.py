"""Confidence intervals and the A/B test of a sweep (pure Python: no SciPy needed).

- :func:`wilson`: the Wilson score interval of a success rate (good at small counts and
  at rates near 0 or 1, where the normal approximation is not);
- :func:`mcnemar`: the exact McNemar test of two arms run on the same worlds: of the worlds
  where exactly one arm succeeded, does one arm win more often than chance (a fair coin)
  would make it? Its p-value is two-sided;
- :func:`paired_difference`: the difference of the two success rates on the same worlds,
  with its 95 % interval (the Wald interval of a paired difference).
"""

from __future__ import annotations

import math

__all__ = ["Z95", "mcnemar", "paired_difference", "wilson"]

Z95 = 1.959963984540054


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The 95 % (by default) Wilson interval of ``successes`` out of ``n``.

    ``(0, 1)`` for no runs.
    """
    if n <= 0:
        return 0.0, 1.0
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, min(p, centre - half)), min(1.0, max(p, centre + half))


def _binom_cdf(k: int, n: int) -> float:
    """P(X <= k) for X ~ Binomial(n, 1/2), exactly (as a float)."""
    total: int = sum(math.comb(n, i) for i in range(k + 1))
    return total / (1 << n)


def mcnemar(only_a: int, only_b: int) -> float:
    """The two-sided exact p-value of McNemar's test.

    ``only_a`` worlds where arm A alone succeeded, ``only_b`` where B alone did. 1.0 when
    they never disagree.
    """
    n = only_a + only_b
    if n == 0:
        return 1.0
    return min(1.0, 2 * _binom_cdf(min(only_a, only_b), n))


def paired_difference(only_a: int, only_b: int, n: int,
                      z: float = Z95) -> tuple[float, float, float]:
    """``(B's rate - A's rate, low, high)`` over ``n`` worlds run by both arms.

    ``low`` and ``high`` bound the 95 % interval of the difference.
    """
    if n <= 0:
        return 0.0, -1.0, 1.0
    d = (only_b - only_a) / n
    var = ((only_a + only_b) - (only_b - only_a) ** 2 / n) / (n * n)
    half = z * math.sqrt(max(var, 0.0))
    return d, max(-1.0, d - half), min(1.0, d + half)
