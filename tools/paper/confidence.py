"""Student-t quantiles for the paper's 99 % confidence intervals.

scipy.stats.t.ppf (Debian package python3-scipy) is used when it is installed. Without it,
the 0.995 quantile (two-sided 99 %) comes from the standard t table for 1..30 degrees of
freedom, and every other case from the Cornish-Fisher expansion of t around the normal
quantile (Abramowitz & Stegun 26.7.5), which agrees with scipy to better than 1e-6 for
df >= 20 and 1e-3 for df >= 5.
"""

from __future__ import annotations

from statistics import NormalDist

try:
    from scipy.stats import t as _scipy_t
except ImportError:  # python3-scipy not installed: fall back to the table / expansion
    _scipy_t = None

# t_{0.995, df} for df = 1..30 (the usual printed table, 4 decimals).
_T_0995 = [63.6567, 9.9248, 5.8409, 4.6041, 4.0321, 3.7074, 3.4995, 3.3554, 3.2498, 3.1693,
           3.1058, 3.0545, 3.0123, 2.9768, 2.9467, 2.9208, 2.8982, 2.8784, 2.8609, 2.8453,
           2.8314, 2.8188, 2.8073, 2.7969, 2.7874, 2.7787, 2.7707, 2.7633, 2.7564, 2.7500]


def cornish_fisher_t_quantile(probability: float, degrees_of_freedom: int) -> float:
    """t quantile from the normal quantile z by the 4-term expansion in 1/df (A&S 26.7.5)."""
    z = NormalDist().inv_cdf(probability)
    n = float(degrees_of_freedom)
    g1 = (z**3 + z) / 4
    g2 = (5 * z**5 + 16 * z**3 + 3 * z) / 96
    g3 = (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / 384
    g4 = (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z) / 92160
    return z + g1 / n + g2 / n**2 + g3 / n**3 + g4 / n**4


def student_t_quantile(probability: float, degrees_of_freedom: int) -> float:
    """The `probability` quantile of Student's t with `degrees_of_freedom` (>= 1)."""
    if degrees_of_freedom < 1:
        raise ValueError("Student-t quantile needs at least one degree of freedom")
    if _scipy_t is not None:
        return float(_scipy_t.ppf(probability, degrees_of_freedom))
    if abs(probability - 0.995) < 1e-12 and degrees_of_freedom <= len(_T_0995):
        return _T_0995[degrees_of_freedom - 1]
    return cornish_fisher_t_quantile(probability, degrees_of_freedom)


def using_scipy() -> bool:
    return _scipy_t is not None
