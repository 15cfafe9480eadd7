#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""tools/scripts/fmath-fit.py - the polynomials of firmware/fmath.c.

sin(x) = x + x^3 P(x^2) on [0, pi/2] and atan(a) = a + a^3 Q(a^2) on
[0, tan(pi/8)], P and Q of degree 3, fitted by least squares on 400
Chebyshev points of t = x^2, weighted by x^3 so that the error of the
function (not of P) is what is balanced. Prints the coefficients, lowest
degree first, and each fit's worst error on 10001 points (in double;
float's rounding comes on top, which tests/core/test_fmath.c measures).
"""
import math


def solve(a, b):
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                m[r] = [m[r][k] - f * m[c][k] for k in range(n + 1)]
    return [m[i][n] / m[i][i] for i in range(n)]


def fit(g, tmax, deg, npts=400):
    ts = [tmax * (1 - math.cos(math.pi * (k + 0.5) / npts)) / 2 for k in range(npts)]
    a = [[0.0] * (deg + 1) for _ in range(deg + 1)]
    b = [0.0] * (deg + 1)
    for t in ts:
        w = t ** 1.5  # x^3
        w2 = w * w
        row = [t ** i for i in range(deg + 1)]
        y = g(t)
        for i in range(deg + 1):
            b[i] += w2 * row[i] * y
            for j in range(deg + 1):
                a[i][j] += w2 * row[i] * row[j]
    return solve(a, b)


def report(name, f, cs, xmax):
    def p(x):
        t, s = x * x, 0.0
        for c in reversed(cs):
            s = s * t + c
        return x + x * t * s
    worst = max(abs(p(x) - f(x)) for x in (xmax * k / 10000 for k in range(10001)))
    print(name, " ".join("%.9e" % c for c in cs), "worst %.2g" % worst)


half_pi = math.pi / 2
tan8 = math.tan(math.pi / 8)
sin_g = lambda t: (math.sin(math.sqrt(t)) - math.sqrt(t)) / t ** 1.5
atan_g = lambda t: (math.atan(math.sqrt(t)) - math.sqrt(t)) / t ** 1.5
report("sin", math.sin, fit(sin_g, half_pi * half_pi, 3), half_pi)
report("atan", math.atan, fit(atan_g, tan8 * tan8, 3), tan8)
