#!/usr/bin/env python3
"""Cut a folder of per-topic CSV files (ALFA) to the files and columns a map reads, for the fixtures.

  python3 scripts/cut_csv_folder.py IN_DIR OUT_DIR --files SUFFIX:col,col SUFFIX:col ... [--every N]

Each SUFFIX names the file ending in SUFFIX.csv; `%time` is always kept; rows are kept as they are
(every Nth data row with --every N; the first and last rows always).
"""
import argparse
import csv
import glob
import os


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--files", nargs="+", required=True)
    ap.add_argument("--every", type=int, default=1)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for spec in a.files:
        suffix, cols = spec.split(":")
        (path,) = glob.glob(os.path.join(a.inp, "*" + suffix + ".csv"))
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
        head = rows[0]
        keep = [0] + [head.index(c) for c in cols.split(",") if c]
        data = rows[1:]
        idx = sorted(set(list(range(0, len(data), a.every)) + [len(data) - 1]))
        with open(os.path.join(a.out, os.path.basename(path)), "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow([head[i] for i in keep])
            for r in idx:
                w.writerow([data[r][i] for i in keep])
        print(f"{os.path.basename(path)}: {len(idx)} of {len(data)} rows, {len(keep)} of {len(head)} columns")


if __name__ == "__main__":
    main()
