"""Helpers of the cross-platform checks (tests/win64, tests/aarch64), which
drive two builds of the FMU through tests/cross/driver.c.

  compare_runs.py outputs modelDescription.xml outputs.txt
      writes "<valueReference> <name>" for each causality="output" variable
      (model-description order) and prints the GUID (FMI 2.0) or the
      instantiation token (FMI 3.0, whose outputs are all Float64 scalars).
  compare_runs.py compare reference.csv other.csv LABEL
      passes when, for every output, max |other - reference| / peak |reference|
      <= 1e-12; prints whether the runs are bit-identical and which outputs
      differ, where first and by how much. Exit 1 on failure.
"""

import csv
import os
import re
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET

TOL = 1e-12
SKIP_EXIT = 77


def run_check(script, args, timeout):
    """For the pytest wrappers: runs a check script, skips the test with the
    script's SKIP line on exit 77, fails on any other non-zero exit, and
    returns (its report, the max relative difference it printed)."""
    import pytest

    run = subprocess.run(
        ["bash", str(script), *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        env={**os.environ, "PYTHON": sys.executable},
    )
    report = run.stdout + run.stderr
    if run.returncode == SKIP_EXIT:
        pytest.skip(
            next((line for line in report.splitlines() if line.startswith("SKIP")), f"skipped by {script}")
        )
    print(report)
    assert run.returncode == 0, report
    m = re.search(r"max relative difference \(to each output's peak\): (\S+)", report)
    assert m, report
    return report, float(m.group(1))


def outputs(model_description, out):
    root = ET.parse(model_description).getroot()
    with open(out, "w") as f:
        for v in root.find("ModelVariables"):
            # Real outputs only: the driver reads them with fmi2GetReal (the validity.* counts are Integer).
            if v.get("causality") == "output" and (v.find("Real") is not None or v.tag == "Float64"):
                f.write(f"{v.get('valueReference')} {v.get('name')}\n")
    print(root.get("guid") or root.get("instantiationToken"))


def load(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def bits(x):
    return struct.pack("<d", x)


def compare(reference, other, label):
    (h1, a), (h2, b) = load(reference), load(other)
    if h1 != h2 or len(a) != len(b):
        print(f"FAIL: shapes differ: {len(h1)}x{len(a)} vs {len(h2)}x{len(b)}")
        return 1
    if any(bits(r[0]) != bits(s[0]) for r, s in zip(a, b)):
        print("FAIL: time columns differ")
        return 1
    worst, differing = 0.0, []
    for j, name in enumerate(h1[1:], start=1):
        peak = max(abs(r[j]) for r in a)
        diff = max(abs(r[j] - s[j]) for r, s in zip(a, b))
        ndiff = sum(bits(r[j]) != bits(s[j]) for r, s in zip(a, b))
        rel = diff / peak if peak > 0 else (0.0 if diff == 0 else float("inf"))
        worst = max(worst, rel)
        if ndiff:
            first = next(i for i, (r, s) in enumerate(zip(a, b)) if bits(r[j]) != bits(s[j]))
            differing.append(name)
            print(
                f"  differs: {name}: {ndiff}/{len(a)} samples, first at t={a[first][0]:g} s, "
                f"max abs {diff:.3e}, max rel to peak ({peak:.3e}) {rel:.3e}"
            )
    print(
        f"{len(a)} samples x {len(h1) - 1} outputs; "
        + ("bit-identical: yes" if not differing else f"bit-identical: no ({len(differing)} outputs differ)")
    )
    print(f"max relative difference (to each output's peak): {worst:.3e} (limit {TOL:g})")
    if worst > TOL:
        print(f"FAIL: {label} and linux64 results differ by more than the limit")
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "outputs":
        outputs(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 5 and sys.argv[1] == "compare":
        sys.exit(compare(sys.argv[2], sys.argv[3], sys.argv[4]))
    else:
        sys.exit(__doc__)
