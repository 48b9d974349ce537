"""Small numerical helpers for the pair loops.

``float_bits`` / ``bits_float`` reinterpret a float64 as int64 and back (no conversion).
For non-negative floats the integer order equals the float order (IEEE 754 is sign-
magnitude with a biased exponent), so a running maximum of non-negative quantities (the
pair signal speed) can be taken on the integers. LLVM vectorises an integer max reduction,
but not a floating-point one unless NaNs are ruled out (fast-math 'nnan', which we do not
allow in the pair loops): measured 1.6x on the fluid force loop. A NaN (positive, exponent
all ones) compares above +inf, so it still wins the maximum and reaches the time-step
check instead of being dropped.
"""
from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.extending import intrinsic


@intrinsic
def float_bits(typingctx, x):
    """The int64 with the same 64 bits as the float64 ``x``."""
    if x != types.float64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def bits_float(typingctx, b):
    """The float64 with the same 64 bits as the int64 ``b``."""
    if b != types.int64:
        return None

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen
