"""Physical constants of the hydrocode: one home each, everything else imports them.

``GRAVITATIONAL_CONSTANT`` is SciPy's ``scipy.constants.G``, the CODATA 2018 recommended
value 6.67430e-11 m^3 kg^-1 s^-2 (Tiesinga et al. 2021, Rev. Mod. Phys. 93, 025010), the
value ``handoff`` and ``reaccumulation`` take from the same source.
"""
from __future__ import annotations

from scipy.constants import G as GRAVITATIONAL_CONSTANT

__all__ = ["GRAVITATIONAL_CONSTANT"]
