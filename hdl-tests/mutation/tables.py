#!/usr/bin/env python3
"""The elaborated constants of fp_eigen.v and fp_assembly.v evaluated as the RTL's
functions compute them, and again under the constant mutants that survive
hdl-tests/mutate (hdl-tests/mutation/equivalent.txt cites this check): prints, per mutant
and mantissa point M, how many table words change. 0 for M = 14 and 30 (fx16, fx32) is
the argument that the mutant is equivalent there.

    python3 hdl-tests/mutation/tables.py
"""

PI_Q62 = 0xC90F_DAA2_2168_C235
TABLES = [10, 16, 32, 64]


def tdiv(a, b):
    """Verilog's signed division: truncated."""
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b > 0) else -q


def table_q62(num, t, want_cos, s0=0, c0=0, pi=PI_Q62, terms=24):
    """fp_eigen.v's table_q62: sin or cos of num * 45 / (t - 1) degrees in Q62."""
    x = tdiv(pi * num, 4 * (t - 1))
    x2 = (x * x) >> 62
    s, c, s_term, c_term = s0, c0, x, 1 << 62
    for n in range(terms):
        s += s_term
        c += c_term
        s_term = tdiv(-((s_term * x2) >> 62), (2 * n + 2) * (2 * n + 3))
        c_term = tdiv(-((c_term * x2) >> 62), (2 * n + 1) * (2 * n + 2))
    return max(-(1 << 62), min(1 << 62, c if want_cos else s))


def q62_word(bits, m):
    """fp_eigen.v's q62_word: round to nearest (ties up) at point m."""
    return (((bits << 1) >> (62 - m)) + 1) >> 1


def eigen_words(m, **mutant):
    """Every table entry and split word of every table size."""
    return [q62_word(table_q62(num, t, want_cos, **mutant), m)
            for t in TABLES for num in [*range(t), *range(1, 2 * t - 2, 2)] for want_cos in (False, True)]


def log2_q30(j, strict=False, half_ulp=1 << 9, segments=64):
    """fp_assembly.v's log2_q30: log2(1 + j/64) in Q30 by the squaring recurrence (entry
    `segments` the special case 1)."""
    if j == segments:
        return 1 << 30
    y, q40 = (1 << 62) + (j << 56), 0
    for _ in range(40):
        y = (y * y) >> 62
        q40 <<= 1
        if (y > 2 << 62) if strict else (y >= 2 << 62):
            y >>= 1
            q40 |= 1
    return (q40 + half_ulp) >> 10


def lod_entries(p, **mutant):
    """The 65 log2 entries as log2_mantissa reads them: floor-shifted from Q30 to Q(P + 8)."""
    lq = p + 8
    return [e << (lq - 30) if lq >= 30 else e >> (30 - lq) for e in (log2_q30(j, **mutant) for j in range(65))]


def main():
    eigen = {"fp_eigen.v:40:17 sine sum from 1": dict(s0=1), "fp_eigen.v:41:17 cosine sum from 1": dict(c0=1),
             "fp_eigen.v:27:40 pi + 1 unit": dict(pi=PI_Q62 + 1), "fp_eigen.v:27:40 pi - 1 unit": dict(pi=PI_Q62 - 1), "fp_eigen.v:44:29 23 Taylor terms": dict(terms=23),
             "fp_eigen.v:44:29 25 Taylor terms": dict(terms=25)}
    for m in (14, 30, 62):
        base = eigen_words(m)
        for name, mutant in eigen.items():
            changed = sum(a != b for a, b in zip(base, eigen_words(m, **mutant)))
            print(f"M = {m}: {name}: {changed} of {len(base)} words change")
    log2 = {"fp_assembly.v:50:27 > for >=": dict(strict=True),
            "fp_assembly.v:29:40 entry 64 from the recurrence": dict(segments=128),
            "fp_assembly.v:33:39 half ulp 0": dict(half_ulp=0), "fp_assembly.v:33:39 half ulp 2^10": dict(half_ulp=2 << 9),
            "fp_assembly.v:33:49 half ulp 2^8": dict(half_ulp=1 << 8),
            "fp_assembly.v:33:49 half ulp 2^10": dict(half_ulp=1 << 10)}
    for p, fmt in ((10, "fx16"), (26, "fx32")):
        base = lod_entries(p)
        for name, mutant in log2.items():
            changed = sum(a != b for a, b in zip(base, lod_entries(p, **mutant)))
            print(f"P = {p} ({fmt}): {name}: {changed} of 65 log2 entries at Q(P + 8) change")


if __name__ == "__main__":
    main()
