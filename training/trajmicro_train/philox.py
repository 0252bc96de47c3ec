"""The C++ side's counter-based normals in numpy, bit for bit (core/include/trajmicro/rng.hpp and
sampling.hpp): Philox4x32-10 blocks, 24-bit uniforms, and Box-Muller with the float32 operation
sequence of kernels/src/det_math.cpp's log and sincos_turns (every operation an IEEE float32
one, no fused multiply-add, as the C++ is built with -ffp-contract=off).

UniEdge's placeholder (docs/models.md: a fresh standard-normal (N, 128) draw at every forward) is
drawn from here, keyed by (seed; window, agent, PLACEHOLDER_TAG | forward, channel pair), so the
generated code and the goldens hold the very same draw. Sample draws use step numbers 0..11 in
the third counter word: the tag's top bit keeps the two apart.
"""
from __future__ import annotations

import numpy as np

PLACEHOLDER_TAG = 0x80000000

_MUL0, _MUL1 = np.uint64(0xD2511F53), np.uint64(0xCD9E8D57)
_WEYL0, _WEYL1 = 0x9E3779B9, 0xBB67AE85
_LOW32 = np.uint64(0xFFFFFFFF)
f32 = np.float32


def philox4x32_10(counter: np.ndarray, seed: int) -> np.ndarray:
    """counter (..., 4) uint32 -> (..., 4) uint32 blocks, key = (seed low 32 bits, high 32 bits)."""
    c = [counter[..., i].astype(np.uint64) for i in range(4)]
    key0, key1 = seed & 0xFFFFFFFF, (seed >> 32) & 0xFFFFFFFF
    for _ in range(10):
        p0 = _MUL0 * c[0]
        p1 = _MUL1 * c[2]
        hi0, lo0 = p0 >> np.uint64(32), p0 & _LOW32
        hi1, lo1 = p1 >> np.uint64(32), p1 & _LOW32
        c = [hi1 ^ c[1] ^ np.uint64(key0), lo1, hi0 ^ c[3] ^ np.uint64(key1), lo0]
        key0 = (key0 + _WEYL0) & 0xFFFFFFFF
        key1 = (key1 + _WEYL1) & 0xFFFFFFFF
    return np.stack(c, axis=-1).astype(np.uint32)


def uniform_oc(bits: np.ndarray) -> np.ndarray:
    return ((bits >> np.uint32(8)) + np.uint32(1)).astype(f32) * f32(5.9604644775390625e-08)


def uniform_co(bits: np.ndarray) -> np.ndarray:
    return (bits >> np.uint32(8)).astype(f32) * f32(5.9604644775390625e-08)


def _bits(x: np.ndarray) -> np.ndarray:
    return x.view(np.uint32)


def _float(b: np.ndarray) -> np.ndarray:
    return b.astype(np.uint32).view(f32)


_LN2_HI = f32(0.693145751953125)
_LN2_LO = f32(1.428606765330187e-06)


def det_log(x: np.ndarray) -> np.ndarray:
    """det::log for positive normal float32 x (the uniforms in (0, 1]): same operations, same order."""
    x = np.asarray(x, dtype=f32)
    b = _bits(x)
    e = ((b >> np.uint32(23)) & np.uint32(0xFF)).astype(np.int32) - 127
    m = _float((b & np.uint32(0x007FFFFF)) | np.uint32(0x3F800000))
    big = m > f32(1.41421353816986083984375)
    m = np.where(big, m * f32(0.5), m)
    e = e + big.astype(np.int32)
    f = m - f32(1.0)
    s = f / (f32(2.0) + f)
    s2 = s * s
    p = np.full_like(s, f32(1.0) / f32(13.0))
    for d in (11.0, 9.0, 7.0, 5.0, 3.0):
        p = p * s2 + f32(1.0) / f32(d)
    two_s = s + s
    log_m = two_s + (two_s * s2) * p
    ef = e.astype(f32)
    return np.where(e == 0, log_m, ef * _LN2_HI + (ef * _LN2_LO + log_m))


_LOG2E = f32(1.44269502162933349609375)
# exp_reduced's Horner coefficients after 1/5040: 1/720, 1/120, 1/24, 1/6 (float32 quotients, as the
# C++'s 1.0f / 720.0f), then 0.5, 1, 1 (exact).
_EXP_COEFFICIENTS = tuple(f32(1.0) / f32(d) for d in (720.0, 120.0, 24.0, 6.0)) + (f32(0.5), f32(1.0), f32(1.0))


def _pow2(k: np.ndarray) -> np.ndarray:
    return _float((k.astype(np.int64) + 127).astype(np.uint32) << np.uint32(23))


def det_exp(x: np.ndarray) -> np.ndarray:
    """det::exp (kernels/src/det_math.cpp) for float32 x without NaN: the same reduction,
    polynomial and scaling, every operation float32."""
    x = np.asarray(x, dtype=f32)
    big, tiny = x > f32(88.72283935546875), x < f32(-103.97208404541015625)
    x = np.where(big | tiny, f32(0.0), x)
    kf = x * _LOG2E
    k = (kf + np.where(kf >= 0, f32(0.5), f32(-0.5))).astype(np.int32)
    kk = k.astype(f32)
    r = (x - kk * _LN2_HI) - kk * _LN2_LO
    p = np.full_like(r, f32(1.0) / f32(5040.0))
    for c in _EXP_COEFFICIENTS:
        p = p * r + c
    high = (p * _pow2(np.full_like(k, 127))) * _pow2(np.clip(k - 127, -126, 127))
    low = (p * _pow2(np.clip(k + 100, -126, 127))) * _pow2(np.full_like(k, -100))
    mid = p * _pow2(np.clip(k, -126, 127))
    out = np.where(k > 127, high, np.where(k < -126, low, mid))
    return np.where(big, f32(np.inf), np.where(tiny, f32(0.0), out)).astype(f32)


def _round_small(v: np.ndarray) -> np.ndarray:
    shifter = f32(12582912.0)
    return (v + shifter) - shifter


def det_sincos_turns(t: np.ndarray):
    """det::sincos_turns for t in [0, 1) (the uniforms): (sin 2 pi t, cos 2 pi t)."""
    t = np.asarray(t, dtype=f32)
    r = t - _round_small(t)
    q = _round_small(r * f32(4.0))
    x = (r - q * f32(0.25)) * f32(6.28318548202514648438)
    x2 = x * x
    p = np.full_like(x, f32(1.0) / f32(362880.0))
    p = p * x2 - f32(1.0) / f32(5040.0)
    p = p * x2 + f32(1.0) / f32(120.0)
    p = p * x2 - f32(1.0) / f32(6.0)
    s = x + (x * x2) * p
    p = np.full_like(x, f32(-1.0) / f32(3628800.0))
    p = p * x2 + f32(1.0) / f32(40320.0)
    p = p * x2 - f32(1.0) / f32(720.0)
    p = p * x2 + f32(1.0) / f32(24.0)
    p = p * x2 - f32(0.5)
    c = f32(1.0) + x2 * p
    quadrant = q.astype(np.int32) & 3
    sin = np.select([quadrant == 0, quadrant == 1, quadrant == 2], [s, c, -s], -c)
    cos = np.select([quadrant == 0, quadrant == 1, quadrant == 2], [c, -s, -c], s)
    return sin, cos


def standard_normal_pairs(blocks: np.ndarray):
    """(..., 4) blocks -> (z0, z1), sampling.hpp's standard_normal_pair."""
    radius = np.sqrt(f32(-2.0) * det_log(uniform_oc(blocks[..., 0])))
    sin, cos = det_sincos_turns(uniform_co(blocks[..., 1]))
    return radius * cos, radius * sin


def placeholder(seed: int, window: int, num_agents: int, forward: int = 0, width: int = 128) -> np.ndarray:
    """(num_agents, width) float32 standard normals: channels 2j, 2j+1 of agent i are z0, z1 of the
    block at counter (window, i, PLACEHOLDER_TAG | forward, j)."""
    counter = np.zeros((num_agents, width // 2, 4), dtype=np.uint32)
    counter[..., 0] = window
    counter[..., 1] = np.arange(num_agents, dtype=np.uint32)[:, None]
    counter[..., 2] = PLACEHOLDER_TAG | forward
    counter[..., 3] = np.arange(width // 2, dtype=np.uint32)[None, :]
    z0, z1 = standard_normal_pairs(philox4x32_10(counter, seed))
    return np.stack([z0, z1], axis=-1).reshape(num_agents, width)
