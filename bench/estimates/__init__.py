"""Slosh estimates from what was measured: formula 38 as printed, the two-point slope, and all
side by side."""
