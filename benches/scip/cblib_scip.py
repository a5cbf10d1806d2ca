#!/usr/bin/env python3
"""SCIP's times on a folder of CBF files, for docs/results/cblib.md.

Reads each mixed-integer second-order-cone program in the Conic Benchmark
Format (Friberg, "CBLIB 2014", Math. Prog. Comp. 2016: the sections VER,
OBJSENSE, VAR, INT, CON, OBJACOORD, OBJBCOORD, ACOORD, BCOORD; cones F, L+,
L-, L=, Q and QR), states it through pyscipopt (the SCIP build in its wheel
has no CBF reader) and solves it with one thread under a time limit. Each
cone of dimension k becomes k free auxiliary columns equal to its affine
rows and one quadratic row, which SCIP recognises as a second-order cone.

    pip install pyscipopt
    python3 benches/scip/cblib_scip.py tests/data/instances/cblib --time-limit 60

prints one Markdown row per file: instance, status, objective, dual bound,
nodes, seconds.
"""

import argparse
import pathlib
import sys
import time


class CbfError(Exception):
    """A file this reader cannot take, with the line where it stopped."""


def tokens(path):
    """The file's lines without comments and blank lines, numbered from 1."""
    out = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if line:
            out.append((number, line))
    return out


def read_cbf(path):
    """The problem as plain data: sense, variable cones, integers,
    constraint cones, objective and constraint coefficients."""
    lines = tokens(path)
    at = 0
    problem = {
        "sense": "minimize",
        "var_cones": [],
        "n": 0,
        "integers": [],
        "con_cones": [],
        "m": 0,
        "obj": {},
        "obj_const": 0.0,
        "a": [],
        "b": {},
    }

    def take():
        nonlocal at
        if at >= len(lines):
            raise CbfError(f"{path}: the file ends inside a section")
        line = lines[at]
        at += 1
        return line

    def cones(count):
        out = []
        for _ in range(count):
            number, line = take()
            kind, dim = line.split()
            out.append((kind, int(dim)))
        return out

    while at < len(lines):
        number, head = take()
        if head == "VER":
            take()
        elif head == "OBJSENSE":
            problem["sense"] = "maximize" if take()[1] == "MAX" else "minimize"
        elif head == "VAR":
            n, k = map(int, take()[1].split())
            problem["n"], problem["var_cones"] = n, cones(k)
        elif head == "INT":
            count = int(take()[1])
            problem["integers"] = [int(take()[1]) for _ in range(count)]
        elif head == "CON":
            m, k = map(int, take()[1].split())
            problem["m"], problem["con_cones"] = m, cones(k)
        elif head == "OBJACOORD":
            for _ in range(int(take()[1])):
                j, a = take()[1].split()
                problem["obj"][int(j)] = float(a)
        elif head == "OBJBCOORD":
            problem["obj_const"] = float(take()[1])
        elif head == "ACOORD":
            for _ in range(int(take()[1])):
                i, j, a = take()[1].split()
                problem["a"].append((int(i), int(j), float(a)))
        elif head == "BCOORD":
            for _ in range(int(take()[1])):
                i, b = take()[1].split()
                problem["b"][int(i)] = float(b)
        else:
            raise CbfError(f"{path}:{number}: section {head} is not supported")
    return problem


def cone_row(scip, kind, members, name):
    """`members` (expressions) in the cone `kind`."""
    if kind == "F":
        return
    if kind in ("L+", "L-", "L="):
        for k, e in enumerate(members):
            if kind == "L+":
                scip.addCons(e >= 0, name=f"{name}_{k}")
            elif kind == "L-":
                scip.addCons(e <= 0, name=f"{name}_{k}")
            else:
                scip.addCons(e == 0, name=f"{name}_{k}")
        return
    aux = [scip.addVar(lb=None, name=f"{name}_s{k}") for k in range(len(members))]
    for k, (s, e) in enumerate(zip(aux, members)):
        scip.addCons(s == e, name=f"{name}_eq{k}")
    if kind == "Q":
        scip.chgVarLb(aux[0], 0.0)
        rest = sum(s * s for s in aux[1:])
        scip.addCons(rest <= aux[0] * aux[0], name=name)
    elif kind == "QR":
        scip.chgVarLb(aux[0], 0.0)
        scip.chgVarLb(aux[1], 0.0)
        rest = sum(s * s for s in aux[2:])
        scip.addCons(rest <= 2 * aux[0] * aux[1], name=name)
    else:
        raise CbfError(f"cone {kind} is not supported")


def build(pyscipopt, problem):
    scip = pyscipopt.Model()
    integers = set(problem["integers"])
    x = [
        scip.addVar(lb=None, vtype="I" if j in integers else "C", name=f"x{j}")
        for j in range(problem["n"])
    ]
    start = 0
    for c, (kind, dim) in enumerate(problem["var_cones"]):
        cone_row(scip, kind, x[start : start + dim], f"var{c}")
        start += dim
    rows = [problem["b"].get(i, 0.0) for i in range(problem["m"])]
    rows = [pyscipopt.Expr() + r for r in rows]
    for i, j, a in problem["a"]:
        rows[i] = rows[i] + a * x[j]
    start = 0
    for c, (kind, dim) in enumerate(problem["con_cones"]):
        cone_row(scip, kind, rows[start : start + dim], f"con{c}")
        start += dim
    objective = pyscipopt.quicksum(a * x[j] for j, a in problem["obj"].items())
    scip.setObjective(objective + problem["obj_const"], problem["sense"])
    return scip


def solve(pyscipopt, path, time_limit):
    scip = build(pyscipopt, read_cbf(path))
    scip.hideOutput()
    scip.setParam("limits/time", time_limit)
    scip.setParam("parallel/maxnthreads", 1)
    scip.setParam("lp/threads", 1)
    start = time.monotonic()
    scip.optimize()
    seconds = time.monotonic() - start
    status = scip.getStatus()
    objective = scip.getObjVal() if scip.getNSols() > 0 else None
    return status, objective, scip.getDualbound(), scip.getNNodes(), seconds


def machine():
    """The processor's model name and the number of cores, as mixcone's benches name them."""
    model = "unknown processor"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import os

    return f"{os.cpu_count()} cores of {model}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=pathlib.Path)
    parser.add_argument("--time-limit", type=float, default=60.0)
    args = parser.parse_args()
    try:
        import pyscipopt
    except ImportError:
        print("cblib_scip: needs pyscipopt (pip install pyscipopt)", file=sys.stderr)
        return 2
    print(f"# SCIP on {args.folder}\n")
    print(
        f"SCIP {pyscipopt.Model().version()} through pyscipopt {pyscipopt.__version__}, one thread, "
        f"time limit {args.time_limit:g} s. Regenerate with "
        f"`python3 benches/scip/cblib_scip.py {args.folder} --time-limit {args.time_limit:g}`.\n"
    )
    print(f"Machine: {machine()}.\n")
    print("| instance | status | objective | bound | nodes | seconds |")
    print("|---|---|---|---|---|---|")
    for path in sorted(args.folder.glob("*.cbf")):
        try:
            status, objective, bound, nodes, seconds = solve(pyscipopt, path, args.time_limit)
        except CbfError as e:
            print(f"cblib_scip: {e}", file=sys.stderr)
            continue
        shown = "-" if objective is None else f"{objective:.9f}"
        print(f"| {path.name} | {status} | {shown} | {bound:.9f} | {nodes} | {seconds:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
