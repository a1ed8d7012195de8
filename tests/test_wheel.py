"""The package stands alone: a wheel built from the repository runs the paper's cases and checks its
data from any folder, without the repository's ``src/`` or ``data/``.

The wheel is built offline from a copy of the repository's package files (no build isolation, so
no download; the build's ``build/`` and ``*.egg-info`` stay in the temporary copy), installed with
``pip install --no-deps --target`` into a temporary folder, and run with this environment's
interpreter (for numpy, numba, frictionless, ...) with that folder first on ``PYTHONPATH`` and the
working directory elsewhere.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict:
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "repo"
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(REPO / name, src)
    shutil.copytree(REPO / "data", src / "data")
    # symlinks=True keeps replicate/datapackage -> ../../data as in git: the build must follow it
    shutil.copytree(
        REPO / "src" / "replicate",
        src / "src" / "replicate",
        symlinks=True,
        ignore=shutil.ignore_patterns("__pycache__"),
    )
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input", "-q"]
    subprocess.run(
        pip
        + [
            "wheel",
            ".",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "-w",
            str(tmp / "dist"),
        ],
        cwd=src,
        check=True,
        capture_output=True,
    )
    wheel = next((tmp / "dist").glob("abrasion_replication-*.whl"))
    site = tmp / "site"
    subprocess.run(
        pip + ["install", "--no-deps", "--no-index", "--target", str(site), str(wheel)],
        check=True,
        capture_output=True,
    )
    elsewhere = tmp / "elsewhere"
    elsewhere.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"} | {"PYTHONPATH": str(site)}
    return {"site": site, "cwd": elsewhere, "env": env}


def run(installed: dict, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, *args],
        cwd=installed["cwd"],
        env=installed["env"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )


def test_the_wheel_carries_the_data_as_files(installed):
    shipped = installed["site"] / "replicate" / "datapackage"
    assert shipped.is_dir() and not shipped.is_symlink()
    names = {p.name for p in shipped.iterdir()}
    assert {
        "datapackage.json",
        "shots.csv",
        "cases.csv",
        "paper_constants.csv",
        "second_transcription.csv",
        "mass_loss.csv",
    } <= names
    for name in names - {"README.md"}:
        assert (shipped / name).read_bytes() == (REPO / "data" / name).read_bytes(), name


def test_installed_package_is_not_the_repository(installed):
    proc = run(
        installed,
        "-c",
        "import replicate, replicate.data as d; print(replicate.__file__); print(d.DATA_DIR)",
    )
    assert proc.returncode == 0, proc.stderr
    module, data_dir = (Path(line).resolve() for line in proc.stdout.splitlines())
    site = installed["site"].resolve()
    assert module.is_relative_to(site) and data_dir.is_relative_to(site)
    assert not module.is_relative_to(REPO) and not data_dir.is_relative_to(REPO)


def test_installed_cli_simulates_and_checks_the_data(installed):
    proc = run(installed, "-m", "replicate", "data", "--check")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("data OK: datapackage.json and 5 tables in ")
    assert str(installed["site"].resolve()) in proc.stdout
    proc = run(
        installed, "-m", "replicate", "simulate", "--case", "3", "--velocity-m-s", "800", "--json"
    )
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["case"] == 3 and out["valid"] is True and 0.5 < out["depth_m"] < 1.0


def test_installed_distribution_name_and_version(installed):
    """The wheel is the abrasion-replication distribution; --version needs no metadata."""
    dist = next(installed["site"].glob("abrasion_replication-*.dist-info"))
    proc = run(installed, "-m", "replicate", "--version")
    assert proc.returncode == 0, proc.stderr
    version = proc.stdout.split()[-1]
    assert dist.name == f"abrasion_replication-{version}.dist-info"
