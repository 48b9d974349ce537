"""A time-dependent artificial viscosity: each particle's own alpha (Morris & Monaghan 1997).

A constant alpha dissipates wherever particles approach each other, in a shock or not: in
the slow convergent flow behind a shock, in the re-accreting debris of a collision, in the
oscillations of a self-gravitating body. Morris & Monaghan (1997, J. Comput. Phys. 136, 41)
give every particle its own alpha_i, raised by compression and relaxing to a floor
elsewhere::

    d alpha_i / dt = - (alpha_i - alpha_min) / tau_i + S_i
    tau_i          = h_i / (ell c_i)                       (decay over ~1/ell sound crossings of h)
    S_i            = max(- div v_i, 0) (alpha_max - alpha_i)

The source's factor (alpha_max - alpha_i) is Rosswog et al.'s (2000, A&A 360, 171) form
of the Morris & Monaghan source: it keeps alpha_i below alpha_max however strong the
compression. c_i is the speed the viscosity itself uses (the sound speed for fluids, the
longitudinal speed for solids) and div v_i the SPH estimate of the density pass.

The pair viscosity of :mod:`sph.scheme.artificial_viscosity` then uses alpha_ij =
(alpha_i f_i + alpha_j f_j) / 2 and beta_ij = (beta / alpha) alpha_ij, f the Balsara
factor where it is on: the force passes multiply each particle's Balsara factor by
alpha_i / alpha. With ``alpha_max`` = the scene's ``artificial_viscosity.alpha`` (the
default), a shock sees the viscosity of the constant-alpha scheme once alpha_i has risen,
and only the flow away from shocks gets less: the switch changes where the scheme
dissipates, not how much a resolved shock gets.

Defaults: alpha_min = 0.1 and ell = 0.2 are the floor and the largest decay constant of
the range Morris & Monaghan (1997) used (a floor keeps some viscosity against particle
disorder; the largest ell gives the shortest memory, 5 h/c). A particle starts at
alpha_max (unless its snapshot carries alpha): an initial discontinuity (a shock tube)
needs the full viscosity from the first step, and the floor is reached within a few tau
where nothing is compressed.

alpha_i is an evolved particle field (``viscosity_alpha``) like u: integrated by the
same kick-drift-kick (and the individual steps), written to snapshots and checkpoints, and
clipped to [alpha_min, alpha_max] after each update.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

#: defaults of the scene keys artificial_viscosity.alpha_min and .decay (sph.scene.DEFAULTS)
DEFAULT_ALPHA_MIN = 0.1
DEFAULT_DECAY = 0.2


@njit(cache=True, parallel=True)
def alpha_rates(alpha, divergence, signal_speed, smoothing_length, alpha_min, alpha_max,
                decay, rate_out):
    """d alpha_i / dt (1/s) of every particle (Morris & Monaghan 1997 with the source of
    Rosswog et al. 2000)."""
    for i in prange(alpha.shape[0]):
        a = alpha[i]
        relax = -(a - alpha_min) * decay * signal_speed[i] / smoothing_length[i]
        source = max(-divergence[i], 0.0) * (alpha_max - a)
        rate_out[i] = relax + source


@njit(cache=True)
def clip_alpha(alpha, alpha_min, alpha_max):
    for i in range(alpha.shape[0]):
        if alpha[i] < alpha_min:
            alpha[i] = alpha_min
        elif alpha[i] > alpha_max:
            alpha[i] = alpha_max


def steady_alpha(divergence, signal_speed, smoothing_length, alpha_min, alpha_max, decay):
    """The fixed point of d alpha/dt under a constant compression (div v < 0): the value a
    particle settles at, (alpha_min / tau + D alpha_max) / (1 / tau + D), D = max(-div v, 0)."""
    inv_tau = decay * signal_speed / smoothing_length
    d = max(-divergence, 0.0)
    return (alpha_min * inv_tau + d * alpha_max) / (inv_tau + d)


class ViscositySwitch:
    """The Morris & Monaghan (1997) switch as a process: alpha_i evolved and clipped."""

    name = "viscosity_switch"

    def __init__(self, scene: dict):
        av = scene["artificial_viscosity"]
        self.alpha_max = float(av["alpha"])
        self.alpha_min = float(av["alpha_min"])
        self.decay = float(av["decay"])

    def setup(self, sim):
        p = sim.particles
        if not p.has("viscosity_alpha"):
            p.add_field("viscosity_alpha")
            p.viscosity_alpha[:] = self.alpha_max
        clip_alpha(p.viscosity_alpha, self.alpha_min, self.alpha_max)
        sim.register("viscosity_alpha_rate", np.zeros(p.n))
        sim._refresh_aliases()
        sim.use_switch = True

    def evolved(self, sim):
        return [("viscosity_alpha", "viscosity_alpha_rate")]

    def _speed(self, sim):
        # the speed the pair viscosity uses: the longitudinal one where the solid scheme
        # set it, the EOS sound speed otherwise
        return sim.arrays.get("longitudinal_speed", sim.particles.sound_speed)

    def add_rates(self, sim):
        p = sim.particles
        alpha_rates(p.viscosity_alpha, sim.divergence, self._speed(sim), p.smoothing_length,
                    self.alpha_min, self.alpha_max, self.decay,
                    sim.arrays["viscosity_alpha_rate"])

    def constrain(self, sim):
        clip_alpha(sim.particles.viscosity_alpha, self.alpha_min, self.alpha_max)
