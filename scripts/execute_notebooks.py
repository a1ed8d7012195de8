"""Re-execute the book's notebooks in place, in this environment, with stable metadata.

Usage:
    python scripts/execute_notebooks.py [--jobs N] [book/ | NOTEBOOK.ipynb ...]          (write)
    python scripts/execute_notebooks.py [--jobs N] --check [book/ | NOTEBOOK.ipynb ...]  (compare)

Each notebook runs top to bottom in a fresh "python3" kernel with book/ as the working directory
(so book/matplotlibrc applies); volatile metadata (timestamps, interpreter version) is removed so
that an unchanged notebook re-executes to an unchanged file. ``--jobs N`` executes N notebooks at
a time, each in its own process; the files written are the same. A code cell tagged
"install-package" gets INSTALL_CELL with the repository URL and branch of _config.yml.

--check executes in a scratch copy of book/, writes nothing, and exits 1 at the first notebook (in
path order) that differs from the committed file (naming the first differing cell and field;
outputs of cells tagged nbval-ignore-output are not compared, as under nbval) or whose execution
rewrites a file of book/figures/. So CI can require that the committed outputs are the executor's.
Stops with the notebook's name and the error on the first failing cell.
"""

from __future__ import annotations

import argparse
import difflib
import json
import os
import shutil
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import nbformat
import yaml
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

ROOT = Path(__file__).resolve().parents[1]
KERNELSPEC = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
INSTALL_TAG = "install-package"
IGNORE_OUTPUT_TAG = "nbval-ignore-output"
INSTALL_CELL = """\
# Where the book's code is missing (Binder, Colab), install it; elsewhere this does nothing.
REPOSITORY, BRANCH = {url}, {branch}  # _config.yml's repository, set by `make notebooks`
try:
    import analysis, replicate.procedure  # noqa: F401 (book/analysis; the book's package)
except ImportError:
    import os, subprocess, sys
    if not os.path.isfile("../pyproject.toml"):  # Colab: only this notebook is here
        assert REPOSITORY, "_config.yml names no repository (repository: url:) to install from"
        subprocess.run(["git", "clone", "-q", "-b", BRANCH, REPOSITORY, "repo"], check=True)
        os.chdir("repo/book")  # as in the book build: book/matplotlibrc and book/figures
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", ".."], check=True)
    sys.path.insert(0, os.getcwd())"""


def install_cell_source(config: Path = ROOT / "_config.yml") -> str:
    """INSTALL_CELL with the repository URL and branch of `config` (_config.yml)."""
    repo = (yaml.safe_load(config.read_text(encoding="utf-8")) or {}).get("repository") or {}
    url = str(repo.get("url") or "").strip().removesuffix("/")
    branch = str(repo.get("branch") or "main")
    return INSTALL_CELL.format(url=json.dumps(url), branch=json.dumps(branch))


def clean(nb: nbformat.NotebookNode) -> None:
    """Drop metadata that changes from run to run; join consecutive stdout (or stderr) outputs,
    since how a print is split depends on timing."""
    kept = {k: v for k, v in nb.metadata.items() if k == "replicate"}
    nb.metadata = {"kernelspec": KERNELSPEC, "language_info": {"name": "python"}, **kept}
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        cell.metadata.pop("ExecuteTime", None)
        if cell.cell_type == "code":
            merged = []
            for out in cell.outputs:
                if merged and out.output_type == "stream" and merged[-1].get("name") == out.name:
                    merged[-1].text += out.text
                else:
                    merged.append(out)
            cell.outputs = merged


def executed(path: Path, workdir: Path | None = None) -> nbformat.NotebookNode:
    """The notebook at `path` executed in memory (in `workdir`, default its folder) and cleaned."""
    nb = nbformat.read(path, as_version=4)
    nb.metadata["kernelspec"] = KERNELSPEC
    for cell in nb.cells:
        if cell.cell_type == "code" and INSTALL_TAG in cell.metadata.get("tags", []):
            cell.source = install_cell_source()
    resources = {"metadata": {"path": str(workdir or path.parent)}}
    NotebookClient(nb, timeout=600, kernel_name="python3", resources=resources).execute()
    clean(nb)
    return nb


def first_difference(committed: str, fresh: str) -> str:
    """Where two notebook JSON texts first differ: the cell and field, and the two lines ("" if
    they differ only in the outputs of cells tagged nbval-ignore-output)."""
    if committed == fresh:
        return ""
    old, new = nbformat.reads(committed, as_version=4), nbformat.reads(fresh, as_version=4)
    for a, b in zip(old.cells, new.cells):
        if IGNORE_OUTPUT_TAG in a.metadata.get("tags", []) and a.cell_type == b.cell_type == "code":
            a.outputs = b.outputs  # differs between machines by design, as nbval is told
    if nbformat.writes(old) == nbformat.writes(new):
        return ""
    fields = ("cell_type", "source", "metadata", "execution_count", "outputs")
    pairs = enumerate(zip(old.cells, new.cells))
    cell = next(((i, a, f) for i, (a, b) in pairs for f in fields if a.get(f) != b.get(f)), None)
    where = "the notebook's metadata or format"
    if len(old.cells) != len(new.cells):
        where = f"number of cells: {len(old.cells)} committed, {len(new.cells)} executed"
    if cell:
        where = f"cell {cell[0]} ({cell[1].cell_type}), field {cell[2]!r}"
    lines = difflib.unified_diff(committed.splitlines(), fresh.splitlines(), n=0, lineterm="")
    diff = [ln[:200] for ln in lines if not ln.startswith(("---", "+++", "@@"))][:6]
    return where + "\n" + "\n".join(diff)


def snapshot(folder: Path) -> dict[str, bytes]:
    """The bytes of every file a notebook may write next to it (book/figures/), by name."""
    return {f.name: f.read_bytes() for f in sorted(folder.glob("*")) if f.is_file()}


def process(path: Path, check: bool) -> str | None:
    """Execute one notebook (write it, or with `check` compare it); None or the error message."""
    start = time.perf_counter()
    try:
        if not check:
            nbformat.write(executed(path), path)
            print(f"executed {path} in {time.perf_counter() - start:.1f} s", flush=True)
            return None
        with tempfile.TemporaryDirectory() as tmp:
            # a copy of the chapters' folder beside links to the rest of the repository: the
            # notebook runs exactly as in place, without touching the tree
            book = path.resolve().parent  # also for a bare name given from inside book/
            workdir = Path(tmp) / book.name
            for entry in book.parent.iterdir():
                if entry.name != book.name:
                    (Path(tmp) / entry.name).symlink_to(entry)
            shutil.copytree(book, workdir, ignore=shutil.ignore_patterns("*.ipynb", "_build"))
            before = snapshot(workdir / "figures")
            nb = executed(path, workdir)
            after = snapshot(workdir / "figures")
    except CellExecutionError as exc:
        return f"error: {path} failed:\n{exc}"
    changed = sorted(f for f in before.keys() | after.keys() if before.get(f) != after.get(f))
    if changed:
        return (
            f"error: re-executing {path} rewrites {', '.join(changed)} in book/figures/ "
            "(run `make notebooks` and commit)"
        )
    fresh = nbformat.writes(nb)
    diff = first_difference(path.read_text(encoding="utf-8"), fresh + "\n" * (fresh[-1:] != "\n"))
    if diff:
        return (
            f"error: {path} differs from its re-execution (run `make notebooks` and commit): "
            f"first difference in {diff}"
        )
    print(f"checked {path} in {time.perf_counter() - start:.1f} s: identical to its re-execution")
    return None


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("targets", nargs="*", type=Path, default=[Path("book")])
    parser.add_argument(
        "--check", action="store_true", help="compare with the committed files, write nothing"
    )
    parser.add_argument("--jobs", type=int, default=1, help="notebooks executed at a time")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs must be a positive integer, got {args.jobs}")
    os.environ.pop("MPLBACKEND", None)  # figures must come out inline (image/png)
    paths = sorted(p for t in args.targets for p in (t.glob("*.ipynb") if t.is_dir() else [t]))
    with ProcessPoolExecutor(args.jobs) as pool:
        # one job: in this process, stopping at the first failure; more: the first in path order
        run = map if args.jobs == 1 else pool.map
        for error in run(process, paths, [args.check] * len(paths)):
            if error:
                print(error, file=sys.stderr)
                pool.shutdown(cancel_futures=True)
                return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
