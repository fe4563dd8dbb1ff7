"""The Stimson & Jeffery (1926) drag of two equal spheres translating along their line of
centres, summed with mpmath: the exact reference of tests/test_cluster_hydrodynamics.py and
of benchmarks/make_chain_drag.py's validation (one copy for both; plain mpmath, nothing from
claysed)."""

from __future__ import annotations

import mpmath as mp


def stimson_jeffery(alpha: float) -> float:
    """Drag per sphere over 6 pi mu a of two equal spheres moving along their line of
    centres, centres 2 a cosh(alpha) apart (Stimson & Jeffery 1926, Eq. 36)."""
    mp.mp.dps = 30
    alpha = mp.mpf(alpha)

    def term(n):
        num = 4 * mp.sinh((n + 0.5) * alpha) ** 2 - (2 * n + 1) ** 2 * mp.sinh(alpha) ** 2
        den = 2 * mp.sinh((2 * n + 1) * alpha) + (2 * n + 1) * mp.sinh(2 * alpha)
        return n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * (1 - num / den)

    return float(4 / mp.mpf(3) * mp.sinh(alpha) * mp.nsum(term, [1, mp.inf]))
