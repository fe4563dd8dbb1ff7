"""Counter-based random numbers: Philox4x64-10 (Salmon et al. 2011, Random123).

A draw is a pure function of (key, counter): the Brownian integrator keys it by the run's
seed and counts (step, cluster label, purpose), so any chunking, thread count or
checkpoint/resume draws the same numbers.  The block function is bit-for-bit
``numpy.random.Philox`` (tests/test_brownian.py).  Normals come from the ziggurat method
(Marsaglia & Tsang 2000, 256 layers; the layout of Doornik 2005 and numpy's legacy
generator), one normal per 64-bit word: 99 % of the words give their normal from one
multiply and one comparison.  A word that falls in a wedge or in the tail draws what it
needs from further blocks of the same key, counted in the fourth counter word (1, 2, ...),
so every normal is still a pure function of (seed, step, index, stream).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

_M0 = np.uint64(0xD2E7470EE14C6C93)
_M1 = np.uint64(0xCA5A826395121157)
_W0 = np.uint64(0x9E3779B97F4A7C15)
_W1 = np.uint64(0xBB67AE8584CAA73B)
_S11 = np.uint64(11)

# purposes: the third counter word, so that different uses never share a block
STREAM_MOTION = 0  # translational noise: one block serves clusters 2k and 2k + 1
STREAM_DECISION = 1  # the uniforms of a pair's barrier decision
STREAM_ROTATION = 2  # rotational noise of a multi-particle cluster
STREAM_LUBRICATION = 3  # the Brownian force of a lubricated pair's dashpot (hydro.lubricate_kicks)


@intrinsic
def _mulhilo(typingctx, a, b):
    """(high, low) 64-bit words of the 128-bit product a * b (uint64): one widening
    multiply in LLVM's i128, the instruction Philox4x64 was designed around (emulating it
    with four 32-bit products made the block ~3x slower; the bits are the same)."""
    if a != types.uint64 or b != types.uint64:
        return None
    signature = types.UniTuple(types.uint64, 2)(types.uint64, types.uint64)

    def codegen(context, builder, sig, args):
        wide = ir.IntType(128)
        product = builder.mul(builder.zext(args[0], wide), builder.zext(args[1], wide))
        high = builder.trunc(builder.lshr(product, ir.Constant(wide, 64)), ir.IntType(64))
        low = builder.trunc(product, ir.IntType(64))
        return context.make_tuple(builder, sig.return_type, (high, low))

    return signature, codegen


@numba.njit(cache=True)
def philox4x64(c0, c1, c2, c3, k0, k1):
    """The Philox4x64-10 block of counter (c0..c3) and key (k0, k1), all uint64."""
    for r in range(10):
        if r > 0:
            k0 = k0 + _W0
            k1 = k1 + _W1
        hi0, lo0 = _mulhilo(_M0, c0)
        hi1, lo1 = _mulhilo(_M1, c2)
        c0, c1, c2, c3 = hi1 ^ c1 ^ k0, lo1, hi0 ^ c3 ^ k1, lo0
    return c0, c1, c2, c3


@numba.njit(cache=True, inline="always")
def _philox4x64_pair(a0, a1, a2, a3, b0, b1, b2, b3, k0, k1):
    """The Philox4x64-10 blocks of counters (a0..a3) and (b0..b3) under one key, their
    rounds interleaved: two independent chains of multiplies in flight instead of one
    (a block is a chain of ten dependent rounds; one at a time, a block cost ~2x the
    multiplies' throughput).  The bits are those of two :func:`philox4x64` calls."""
    for r in range(10):
        if r > 0:
            k0 = k0 + _W0
            k1 = k1 + _W1
        ahi0, alo0 = _mulhilo(_M0, a0)
        ahi1, alo1 = _mulhilo(_M1, a2)
        bhi0, blo0 = _mulhilo(_M0, b0)
        bhi1, blo1 = _mulhilo(_M1, b2)
        a0, a1, a2, a3 = ahi1 ^ a1 ^ k0, alo1, ahi0 ^ a3 ^ k1, alo0
        b0, b1, b2, b3 = bhi1 ^ b1 ^ k0, blo1, bhi0 ^ b3 ^ k1, blo0
    return a0, a1, a2, a3, b0, b1, b2, b3


# The ziggurat: 256 layers of equal area V under f(x) = exp(-x^2 / 2), x >= 0.  Layer 0 is
# the rectangle [0, R] x [0, f(R)] plus the tail beyond R; X[i] is the right edge of layer i
# (X[0] = V / f(R), the width layer 0 would have as a rectangle), X[256] = 0.  R is the
# standard 256-layer value (numpy's ziggurat_nor_r; Marsaglia & Tsang 2000, Doornik 2005):
# with it the recursion closes (X[255] * (f(0) - f(X[255])) = V).
_LAYERS = 256
_R = 3.6541528853610088
_V = _R * math.exp(-0.5 * _R * _R) + math.sqrt(math.pi / 2.0) * math.erfc(_R / math.sqrt(2.0))


def _ziggurat_tables():
    x = np.zeros(_LAYERS + 1)
    x[0], x[1] = _V / math.exp(-0.5 * _R * _R), _R
    for i in range(1, _LAYERS - 1):
        x[i + 1] = math.sqrt(-2.0 * math.log(_V / x[i] + math.exp(-0.5 * x[i] * x[i])))
    return x, x[1:] / x[:-1], np.exp(-0.5 * x * x)


_ZX, _ZK, _ZF = _ziggurat_tables()  # edges, fast-accept ratio X[i+1] / X[i], f at the edges
_S12 = np.uint64(12)
_MASK8 = np.uint64(0xFF)
_ONE = np.uint64(1)
_KEY1 = np.uint64(0x636C6179736564)  # "claysed": the key's second word
_SIGNS = np.array([1.0, -1.0])  # x * _SIGNS[sign] is -x exactly for sign 1, with no branch


@numba.njit(cache=True)
def _unit(word):
    """Uniform in (0, 1) from the top 53 bits of a uint64.  (Converted as int64, which
    holds them exactly: one instruction, where x86 has none for uint64.)"""
    return (float(np.int64(word >> _S11)) + 0.5) * (1.0 / 9007199254740992.0)


@numba.njit(cache=True)
def _block(seed, step, index, stream, extra):
    """The Philox block of counter (step, index, stream, extra) under the run's key."""
    return philox4x64(np.uint64(step), np.uint64(index), np.uint64(stream), np.uint64(extra),
                      np.uint64(seed), _KEY1)


@numba.njit(cache=True)
def uniforms4(seed, step, index, stream):
    """Four independent uniforms in (0, 1) for (seed, step, index, stream)."""
    w0, w1, w2, w3 = _block(seed, step, index, stream, 0)
    return _unit(w0), _unit(w1), _unit(w2), _unit(w3)


@numba.njit(cache=True, inline="always")
def _candidate(word):
    """A word's layer i (8 bits), sign (1 bit), and x = U X[i] with U (52 bits) in [0, 1)."""
    i = word & _MASK8
    u = float(np.int64(word >> _S12)) * (1.0 / 4503599627370496.0)  # (as in _unit)
    return i, u * _ZX[i], u < _ZK[i], (word >> np.uint64(8)) & _ONE


@numba.njit(cache=True)
def _ziggurat_slow(word, seed, step, index, stream, slot):
    """The normal of a word that missed its layer's rectangle: the wedge test, or Marsaglia's
    tail method beyond R, with uniforms from the blocks (step, index, stream, 1 + slot + 4 a),
    a = 0, 1, ...; a rejected wedge point restarts from the next word (exact: the ziggurat
    is a rejection sampler over the union of its layers)."""
    a = 0
    while True:
        i, x, fast, sign = _candidate(word)
        if fast:
            return -x if sign else x
        e = _block(seed, step, index, stream, 1 + slot + 4 * a)
        a += 1
        if i == 0:  # the tail x > R: x = R + t, t ~ exponential(R), accepted with exp(-t^2 / 2)
            k = 0
            while True:
                t = -math.log(_unit(e[0])) / _R
                if -2.0 * math.log(_unit(e[1])) > t * t:
                    return -(_R + t) if sign else _R + t
                e = _block(seed, step, index, stream, 1 + slot + 4 * (a + k))
                k += 1
        if _ZF[i] + _unit(e[0]) * (_ZF[i + 1] - _ZF[i]) < math.exp(-0.5 * x * x):
            return -x if sign else x
        word = e[3]


@numba.njit(cache=True, inline="always")
def _normal(word, seed, step, index, stream, slot):
    i, x, fast, sign = _candidate(word)
    if fast:  # (the sign by a multiply: as a branch it was mispredicted half the time)
        return x * _SIGNS[sign]
    return _ziggurat_slow(word, seed, step, index, stream, slot)


@numba.njit(cache=True)
def normals4(seed, step, index, stream):
    """Four independent standard normals (ziggurat) for (seed, step, index, stream), one
    from each word of the Philox block."""
    w0, w1, w2, w3 = _block(seed, step, index, stream, 0)
    return (_normal(w0, seed, step, index, stream, 0), _normal(w1, seed, step, index, stream, 1),
            _normal(w2, seed, step, index, stream, 2), _normal(w3, seed, step, index, stream, 3))


@numba.njit(cache=True)
def normals4_pair(seed, step, index, stream):
    """The normals of :func:`normals4` for indices ``index`` and ``index + 1`` (8 normals,
    the same bits), their two Philox blocks computed together (:func:`_philox4x64_pair`)."""
    s, i0, i1, q = np.uint64(step), np.uint64(index), np.uint64(index + 1), np.uint64(stream)
    a0, a1, a2, a3, b0, b1, b2, b3 = _philox4x64_pair(s, i0, q, np.uint64(0), s, i1, q, np.uint64(0),
                                                      np.uint64(seed), _KEY1)
    j = index + 1
    return (_normal(a0, seed, step, index, stream, 0), _normal(a1, seed, step, index, stream, 1),
            _normal(a2, seed, step, index, stream, 2), _normal(a3, seed, step, index, stream, 3),
            _normal(b0, seed, step, j, stream, 0), _normal(b1, seed, step, j, stream, 1),
            _normal(b2, seed, step, j, stream, 2), _normal(b3, seed, step, j, stream, 3))


@numba.njit(cache=True)
def normal_pair(seed, step, index, stream):
    """Two independent standard normals for (seed, step, index, stream): half of the
    block of index // 2 (its words 0, 1 or 2, 3: the same bits as that half of
    :func:`normals4`), so that two indices share one block."""
    w = _block(seed, step, index >> 1, stream, 0)
    k = 2 * (index & 1)
    return (_normal(w[k], seed, step, index >> 1, stream, k),
            _normal(w[k + 1], seed, step, index >> 1, stream, k + 1))


@numba.njit(cache=True)
def normal_of_two(seed, step, index_a, index_b, stream):
    """The first normal of :func:`normal_pair` for ``index_a`` and for ``index_b`` (the
    same bits), their two Philox blocks computed together (:func:`_philox4x64_pair`)."""
    s, q, z, ha, hb = np.uint64(step), np.uint64(stream), np.uint64(0), index_a >> 1, index_b >> 1
    a0, a1, a2, a3, b0, b1, b2, b3 = _philox4x64_pair(s, np.uint64(ha), q, z, s, np.uint64(hb), q, z,
                                                      np.uint64(seed), _KEY1)
    ka, kb = 2 * (index_a & 1), 2 * (index_b & 1)
    return (_normal((a0, a1, a2, a3)[ka], seed, step, ha, stream, ka),
            _normal((b0, b1, b2, b3)[kb], seed, step, hb, stream, kb))
