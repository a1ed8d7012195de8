"""Run the benchmarks (``make bench``): write ``benchmarks/results.json`` and print a summary.

The measurements are in :mod:`harness`, the summary in :mod:`report`, the record of what was
measured (git commit, hash of the kernel sources) in :mod:`provenance`. The record is taken before
the package is imported, so it describes the code that ran; if the kernel sources change during
the run, the results still describe that code, and ``tests/test_benchmarks.py`` flags them as
older than the tree.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import provenance  # benchmarks/ is not a package: imported from sys.path

RECORD = provenance.provenance()  # before harness imports (and numba compiles) the package

import harness  # after the record
import report

OUT = HERE / "results.json"


def main() -> int:
    res = harness.run_all(log=lambda line: print(line, flush=True))
    res["provenance"] = RECORD
    OUT.write_text(json.dumps(res, indent=1, allow_nan=False) + "\n")
    print()
    print(report.table(res))
    print(f"\nwrote {OUT.relative_to(HERE.parent)}")
    if provenance.kernel_sha256() != RECORD["kernel_sha256"]:
        print(
            "warning: the kernel sources changed while the benchmarks ran; the results describe "
            "them as they were at the start: run make bench again",
            file=sys.stderr,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
