"""Strength: yield models and the plastic return (:mod:`.yield_strength`, Jutzi 2015 eqs. 3-9)."""
