"""Comparison of capture variants (unoptimized, resolved rate, multi-layer, ...): metrics,
verdict, figures, the HTML report, and the benchmark over generated capture problems.

Modules: ``run`` (compare, Comparison, the variants), ``metrics``, ``verdict``, ``plots``,
``output``, ``report``, ``capture_bench`` (``freefloat bench capture``).
"""

from __future__ import annotations

from freefloat.compare.run import ALL, BASELINE, CANDIDATE, VARIANTS, Comparison, Variant, VariantRun, compare, parse_variants

__all__ = ["ALL", "BASELINE", "CANDIDATE", "VARIANTS", "Comparison", "Variant", "VariantRun", "compare", "parse_variants"]
