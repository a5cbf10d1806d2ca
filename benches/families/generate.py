#!/usr/bin/env python3
"""Synthetic MISOCP instances in the shapes of two CBLIB families, at sizes
beyond the shared set, written as CBF (version 1) with seeded random data.

- classical_N_S: portfolio selection with a cardinality limit, the shape of
  CBLIB's classical_* (Vielma, Ahmed and Nemhauser 2008): maximise mu'x over
  x >= 0 with sum x = 1, x_i <= z_i for binaries z, sum z <= 10, and the
  risk ||F x|| <= 0.2 as one second-order cone of N + 1 rows.
- squflM-N and squflM-Npersp: uncapacitated facility location with
  separable quadratic costs, the shape of CBLIB's squfl* (Gunluk and
  Linderoth 2010): M facilities y_i in {0, 1} at cost f_i, N customers,
  sum_i x_ij = 1, x_ij <= y_i, and cost c_ij t_ij with x_ij^2 <= t_ij
  (one rotated cone per pair), or in the perspective form x_ij^2 <= t_ij y_i.

The data are not CBLIB's: the families' structure with random coefficients,
so these instances say how the algorithms scale within a family, not how
they do on the library's own instances.

Usage: generate.py OUT_DIR
"""
import os
import random
import sys


def cbf(nvars, var_cones, ints, con_cones, obj, a, b):
    """The CBF text of min obj'x s.t. a x + b in the row cones."""
    out = ["VER", "1", "", "OBJSENSE", "MIN", "", "VAR", f"{nvars} {len(var_cones)}"]
    out += [f"{k} {n}" for k, n in var_cones] + [""]
    out += ["INT", str(len(ints))] + [str(i) for i in ints] + [""]
    nrows = sum(n for _, n in con_cones)
    out += ["CON", f"{nrows} {len(con_cones)}"] + [f"{k} {n}" for k, n in con_cones] + [""]
    out += ["OBJACOORD", str(len(obj))] + [f"{j} {v!r}" for j, v in obj] + [""]
    out += ["ACOORD", str(len(a))] + [f"{r} {j} {v!r}" for r, j, v in a] + [""]
    out += ["BCOORD", str(len(b))] + [f"{r} {v!r}" for r, v in sorted(b.items())] + [""]
    return "\n".join(out)


def portfolio(n, seed, cardinality=10, risk=0.2):
    rng = random.Random(seed)
    mu = [rng.uniform(0.015, 0.2) for _ in range(n)]
    mu[rng.randrange(n)] = 0.37
    # the covariance is F'F, F symmetric with a dominant diagonal
    f = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i, n):
            f[i][j] = f[j][i] = rng.uniform(0.25, 0.36) if i == j else rng.uniform(0.0, 0.03)
    x = lambda i: i
    z = lambda i: n + i
    y = lambda k: 2 * n + k
    t = 3 * n
    a, b, r = [], {}, 0
    for i in range(n):  # x_i - z_i <= 0
        a += [(r, x(i), 1.0), (r, z(i), -1.0)]
        r += 1
    for i in range(n):  # sum x - 1 = 0
        a.append((r, x(i), 1.0))
    b[r] = -1.0
    r += 1
    for i in range(n):  # sum z - K <= 0
        a.append((r, z(i), 1.0))
    b[r] = -float(cardinality)
    r += 1
    for k in range(n):  # F x - y = 0
        a += [(r, x(i), f[k][i]) for i in range(n)] + [(r, y(k), -1.0)]
        r += 1
    a.append((r, t, -1.0))  # risk - t = 0
    b[r] = risk
    r += 1
    a.append((r, t, 1.0))  # (t, y) in Q
    r += 1
    for k in range(n):
        a.append((r, y(k), 1.0))
        r += 1
    for i in range(n):  # z_i - 1 <= 0
        a.append((r, z(i), 1.0))
        b[r] = -1.0
        r += 1
    obj = [(x(i), -mu[i]) for i in range(n)]
    var_cones = [("L+", n), ("L+", n), ("F", n), ("L+", 1)]
    con_cones = [("L-", n), ("L=", 1), ("L-", 1), ("L=", n + 1), ("Q", n + 1), ("L-", n)]
    return cbf(3 * n + 1, var_cones, [z(i) for i in range(n)], con_cones, obj, a, b)


def facility_location(m, n, seed, perspective):
    rng = random.Random(seed)
    fixed = [rng.uniform(20.0, 40.0) for _ in range(m)]
    cost = [[rng.uniform(5.0, 50.0) for _ in range(n)] for _ in range(m)]
    y = lambda i: i
    x = lambda i, j: m + i * n + j
    t = lambda i, j: m + m * n + i * n + j
    a, b, r = [], {}, 0
    for j in range(n):  # sum_i x_ij - 1 = 0
        a += [(r, x(i, j), 1.0) for i in range(m)]
        b[r] = -1.0
        r += 1
    for i in range(m):  # x_ij - y_i <= 0
        for j in range(n):
            a += [(r, x(i, j), 1.0), (r, y(i), -1.0)]
            r += 1
    for i in range(m):  # y_i - 1 <= 0
        a.append((r, y(i), 1.0))
        b[r] = -1.0
        r += 1
    for i in range(m):  # (t_ij, 1/2 or y_i / 2, x_ij) in the rotated cone
        for j in range(n):
            a.append((r, t(i, j), 1.0))
            if perspective:
                a.append((r + 1, y(i), 0.5))
            else:
                b[r + 1] = 0.5
            a.append((r + 2, x(i, j), 1.0))
            r += 3
    obj = [(y(i), fixed[i]) for i in range(m)]
    obj += [(t(i, j), cost[i][j]) for i in range(m) for j in range(n)]
    nvars = m + 2 * m * n
    con_cones = [("L=", n), ("L-", m * n + m)] + [("QR", 3)] * (m * n)
    return cbf(nvars, [("L+", nvars)], list(range(m)), con_cones, obj, a, b)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    files = {}
    for n in (40, 50):
        for s in range(2):
            files[f"classical_{n}_{s}.cbf"] = portfolio(n, 1000 * n + s)
    for m, n in ((10, 20), (15, 30), (20, 40)):
        for persp in (False, True):
            name = f"squfl{m:03d}-{n:03d}{'persp' if persp else ''}.cbf"
            files[name] = facility_location(m, n, 7 * m + n, persp)
    for name, text in files.items():
        with open(os.path.join(out, name), "w") as fh:
            fh.write(text)
    print(f"{len(files)} instances in {out}")


if __name__ == "__main__":
    main()
