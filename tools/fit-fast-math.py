#!/usr/bin/env python3
"""Derives the polynomial coefficients of shading/fast_math.hpp: interpolation at Chebyshev nodes
(near-minimax), fitted in double precision and printed as float literals, with the maximum error
of the float-rounded polynomial measured on a dense grid. Run: python3 tools/fit-fast-math.py"""
import math
import struct


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def solve(a, b):
    n = len(b)
    for i in range(n):
        p = max(range(i, n), key=lambda r: abs(a[r][i]))
        a[i], a[p], b[i], b[p] = a[p], a[i], b[p], b[i]
        for r in range(i + 1, n):
            k = a[r][i] / a[i][i]
            for c in range(i, n):
                a[r][c] -= k * a[i][c]
            b[r] -= k * b[i]
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (b[i] - sum(a[i][c] * x[c] for c in range(i + 1, n))) / a[i][i]
    return x


def fit(fn, lo, hi, degree):
    nodes = [(lo + hi) / 2 + (hi - lo) / 2 * math.cos((2 * k + 1) * math.pi / (2 * (degree + 1))) for k in range(degree + 1)]
    coeffs = solve([[t ** j for j in range(degree + 1)] for t in nodes], [fn(t) for t in nodes])
    return [f32(c) for c in coeffs]


def horner(c, t):
    r = 0.0
    for k in reversed(c):
        r = f32(f32(r * t) + k)
    return r


def report(name, c, fn, lo, hi, relative):
    worst = 0.0
    for i in range(200001):
        t = f32(lo + (hi - lo) * i / 200000)
        exact, approx = fn(t), horner(c, t)
        err = abs(approx - exact) / (abs(exact) if relative else 1.0)
        worst = max(worst, err)
    print(f"{name}: {', '.join(f'{x:.9g}f' for x in c)}")
    print(f"  max {'relative' if relative else 'absolute'} error on [{lo}, {hi}): {worst:.3g}")


# log2(1 + t) for the mantissa m = 1 + t in [1, 2): absolute error (log2 of the exponent is exact).
log2c = fit(lambda t: math.log2(1 + t), 0.0, 1.0, 6)
report("log2(1+t)", log2c, lambda t: math.log2(1 + t), 0.0, 1.0, False)
# 2^t for the fraction t in [0, 1): relative error (the exponent part scales exactly).
exp2c = fit(lambda t: 2.0 ** t, 0.0, 1.0, 5)
report("2^t", exp2c, lambda t: 2.0 ** t, 0.0, 1.0, True)
