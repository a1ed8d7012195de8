"""Re-execute the book's notebooks in place, in this environment, with stable metadata.

Usage: python scripts/execute_notebooks.py [book/ | NOTEBOOK.ipynb ...]

Each notebook runs top to bottom in a fresh "python3" kernel with book/ as the working directory
(so book/matplotlibrc applies), execution counts come out as 1..N, and volatile metadata
(timestamps, interpreter version) is removed so that an unchanged notebook re-executes to an
unchanged file. Stops with the notebook's name and the error on the first failing cell.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

KERNELSPEC = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}


def clean(nb: nbformat.NotebookNode) -> None:
    """Drop metadata that changes from run to run; merge stream outputs that arrived in pieces."""
    nb.metadata = {"kernelspec": KERNELSPEC, "language_info": {"name": "python"}}
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        cell.metadata.pop("ExecuteTime", None)
        if cell.cell_type == "code":
            cell.outputs = coalesce_streams(cell.outputs)


def coalesce_streams(outputs: list) -> list:
    """Join consecutive stdout (or stderr) outputs: how a print is split depends on timing."""
    merged = []
    for out in outputs:
        if (out.output_type == "stream" and merged and merged[-1].output_type == "stream"
                and merged[-1].name == out.name):
            merged[-1].text += out.text
        else:
            merged.append(out)
    return merged


def execute(path: Path) -> float:
    nb = nbformat.read(path, as_version=4)
    nb.metadata["kernelspec"] = KERNELSPEC
    start = time.perf_counter()
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    clean(nb)
    nbformat.write(nb, path)
    return time.perf_counter() - start


def main(argv: list[str]) -> int:
    os.environ.pop("MPLBACKEND", None)  # figures must come out inline (image/png)
    targets = [Path(a) for a in argv] or [Path("book")]
    paths = sorted(p for t in targets for p in (t.glob("*.ipynb") if t.is_dir() else [t]))
    for path in paths:
        try:
            seconds = execute(path)
        except CellExecutionError as exc:
            print(f"error: {path} failed:\n{exc}", file=sys.stderr)
            return 1
        print(f"executed {path} in {seconds:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
