"""Measurements and reference solutions: exact Riemann and Sedov solutions, granular run-out."""
