# Fixtures of the pytest suite: where the tree and the command line are (ctest passes them), a
# command-line runner, and logs flown once per session.
import csv
import os
import subprocess

import numpy as np
import pytest

SOURCE_DIR = os.environ.get("HELISIM_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BINARY = os.environ.get("HELISIM_BINARY", os.path.join(SOURCE_DIR, "build", "tools", "helisim"))


def src(*parts):
    return os.path.join(SOURCE_DIR, *parts)


def cli(*args, check=True):
    """Runs the helisim command line; returns the CompletedProcess (text)."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"helisim {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}")
    return p


def read_csv_columns(path):
    """{name: float64 array} of a numeric CSV, each cell parsed by float() (exact for shortest text)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=np.float64).reshape(len(rows) - 1, len(header))
    return {n: data[:, i] for i, n in enumerate(header)}


def same_bits(a, b):
    """Equal bit for bit, NaN matching NaN (a CSV spells every NaN `nan`)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return False
    nan = np.isnan(a) & np.isnan(b)
    return bool(np.all(nan | (a.view(np.uint64) == b.view(np.uint64))))


@pytest.fixture(scope="session")
def helisim():
    import helisim as h
    return h


@pytest.fixture(scope="session")
def cli_default_log(tmp_path_factory):
    """scenarios/default.yaml flown by the command line: 60 s, seed 3."""
    out = tmp_path_factory.mktemp("cli_default")
    cli("run", src("scenarios", "default.yaml"), "--seed", 3, "--duration", 60, "--no-plots", "--force", "--out", out)
    return out
