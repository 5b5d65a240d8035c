"""The float64 ``log1p`` and ``exp`` of the compiled kernel's specular factor, branch-free.

Defines
-------
log1p_block, exp_block
    ``out[:b] = log1p(x[:b])`` and ``out[:b] = exp(y[:b])`` on blocks, written so that numba
    runs them on SIMD lanes (plain Python functions: :mod:`lightmodel.kernel` compiles them
    inline; they also run, slowly, as they are).

Within 3 ulp of float64's correctly rounded values (2.1 for ``log1p`` where LLVM fuses
multiply-adds for the host CPU); tested in ``tests/test_kernel_paths.py``.

Examples
--------
>>> import numpy as np
>>> x, out, e = np.array([-0.5, 0.0]), np.empty(2), np.empty(2)
>>> log1p_block(x, out, e, 2)
>>> bool(np.allclose(out, np.log1p(x), rtol=1e-15, atol=0))
True
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["log1p_block", "exp_block"]

# Constants of the float64 log1p and exp the specular factor uses (see _make_kernel).
LN2_HI = 6.93147180369123816490e-01  # ln 2 split: LN2_HI·k is exact for |k| < 2^20
LN2_LO = 1.90821492927058770002e-10
INV_LN2 = 1.4426950408889634
SQRT2 = 1.4142135623730951
MAGIC = 6755399441055744.0  # 1.5·2^52: adding it rounds to an integer kept in the low mantissa bits
MAGIC_BITS = int(np.float64(MAGIC).view(np.int64))
LOGC = tuple(2.0 / (2 * k + 1) for k in range(12))  # log m = 2·atanh(s) = Σ 2 s^(2k+1)/(2k+1)
EXPC = tuple(1.0 / math.factorial(k) for k in range(14))  # exp r = Σ r^k/k!


def log1p_block(x: np.ndarray, out: np.ndarray, e_out: np.ndarray, b: int) -> None:
    """``out[:b] = log1p(x[:b])`` for float64 x in (-1, 0]: branch-free, so it runs on SIMD lanes.

    u = 1 + x, split into 2^e·m with m in [√½, √2) through its bits; log m = 2·atanh(s),
    s = (m − 1)/(m + 1), summed to 2^-53; ``− c/u`` with c = (u − 1) − x restores what rounding
    1 + x lost (Goldberg's correction), so small x keep their relative accuracy.
    """
    ub = out.view(np.int64)
    for i in range(b):
        u = 1.0 + x[i]
        out[i] = u
    for i in range(b):
        bits = ub[i]
        e_out[i] = np.float64((bits >> 52) - 1023)
        ub[i] = (bits & 0x000FFFFFFFFFFFFF) | 0x3FF0000000000000
    for i in range(b):
        m = out[i]
        big = m > SQRT2
        m = m * 0.5 if big else m
        e = e_out[i] + (1.0 if big else 0.0)
        s_ = (m - 1.0) / (m + 1.0)
        z = s_ * s_
        p = LOGC[11]
        p = p * z + LOGC[10]
        p = p * z + LOGC[9]
        p = p * z + LOGC[8]
        p = p * z + LOGC[7]
        p = p * z + LOGC[6]
        p = p * z + LOGC[5]
        p = p * z + LOGC[4]
        p = p * z + LOGC[3]
        p = p * z + LOGC[2]
        p = p * z + LOGC[1]
        p = p * z + LOGC[0]
        u = 1.0 + x[i]
        c = (u - 1.0) - x[i]
        out[i] = e * LN2_HI + (s_ * p + e * LN2_LO) - c / u


def exp_block(y: np.ndarray, out: np.ndarray, kb: np.ndarray, b: int) -> None:
    """``out[:b] = exp(y[:b])`` for float64 y <= 0 (0 below -700), branch-free.

    y = k·ln2 + r with |r| <= ln2/2 (k rounded through the 1.5·2^52 trick, so it is read
    from the bits without a conversion), exp r by its Taylor series to r^13 (below 2^-53),
    then 2^k added to the exponent bits.
    """
    ob = out.view(np.int64)
    kbits = kb.view(np.int64)
    for i in range(b):
        v = max(y[i], -700.0)
        t = v * INV_LN2 + MAGIC
        kb[i] = t
        k_ = t - MAGIC
        r = (v - k_ * LN2_HI) - k_ * LN2_LO
        p = EXPC[13]
        p = p * r + EXPC[12]
        p = p * r + EXPC[11]
        p = p * r + EXPC[10]
        p = p * r + EXPC[9]
        p = p * r + EXPC[8]
        p = p * r + EXPC[7]
        p = p * r + EXPC[6]
        p = p * r + EXPC[5]
        p = p * r + EXPC[4]
        p = p * r + EXPC[3]
        p = p * r + EXPC[2]
        p = p * r + EXPC[1]
        p = p * r + EXPC[0]
        out[i] = p
    for i in range(b):
        ob[i] = ob[i] + ((kbits[i] - MAGIC_BITS) << 52)
    for i in range(b):
        out[i] = out[i] if y[i] > -700.0 else 0.0
