"""The command line: results on standard output, exit status 2 and one line on bad input."""

import json
import re
import subprocess
import sys

import pytest

import replicate as rp
from replicate.cases import case
from replicate.cli import main


def test_simulate_json_matches_the_package(capsys):
    assert main(["simulate", "--case", "3", "--velocity", "800", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    c = case(3)
    assert out["depth_m"] == pytest.approx(
        rp.simulate(c.projectile, c.target, 800.0, forcing=c.forcing).depth
    )


def test_sweep_writes_csv(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    assert (
        main(
            [
                "sweep",
                "--case",
                "5",
                "--velocities",
                "400:1200:200",
                "--out",
                str(out),
                "--no-abrasion",
            ]
        )
        == 0
    )
    assert len(out.read_text().splitlines()) == 1 + 5


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--case", "4", "--velocity", "800"],
        ["simulate", "--case", "3", "--velocity", "-800"],
        ["simulate", "--case", "3"],
        ["sweep", "--case", "3", "--velocities", "1200:400:50"],
        ["sweep", "--case", "3", "--velocities", "fast"],
        ["simulate", "--case", "3", "--velocity", "800", "--dt", "0"],
        ["nonsense"],
        [],
    ],
)
def test_bad_arguments_exit_2_with_one_line(argv):
    proc = subprocess.run(
        [sys.executable, "-m", "replicate", *argv], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("replicate: error: "), proc.stderr


def run(*argv, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "replicate", *argv],
        capture_output=True,
        text=True,
        cwd=cwd,
        check=False,
    )


def test_simulate_shows_valid_and_reason(capsys):
    assert main(["simulate", "--case", "3", "--velocity", "800", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["valid"] is True and out["reason"] == "stopped"
    assert out["tip_depth_m"] <= out["depth_m"]
    assert main(["simulate", "--case", "3", "--velocity", "800"]) == 0
    assert capsys.readouterr().out.rstrip().endswith("stopped after 1.876 ms (232 steps), valid")


def test_sweep_carries_valid_and_reason(tmp_path):
    out = tmp_path / "sweep.csv"
    assert main(["sweep", "--case", "3", "--velocities", "400,800", "--out", str(out)]) == 0
    header = out.read_text().splitlines()[0].split(",")
    assert {"valid", "reason", "tip_depth_m"} <= set(header)


@pytest.mark.parametrize(
    "velocities, message",
    [
        (
            "400:1200:1e-9",
            r"asks for 800,000,000,001 runs, more than the 10,000 allowed",
        ),  # was: 5.8 TiB, traceback
        ("400:1200:0", r"STEP > 0"),
        ("400:1200:-50", r"STEP > 0"),
        ("1200:400:50", r"STOP >= START"),
        ("400:1200", r"START:STOP:STEP"),
        ("400:inf:50", r"START:STOP:STEP"),
        (",".join(["500"] * 10_001), r"lists 10,001 values, more than 10,000"),
    ],
)
def test_sweep_refuses_bad_ranges_before_running(velocities, message):
    proc = run("sweep", "--case", "3", "--velocities", velocities)
    assert proc.returncode == 2 and proc.stdout == ""
    assert len(proc.stderr.strip().splitlines()) == 1
    assert re.search(message, proc.stderr), proc.stderr


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda d: d / "missing" / "x.csv", r"the folder '.*missing' does not exist"),
        (lambda d: d, r"is a directory; give a file name"),
    ],
)
def test_sweep_refuses_unwritable_out(tmp_path, make, message):
    proc = run("sweep", "--case", "3", "--velocities", "400,800", "--out", str(make(tmp_path)))
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith(f"replicate: error: --out '{make(tmp_path)}'"), proc.stderr
    assert re.search(message, proc.stderr), proc.stderr


def test_internal_errors_are_one_line_with_a_debug_hint(monkeypatch, capsys):
    from replicate import cli

    def broken(*_args, **_kwargs):
        return {}["no such key"]  # a bug, not an input error

    monkeypatch.setattr(cli, "simulate", broken)
    assert main(["simulate", "--case", "3", "--velocity", "800"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith("replicate: internal error: KeyError at test_cli.py:")
    assert err[0].endswith("(rerun with --debug for the traceback)")
    with pytest.raises(KeyError):
        main(["simulate", "--case", "3", "--velocity", "800", "--debug"])


def test_value_error_not_from_the_package_is_internal(monkeypatch, capsys):
    """Only the package's own input checks give exit 2; a ValueError from a library is a bug."""
    import numpy as np

    from replicate import cli

    monkeypatch.setattr(cli, "simulate", lambda *a, **k: np.array([1.0, 2.0]).reshape(3))
    assert main(["simulate", "--case", "3", "--velocity", "800"]) == 1
    assert "internal error: ValueError" in capsys.readouterr().err
