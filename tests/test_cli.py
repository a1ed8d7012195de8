"""The command line: results on standard output, exit status 2 and one line on bad input."""

import json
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
    assert out["depth_m"] == pytest.approx(rp.simulate(c.projectile, c.target, 800.0, forcing=c.forcing).depth)


def test_sweep_writes_csv(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    assert main(["sweep", "--case", "5", "--velocities", "400:1200:200", "--out", str(out), "--no-abrasion"]) == 0
    assert len(out.read_text().splitlines()) == 1 + 5


@pytest.mark.parametrize("argv", [
    ["simulate", "--case", "4", "--velocity", "800"],
    ["simulate", "--case", "3", "--velocity", "-800"],
    ["simulate", "--case", "3"],
    ["sweep", "--case", "3", "--velocities", "1200:400:50"],
    ["sweep", "--case", "3", "--velocities", "fast"],
    ["simulate", "--case", "3", "--velocity", "800", "--dt", "0"],
    ["nonsense"],
    [],
])
def test_bad_arguments_exit_2_with_one_line(argv):
    proc = subprocess.run([sys.executable, "-m", "replicate", *argv], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("replicate: error: "), proc.stderr
