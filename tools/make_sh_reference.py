#!/usr/bin/env python3
"""Reference values of the real orthonormal spherical harmonics for framework/sh tests.

Writes, into framework/sh/tests/data/ (or --out):
  sh_reference_dirs.npy    (D, 3) float64  the unit directions (normalised in double here; the
                                           C++ test reads these exact doubles)
  sh_reference_values.npy  (D, (LMAX+1)^2) float64  Y_k(d), k = l(l+1)+m, rounded from mpmath
  sh_reference_dirs_f32.npy, sh_reference_values_f32.npy   the same for float32-rounded
                                           directions, l <= 30
  README.md                how the files were made

Method (independent of the C++ recurrences on purpose): the associated Legendre function is
summed from its explicit polynomial form (Rodrigues' formula expanded; exact rational
coefficients),
    P_l^m(t) = (-1)^m s^m  sum_{k=0}^{floor((l-m)/2)} (-1)^k (2l-2k)! / (2^l k! (l-k)! (l-m-2k)!)
               t^(l-m-2k),        t = cos(theta), s = sin(theta),
with the Condon-Shortley phase (-1)^m and the normalisation K_l^m = sqrt((2l+1)/(4 pi)
(l-m)!/(l+m)!) from exact integer factorials, all in mpmath at DPS decimal digits (the rational
sum has no cancellation problem: 60 and 150 digits gave identical doubles). For the real SH,
    Y_l^{+m} = sqrt(2) K (-1)^m poly_lm(z) Re((x+iy)^m),  Y_l^{-m} = ... Im((x+iy)^m),
    Y_l^0 = K poly_l0(z),
because s^m cos(m phi) = Re((x+iy)^m) on the unit sphere. The reference evaluates this
polynomial at the stored doubles (x, y, z) *as they are*, exactly (Fractions), without
renormalising: a stored double direction misses unit length by up to ~2e-16, and near the poles
dY_l^0/dz = l(l+1)/2 * Y_l^0 (about 2e4 at l = 100), so renormalising would move the reference
by ~2e-12 -- more than the accuracy under test -- although no code could see the difference in
its input. At the poles x = y = 0 gives exactly 0 for every m != 0.

A second set, for the float path: the same directions rounded to float32 (stored as float64),
reference values at those exact inputs for l <= LMAX_F32.

Run:  .venv/bin/python tools/make_sh_reference.py   (about a minute)
"""
import argparse
import math
import os
import sys
from fractions import Fraction

import mpmath as mp
import numpy as np

LMAX = 100
LMAX_F32 = 30
DPS = 100


def directions():
    """The fixed list of test directions: poles, near-poles, equator, the (1,2,3)/sqrt(14) anchor,
    and a few pseudo-random ones from a seeded generator."""
    d = [
        (0.0, 0.0, 1.0),                  # north pole: only m = 0 is nonzero
        (0.0, 0.0, -1.0),                 # south pole
        (1.0, 0.0, 0.0),                  # equator, +X
        (0.0, -1.0, 0.0),                 # equator, -Y
        (1e-8 * math.cos(0.7), 1e-8 * math.sin(0.7), 1.0),  # 1e-8 rad off the north pole
        (-6e-9, 8e-9, -1.0),              # 1e-8 rad off the south pole
        (1e-4, -2e-4, 1.0),               # 2.2e-4 rad off the pole
        (1.0, 2.0, 3.0),                  # the anchor direction (1,2,3)/sqrt(14)
        (-1.0, 2.0, -3.0),
        (1.0, 1.0, 0.0),                  # equator diagonal
        (math.cos(2.5), math.sin(2.5), 0.0),
        (0.6, -0.8, 1e-9),                # just above the equator
    ]
    rng = np.random.default_rng(20240607)
    for v in rng.normal(size=(3, 3)):
        d.append(tuple(float(c) for c in v))
    out = np.array(d, dtype=np.float64)
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    return out


def legendre_poly_coeffs(l, m):
    """[(power, Fraction coefficient)] of P_l^m(t)/((-1)^m s^m) as a polynomial in t."""
    terms = []
    for k in range((l - m) // 2 + 1):
        c = Fraction(math.factorial(2 * l - 2 * k),
                     2 ** l * math.factorial(k) * math.factorial(l - k)
                     * math.factorial(l - m - 2 * k))
        terms.append((l - m - 2 * k, -c if k % 2 else c))
    return terms


def sh_values(d, lmax, coeff_table):
    """Y_k at the exact stored components of d (polynomial form, no renormalisation)."""
    x, y, z = (Fraction(float(c)) for c in d)
    out = np.zeros((lmax + 1) ** 2)
    zpow = [Fraction(1)]
    for _ in range(lmax):
        zpow.append(zpow[-1] * z)
    cm, sm = Fraction(1), Fraction(0)  # Re, Im of (x + iy)^m, exact
    sqrt2 = mp.sqrt(2)
    for m in range(lmax + 1):
        if m > 0:
            cm, sm = cm * x - sm * y, cm * y + sm * x
        for l in range(m, lmax + 1):
            poly = sum((c * zpow[p] for p, c in coeff_table[(l, m)]), Fraction(0))
            k2 = mp.mpf(2 * l + 1) / (4 * mp.pi) * mp.mpf(math.factorial(l - m)) / math.factorial(l + m)
            base = (-1) ** m * mp.sqrt(k2)
            if m == 0:
                out[l * (l + 1)] = float(base * mp.mpf(poly.numerator) / poly.denominator)
            else:
                re, im = poly * cm, poly * sm
                out[l * (l + 1) + m] = float(sqrt2 * base * mp.mpf(re.numerator) / re.denominator)
                out[l * (l + 1) - m] = float(sqrt2 * base * mp.mpf(im.numerator) / im.denominator)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "framework",
                                                   "sh", "tests", "data"))
    args = ap.parse_args()
    mp.mp.dps = DPS
    dirs = directions()
    table = {(l, m): legendre_poly_coeffs(l, m) for l in range(LMAX + 1) for m in range(l + 1)}
    vals = np.stack([sh_values(d, LMAX, table) for d in dirs])
    dirs32 = dirs.astype(np.float32).astype(np.float64)
    vals32 = np.stack([sh_values(d, LMAX_F32, table) for d in dirs32])
    os.makedirs(args.out, exist_ok=True)
    np.save(os.path.join(args.out, "sh_reference_dirs.npy"), dirs)
    np.save(os.path.join(args.out, "sh_reference_values.npy"), vals)
    np.save(os.path.join(args.out, "sh_reference_dirs_f32.npy"), dirs32)
    np.save(os.path.join(args.out, "sh_reference_values_f32.npy"), vals32)
    readme = f"""# SH reference values

Generated by `tools/make_sh_reference.py` (run from the repository root:
`.venv/bin/python tools/make_sh_reference.py`), with mpmath {mp.__version__} at
{DPS} decimal digits, numpy {np.__version__}, Python {sys.version.split()[0]}.

- `sh_reference_dirs.npy`: ({len(dirs)}, 3) float64 unit directions (poles, directions 1e-8 rad
  off the poles, equator points, the anchor (1,2,3)/sqrt(14), three seeded pseudo-random ones).
- `sh_reference_values.npy`: ({len(dirs)}, {(LMAX + 1) ** 2}) float64, row i = Y_k(dirs[i]) for
  k = l(l+1)+m, l <= {LMAX}, real orthonormal SH with the Condon-Shortley phase, polar axis +Z
  (framework/sh/sh.h conventions). Each value is the mpmath result rounded to the nearest double.
- `sh_reference_dirs_f32.npy`, `sh_reference_values_f32.npy`: the same directions rounded to
  float32 (stored as float64, not renormalised) and their values for l <= {LMAX_F32}.

Method: the explicit polynomial form of P_l^m with exact rational coefficients and exact integer
factorials in the normalisation; Y_l^{{+-m}} = sqrt(2) K (-1)^m poly(z) Re/Im((x+iy)^m), evaluated
exactly (Python Fractions) at the stored components *without renormalising* them, then scaled
by the mpmath normalisation and rounded to double. A double direction misses unit length by up
to ~2e-16 and near the poles dY/dz reaches ~2e4 at l = 100, so a renormalised reference would
differ by ~2e-12 for inputs no code can tell apart; this polynomial extension is what a
recurrence in (x, y, z) computes. Nothing is shared with the C++ recurrences. See the script's
docstring for the formula.
"""
    with open(os.path.join(args.out, "README.md"), "w") as f:
        f.write(readme)
    print(f"wrote {vals.shape} values for {len(dirs)} directions to {args.out}")


if __name__ == "__main__":
    main()
