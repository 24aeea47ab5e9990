#!/usr/bin/python3
"""The polynomial of r2i2_mem_atan_series (physics/membrane/kernels.h).

atan(t) = t (1 - u s(u)), u = t^2, |t| <= 1/4 (the flat-hinge range of r2i2_mem_atan2).
s of degree D is fitted to the minimax relative error of atan on [0, 1/4] by Lawson's
iteratively reweighted least squares on 400 Chebyshev nodes in u; the reference s(u) is
its alternating Taylor series sum (-u)^n / (2n + 3) to n = 60 (no cancellation). Prints the
coefficients (lowest first) and the largest relative error of the evaluation in double
precision (Horner, and Estrin's scheme for degree 6 as the kernel has it;
no FMA) on 200 000 points, with the Taylor series to t^19 it replaced for comparison.

    /usr/bin/python3 scripts/atan-fit.py [DEGREE]   (default 6)
"""
import sys

import numpy as np

D = int(sys.argv[1]) if len(sys.argv) > 1 else 6
UMAX = 1.0 / 16


def s_ref(u):
    s = np.zeros_like(u)
    for n in range(60, -1, -1):
        s = (-1) ** n / (2 * n + 3) + u * s
    return s


def taylor19(t):
    t2 = t * t
    s = 1.0 / 17 - t2 / 19
    for c in (15, 13, 11, 9, 7, 5, 3):
        s = 1.0 / c - t2 * s
    return t * (1.0 - t2 * s)


def horner(c, t):
    t2 = t * t
    s = np.full_like(t, c[-1])
    for cj in c[-2::-1]:
        s = cj + t2 * s
    return t * (1.0 - t2 * s)


def estrin6(c, t):
    """the kernel's evaluation order (r2i2_mem_atan_series)"""
    t2 = t * t
    u2 = t2 * t2
    u4 = u2 * u2
    p01 = c[0] + c[1] * t2
    p23 = c[2] + c[3] * t2
    p45 = c[4] + c[5] * t2
    s = (p01 + p23 * u2) + (p45 + c[6] * u2) * u4
    return t * (1.0 - t2 * s)


k = np.arange(400)
u = (np.cos(np.pi * (k + 0.5) / 400) + 1) / 2 * UMAX
V = np.vander(u, D + 1, increasing=True)
y = s_ref(u)
w = np.ones_like(u)
for _ in range(200):  # Lawson: weights grow where the error is largest
    A = V * (u * w)[:, None]
    c, *_ = np.linalg.lstsq(A, y * u * w, rcond=None)
    r = np.abs(u * (V @ c - y))  # ~ the relative error of atan
    w = w * (r / r.max() + 1e-3)
    w /= w.max()
t = np.linspace(0, 0.25, 200001)[1:]
ref = np.arctan(t)
print("degree", D, "coefficients:", ", ".join(repr(float(v)) for v in c))
print("max relative error: fit %.3g, Taylor to t^19 %.3g" %
      (np.max(np.abs(horner(c, t) - ref) / ref), np.max(np.abs(taylor19(t) - ref) / ref)))
if D == 6:
    print("max relative error, Estrin's scheme: %.3g" % np.max(np.abs(estrin6(c, t) - ref) / ref))
