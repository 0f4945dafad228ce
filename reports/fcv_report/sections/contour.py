"""Contour rendering: drawn by the same shear-warp variants as two-level rendering, so the same
section (azimuth regimes marked)."""
from .twolevel import render  # noqa: F401
