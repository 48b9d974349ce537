"""Tensile damage: the Grady-Kipp model with Weibull flaws (:mod:`.grady_kipp`) and its
simulation hook (:mod:`.process`)."""
