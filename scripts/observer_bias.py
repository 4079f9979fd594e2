#!/usr/bin/env python3
"""How much of a constant sensor offset b stays in each dedicated observer's one-step error once it
has settled: e_ss = (1 - C (I - A + K C)^-1 K) b, for every single-output model of a bank file
(docs/fdi.md, "What the bank detects", drift faults). Scaled units; the ratio is unit-free.
Usage: python3 scripts/observer_bias.py scenarios/banks/okid.yaml   (python3 only, no packages)"""
import json
import sys


def parse_bank(path):
    """The models of a helisim bank file: dt, outputs and the A, C, K matrices (flow rows)."""
    models, cur, key = [], None, None
    for line in open(path):
        if line.startswith("  - format_version"):
            cur, key = {}, None
            models.append(cur)
            continue
        if cur is None:
            continue
        s = line.rstrip("\n")
        if s.startswith("    ") and not s.startswith("      ") and ":" in s:
            k, v = s.strip().split(":", 1)
            v = v.strip()
            key = k if v == "" else None
            cur[k] = [] if v == "" else (json.loads(v) if v.startswith("[") else v)
        elif s.startswith("      - [") and key:
            cur[key].append(json.loads(s.strip()[2:]))
    return models


def solve(M, b):
    """x with M x = b (Gaussian elimination with partial pivoting)."""
    n = len(M)
    A = [row[:] + [b[i]] for i, row in enumerate(M)]
    for i in range(n):
        p = max(range(i, n), key=lambda r: abs(A[r][i]))
        A[i], A[p] = A[p], A[i]
        for r in range(n):
            if r != i:
                f = A[r][i] / A[i][i]
                for c in range(i, n + 1):
                    A[r][c] -= f * A[i][c]
    return [A[i][n] / A[i][i] for i in range(n)]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    for m in parse_bank(sys.argv[1]):
        A, C, K = m["A"], m["C"], m["K"]
        if len(C) != 1:
            print(f"{m['outputs']}: not a single-output model, skipped")
            continue
        n = len(A)
        M = [[(1.0 if i == j else 0.0) - A[i][j] + K[i][0] * C[0][j] for j in range(n)] for i in range(n)]
        x = solve(M, [K[i][0] for i in range(n)])
        ess = 1.0 - sum(C[0][j] * x[j] for j in range(n))
        print(f"{m['outputs'][0]:8s} order {n:2d}  e_ss / b = {100 * ess:6.1f} %")


if __name__ == "__main__":
    main()
