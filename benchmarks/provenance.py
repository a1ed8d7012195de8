"""What a set of benchmark results was measured on: the git commit and a hash of the kernel sources.

``make bench`` (``benchmarks/run.py``) records both in ``benchmarks/results.json``;
``tests/test_benchmarks.py`` recomputes :func:`kernel_sha256` and fails when the kernels changed
after the results were written. Both use this module, so the writer and the check cannot disagree
on which files count.
"""

from __future__ import annotations

import hashlib
import subprocess
from pathlib import Path

#: The repository root (this file is ``benchmarks/provenance.py``).
ROOT = Path(__file__).resolve().parents[1]

#: Sub-packages of ``src/replicate`` that nothing timed runs: the figures. (``studies/`` counts:
#: the calibration grid is timed.)
EXCLUDED_PACKAGES = ("figures",)
#: Top-level modules of ``src/replicate`` that nothing timed by the benchmarks runs: the command
#: line, the data layer (loading and checking the tables, digitising), the book's summary table,
#: the sympy rederivation and the analyses (validation studies, tip admissibility).
EXCLUDED_MODULES = (
    "__main__.py",
    "admissibility.py",
    "cli.py",
    "data.py",
    "datacheck.py",
    "derivation.py",
    "digitize.py",
    "summary.py",
    "validation.py",
)


def kernel_sources(root: Path = ROOT) -> list[Path]:
    """The Python files the timed code is built from, sorted by their path.

    Every ``*.py`` file under ``root/src/replicate`` (sub-packages included, so a new kernel module
    counts without editing this list) except the sub-packages :data:`EXCLUDED_PACKAGES` and the
    top-level modules :data:`EXCLUDED_MODULES`.

    Parameters
    ----------
    root : pathlib.Path
        Repository root.
    """
    package = Path(root) / "src" / "replicate"
    if not package.is_dir():
        raise ValueError(f"root must be the repository root, but {package} is not a directory")
    files = []
    for path in sorted(package.rglob("*.py")):
        rel = path.relative_to(package)
        if rel.parts[0] in EXCLUDED_PACKAGES or (
            len(rel.parts) == 1 and rel.name in EXCLUDED_MODULES
        ):
            continue
        files.append(path)
    return files


def kernel_sha256(root: Path = ROOT) -> str:
    """SHA-256 (hex) of :func:`kernel_sources`: each file's path relative to ``src/replicate`` and
    its bytes, in sorted order, so that renaming, adding or removing a file changes it too."""
    package = Path(root) / "src" / "replicate"
    digest = hashlib.sha256()
    for path in kernel_sources(root):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0")
        content = path.read_bytes()
        digest.update(len(content).to_bytes(8, "little") + content)
    return digest.hexdigest()


def _git(root: Path, *args: str) -> str:
    done = subprocess.run(
        ["git", *args], cwd=root, capture_output=True, text=True, check=True, timeout=30
    )
    return done.stdout.strip()


def git_state(root: Path = ROOT) -> dict:
    """The commit checked out (``git rev-parse HEAD``) and whether the working tree differs from it.

    Returns
    -------
    dict
        ``commit`` (hex), ``dirty`` (bool: a tracked file has uncommitted changes or a kernel
        source is not committed yet), ``dirty_kernel_sources`` (the :func:`kernel_sources` that
        differ from the commit, relative to ``root``).
    """
    root = Path(root)
    status = _git(root, "status", "--porcelain", "--untracked-files=no", "--no-renames")
    changed = {line[3:] for line in status.splitlines() if line.strip()}
    untracked = set(_git(root, "ls-files", "--others", "--exclude-standard").splitlines())
    kernels = {p.relative_to(root).as_posix() for p in kernel_sources(root)}
    return {
        "commit": _git(root, "rev-parse", "HEAD"),
        "dirty": bool(changed or (untracked & kernels)),
        "dirty_kernel_sources": sorted((changed | untracked) & kernels),
    }


def provenance(root: Path = ROOT) -> dict:
    """The record ``make bench`` writes into ``results.json`` under ``"provenance"``:
    :func:`git_state` plus ``kernel_sha256`` and ``kernel_sources`` (paths relative to ``root``)."""
    root = Path(root)
    return {
        **git_state(root),
        "kernel_sha256": kernel_sha256(root),
        "kernel_sources": [p.relative_to(root).as_posix() for p in kernel_sources(root)],
    }
