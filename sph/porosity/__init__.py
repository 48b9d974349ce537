"""Porosity: the P-alpha model (:mod:`.p_alpha`) and its simulation hook (:mod:`.process`)."""
