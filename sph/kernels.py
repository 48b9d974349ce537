"""SPH smoothing kernels in 1, 2 and 3 dimensions.

Both kernels have compact support ``2h`` (``q = r/h < 2``), so the neighbour search and the
smoothing-length convention are the same whichever is chosen.

* Cubic B-spline (M4; Monaghan & Lattanzio 1985, Monaghan 1992 eq. 2.6):
  ``W = sigma_d / h^d * f(q)``, ``f = 1 - 3/2 q^2 + 3/4 q^3`` (0 <= q < 1),
  ``f = 1/4 (2 - q)^3`` (1 <= q < 2), with ``sigma_1 = 2/3``, ``sigma_2 = 10/(7 pi)``,
  ``sigma_3 = 1/pi``.
* Wendland C2 (Wendland 1995; Dehnen & Aly 2012, MNRAS 425, 1068, Table 1), written with
  ``s = q/2 = r/H``, ``H = 2h``: 1D ``W = 5/(4H) (1-s)^3 (1+3s)``; 2D and 3D
  ``W = sigma/H^d (1-s)^4 (1+4s)`` with ``sigma_2 = 7/pi``, ``sigma_3 = 21/(2 pi)``.
  Wendland kernels do not suffer the pairing instability at large neighbour numbers.

Every function is compiled with ``cache=True`` and dispatches on the integer kernel code,
so a scene's choice never triggers a recompile.
"""
from __future__ import annotations

import itertools
import math

import numpy as np
from numba import njit

CUBIC_SPLINE = 0
WENDLAND_C2 = 1

#: LLVM fast-math flags for the pair loops: reassociation (lets LLVM vectorise the
#: neighbour sums), contraction into FMAs, reciprocals and the sign of zero. Deliberately
#: not 'nnan'/'ninf'/'afn': a NaN or inf must propagate to the stability checks of
#: :mod:`sph.diagnostics`, and sqrt stays exact. Results change at round-off only.
PAIR_LOOP_FASTMATH = {"reassoc", "contract", "arcp", "nsz"}
KERNELS = {"cubic_spline": CUBIC_SPLINE, "wendland_c2": WENDLAND_C2}

#: support radius in units of h (both kernels)
SUPPORT = 2.0

# Normalisation constants, indexed [kernel, dim]; Wendland constants refer to H = 2h.
_SIGMA = np.array([
    [0.0, 2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi],
    [0.0, 5.0 / 4.0, 7.0 / math.pi, 21.0 / (2.0 * math.pi)],
])

#: Default smoothing-length factor eta in h = eta (m / rho)^(1/dim), per kernel: chosen so
#: that the mean neighbour number inside 2h is about 5 (1D), 18 (2D) and 58 (3D) for the
#: cubic spline (eta = 1.2) and about 6, 26 and 102 for Wendland C2 (eta = 1.45), in the
#: ranges recommended by Dehnen & Aly (2012) for each kernel.
DEFAULT_ETA = {CUBIC_SPLINE: 1.2, WENDLAND_C2: 1.45}


def expected_neighbours(kernel: int, dim: int, eta: float) -> float:
    """Mean number of neighbours inside the support 2h for a uniform distribution."""
    radius = SUPPORT * eta
    if dim == 1:
        return 2.0 * radius
    if dim == 2:
        return math.pi * radius**2
    return 4.0 / 3.0 * math.pi * radius**3


def per_kernel(make_loop, n_flags=0, **jit_options):
    """Compile a pair loop once per kernel (and per boolean switch), as constants.

    ``make_loop(kernel_code, *flags)`` returns the Python function of the loop, which refers
    to ``kernel_code`` (and the ``n_flags`` booleans) as closure constants; each variant is
    compiled lazily, on its first call, and cached on disk as ``<name>_<kernel>[_on|_off..]``.
    Returns ``dispatch(kernel, *flags, *args)``, which calls the scene's variant. A constant
    kernel lets LLVM drop the switch from the inner loop and vectorise it (measured: the
    density loop 1.4x faster than with the kernel as a runtime argument); a constant switch
    removes a whole optional term (artificial stress) from the loops of scenes without it.
    The dimension stays a runtime argument (a loop-invariant select).
    """
    compiled = {}
    for name, code in KERNELS.items():
        for flags in itertools.product((False, True), repeat=n_flags):
            func = make_loop(code, *flags)
            suffix = "".join("_on" if f else "_off" for f in flags)
            func.__name__ = func.__qualname__ = f"{func.__name__}_{name}{suffix}"
            compiled[(code,) + flags] = njit(cache=True, **jit_options)(func)

    def dispatch(kernel, *args):
        key = (kernel,) + tuple(bool(a) for a in args[:n_flags])
        return compiled[key](*args[n_flags:])

    dispatch.__name__ = make_loop.__name__.replace("_make_", "")
    dispatch.__doc__ = make_loop.__doc__
    dispatch.compiled = compiled
    return dispatch


@njit(cache=True, inline="always")
def _h_pow(h, dim):
    if dim == 3:
        return h * h * h
    if dim == 2:
        return h * h
    return h


@njit(cache=True, inline="always")
def kernel_value(kernel, dim, r, h):
    """W(r, h) in 1/m^dim."""
    if kernel == CUBIC_SPLINE:
        q = r / h
        norm = _SIGMA[0, dim] / _h_pow(h, dim)
        if q < 1.0:
            return norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        if q < 2.0:
            t = 2.0 - q
            return norm * 0.25 * t * t * t
        return 0.0
    big_h = 2.0 * h
    s = r / big_h
    if s >= 1.0:
        return 0.0
    t = 1.0 - s
    norm = _SIGMA[1, dim] / _h_pow(big_h, dim)
    if dim == 1:
        return norm * t * t * t * (1.0 + 3.0 * s)
    return norm * t * t * t * t * (1.0 + 4.0 * s)


@njit(cache=True, inline="always")
def kernel_derivative(kernel, dim, r, h):
    """dW/dr (r, h) in 1/m^(dim+1); the gradient is dW/dr * (x_i - x_j) / r."""
    if kernel == CUBIC_SPLINE:
        q = r / h
        norm = _SIGMA[0, dim] / (_h_pow(h, dim) * h)
        if q < 1.0:
            return norm * (-3.0 * q + 2.25 * q * q)
        if q < 2.0:
            t = 2.0 - q
            return -norm * 0.75 * t * t
        return 0.0
    big_h = 2.0 * h
    s = r / big_h
    if s >= 1.0:
        return 0.0
    t = 1.0 - s
    norm = _SIGMA[1, dim] / (_h_pow(big_h, dim) * big_h)
    if dim == 1:
        # d/ds [(1-s)^3 (1+3s)] = -12 s (1-s)^2
        return -norm * 12.0 * s * t * t
    # d/ds [(1-s)^4 (1+4s)] = -20 s (1-s)^3
    return -norm * 20.0 * s * t * t * t


@njit(cache=True, inline="always")
def kernel_gradient_factor(kernel, dim, r, inv_h):
    """F = (dW/dr) / r in 1/m^(dim+2), from 1/h: grad_i W_ij = F (x_i - x_j).

    The hot loops call this instead of ``kernel_derivative(...) / r``: with 1/h computed
    once per pair it costs no further division inside the kernel, it stays finite at r = 0
    (coincident particles), where (dW/dr)/r has a finite limit for both kernels, and it is
    written without branches on q (``max`` and a select), so the pair loops vectorise.
    """
    if kernel == CUBIC_SPLINE:
        q = r * inv_h
        norm = _SIGMA[0, dim] * _h_pow(inv_h, dim) * inv_h * inv_h
        t = max(2.0 - q, 0.0)
        # inner piece (-3 q + 9/4 q^2) / q; outer -3/4 (2 - q)^2 / q (zero beyond q = 2)
        inner = -3.0 + 2.25 * q
        outer = -0.75 * t * t / max(q, 1.0)
        return norm * (inner if q < 1.0 else outer)
    inv_big_h = 0.5 * inv_h
    t = max(1.0 - r * inv_big_h, 0.0)
    norm = _SIGMA[1, dim] * _h_pow(inv_big_h, dim) * inv_big_h * inv_big_h
    if dim == 1:
        return -norm * 12.0 * t * t
    return -norm * 20.0 * t * t * t


@njit(cache=True, inline="always")
def kernel_value_and_gradient_factor(kernel, dim, r, inv_h):
    """(W, F) with F = (dW/dr) / r, sharing the work of the two (see
    :func:`kernel_gradient_factor`). The cubic spline is written as
    f(q) = (2 - q)_+^3 / 4 - (1 - q)_+^3, which equals the two-piece form."""
    if kernel == CUBIC_SPLINE:
        q = r * inv_h
        norm = _SIGMA[0, dim] * _h_pow(inv_h, dim)
        t = max(2.0 - q, 0.0)
        s = max(1.0 - q, 0.0)
        inner = -3.0 + 2.25 * q
        outer = -0.75 * t * t / max(q, 1.0)
        return (norm * (0.25 * t * t * t - s * s * s),
                norm * inv_h * inv_h * (inner if q < 1.0 else outer))
    inv_big_h = 0.5 * inv_h
    s = r * inv_big_h
    t = max(1.0 - s, 0.0)
    norm = _SIGMA[1, dim] * _h_pow(inv_big_h, dim)
    if dim == 1:
        return norm * t * t * t * (1.0 + 3.0 * s), -norm * inv_big_h * inv_big_h * 12.0 * t * t
    return (norm * t * t * t * t * (1.0 + 4.0 * s),
            -norm * inv_big_h * inv_big_h * 20.0 * t * t * t)


@njit(cache=True)
def kernel_values(kernel, dim, r, h):
    """Vectorised W for tests and plots."""
    out = np.empty(r.shape[0])
    for i in range(r.shape[0]):
        out[i] = kernel_value(kernel, dim, r[i], h)
    return out


@njit(cache=True)
def kernel_derivatives(kernel, dim, r, h):
    """Vectorised dW/dr for tests and plots."""
    out = np.empty(r.shape[0])
    for i in range(r.shape[0]):
        out[i] = kernel_derivative(kernel, dim, r[i], h)
    return out


@njit(cache=True)
def kernel_fused_values(kernel, dim, r, h):
    """Vectorised (W, F, F alone) of the fused hot-loop forms, for tests."""
    n = r.shape[0]
    w = np.empty(n)
    f = np.empty(n)
    f_alone = np.empty(n)
    inv_h = 1.0 / h
    for i in range(n):
        w[i], f[i] = kernel_value_and_gradient_factor(kernel, dim, r[i], inv_h)
        f_alone[i] = kernel_gradient_factor(kernel, dim, r[i], inv_h)
    return w, f, f_alone
