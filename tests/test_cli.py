"""The command line: results on standard output, exit status 2 and one line on bad input."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import replicate as rp
from replicate.cases import case
from replicate.cli import main
from replicate.predict import RangeWarning


def test_simulate_json_matches_the_package(capsys):
    assert main(["simulate", "--case", "3", "--velocity-m-s", "800", "--json"]) == 0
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
                "--velocities-m-s",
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
        ["simulate", "--case", "4", "--velocity-m-s", "800"],
        ["simulate", "--case", "3", "--velocity-m-s", "-800"],
        ["simulate", "--case", "3"],
        ["sweep", "--case", "3", "--velocities-m-s", "1200:400:50"],
        ["sweep", "--case", "3", "--velocities-m-s", "fast"],
        ["simulate", "--case", "3", "--velocity-m-s", "800", "--dt-s", "0"],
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
    assert main(["simulate", "--case", "3", "--velocity-m-s", "800", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["valid"] is True and out["reason"] == "stopped"
    assert out["tip_depth_m"] <= out["depth_m"]
    assert main(["simulate", "--case", "3", "--velocity-m-s", "800"]) == 0
    assert capsys.readouterr().out.rstrip().endswith("stopped after 1.876 ms (232 steps), valid")


def test_sweep_carries_valid_and_reason(tmp_path):
    out = tmp_path / "sweep.csv"
    assert main(["sweep", "--case", "3", "--velocities-m-s", "400,800", "--out", str(out)]) == 0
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
    proc = run("sweep", "--case", "3", "--velocities-m-s", velocities)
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
    proc = run("sweep", "--case", "3", "--velocities-m-s", "400,800", "--out", str(make(tmp_path)))
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith(f"replicate: error: --out '{make(tmp_path)}'"), proc.stderr
    assert re.search(message, proc.stderr), proc.stderr


def test_internal_errors_are_one_line_with_a_debug_hint(monkeypatch, capsys):
    from replicate import cli

    def broken(*_args, **_kwargs):
        return {}["no such key"]  # a bug, not an input error

    monkeypatch.setattr(cli, "simulate", broken)
    assert main(["simulate", "--case", "3", "--velocity-m-s", "800"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith("replicate: internal error: KeyError at test_cli.py:")
    assert err[0].endswith("(rerun with --debug for the traceback)")
    with pytest.raises(KeyError):
        main(["simulate", "--case", "3", "--velocity-m-s", "800", "--debug"])


def test_value_error_not_from_the_package_is_internal(monkeypatch, capsys):
    """Only the package's own input checks give exit 2; a ValueError from a library is a bug."""
    import numpy as np

    from replicate import cli

    monkeypatch.setattr(cli, "simulate", lambda *a, **k: np.array([1.0, 2.0]).reshape(3))
    assert main(["simulate", "--case", "3", "--velocity-m-s", "800"]) == 1
    assert "internal error: ValueError" in capsys.readouterr().err


# --- any projectile and target, input files, passthrough, --json, --version ---------------------

OWN = ["--mass-kg", "0.9", "--diameter-mm", "26.9", "--length-mm", "242", "--crh", "2"]
OWN += ["--fc-mpa", "40", "--target-density-kg-m3", "2370", "--moh", "5"]
#: The same as input-file keys.
OWN_FILE = dict(zip([a[2:].replace("-", "_") for a in OWN[::2]], map(float, OWN[1::2])))


def own_projectile_and_target():
    projectile = rp.Projectile(0.9, 0.0269, 2.0, 0.242, 7850.0, 1481e6)  # the stated defaults
    return projectile, rp.Target(2370.0, 40e6, 5.0)


def test_simulate_any_projectile_with_options_equals_python(capsys):
    argv = ["simulate", *OWN, "--crater", "--law", "sliding", "--nodes", "64"]
    assert main([*argv, "--friction", "0.1", "--velocity-m-s", "700", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    p, t = own_projectile_and_target()
    res = rp.simulate(
        p, t, 700.0, crater=True, law="sliding", friction=0.1, numerics=rp.Numerics(nodes=64)
    )
    assert out == json.loads(json.dumps(res.to_dict()))
    assert out["inputs"]["crater"] is True and out["numerics"]["nodes"] == 64


@pytest.mark.parametrize("suffix", [".toml", ".json"])
def test_input_file_equals_the_command_line(tmp_path, capsys, suffix):
    keys = OWN_FILE | {"scheme": "paper", "velocity_m_s": 600.0}
    path = tmp_path / f"shot{suffix}"
    if suffix == ".json":
        path.write_text(json.dumps(keys))
    else:
        path.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in keys.items()))
    assert main(["simulate", "--input", str(path), "--json"]) == 0
    from_file = json.loads(capsys.readouterr().out)
    assert main(["simulate", *OWN, "--scheme", "paper", "--velocity-m-s", "600", "--json"]) == 0
    assert from_file == json.loads(capsys.readouterr().out)
    assert main(["simulate", "--input", str(path), "--crh", "3", "--json"]) == 0  # line wins
    assert json.loads(capsys.readouterr().out)["inputs"]["projectile"]["crh"] == 3.0


def test_scheme_options_reach_the_scheme_and_the_other_scheme_refuses_them(capsys):
    argv = ["simulate", "--case", "3", "--velocity-m-s", "800", "--scheme", "paper"]
    assert main([*argv, "--junction", "pinned", "--nodes", "16", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["inputs"]["junction"] == "pinned"
    assert main([*argv, "--junction", "0.5"]) == 2
    assert "invalid choice" in capsys.readouterr().err
    assert main([*argv[:-2], "--junction", "pinned"]) == 2  # godunov has no junction
    assert "takes no option 'junction'" in capsys.readouterr().err


def test_sweep_json_round_trip(capsys):
    argv = ["sweep", *OWN, "--no-abrasion", "--velocities-m-s", "400,800", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    p, t = own_projectile_and_target()
    table = rp.sweep(p, t, [400.0, 800.0], abrasion=False)
    assert [r["depth_m"] for r in out["runs"]] == pytest.approx(list(table["depth_m"]), rel=1e-9)
    assert out["inputs"]["mass_kg"] == 0.9 and out["inputs"]["abrasion"] is False


def test_version_without_installed_metadata():
    proc = run("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == f"replicate {rp.__version__}"


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["simulate", "--case", "3", "--velocity-m-s", "800", "--nodes", "10000000000"],
            "nodes must be at most",
        ),
        (["sweep", "--case", "3", "--velocities-m-s", "100:1e308:1e-300"], "infinitely many"),
        (["simulate", *OWN[2:], "--velocity-m-s", "800"], "--mass-kg is required"),
        (["simulate", "--case", "3"], "--velocity-m-s is required"),
        (["simulate", "--case", "3", "--velocity-m-s", "800", "--bogus", "1"], "--bogus"),
        (["data", "--bogus"], "unrecognized arguments: --bogus"),
        (
            ["simulate", "--case", "3", "--velocity-m-s", "8", "--input", "/nonexistent.toml"],
            "--input",
        ),
        (["predict", "/nonexistent.csv"], "no such file"),
    ],
)
def test_every_bad_input_exits_2_with_one_line(argv, message):
    proc = run(*argv)
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("replicate: error: ") and message in lines[0]


@pytest.mark.skipif(not Path("/sys").is_dir(), reason="needs a read-only /sys")
def test_out_is_checked_by_opening_it_before_any_run(monkeypatch, capsys):
    from replicate import cli

    monkeypatch.setattr(cli, "sweep", lambda *a, **k: pytest.fail("ran before checking --out"))
    argv = ["sweep", "--case", "3", "--velocities-m-s", "400,800", "--out", "/sys/x.csv"]
    assert main(argv) == 2
    assert "--out '/sys/x.csv' cannot be written" in capsys.readouterr().err


def test_compiling_is_announced_only_without_cached_kernels(tmp_path, monkeypatch, capsys):
    from replicate import cli

    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setattr(cli, "_PACKAGE_DIR", tmp_path)
    cli._announce_compile("godunov")
    assert capsys.readouterr().err.startswith("replicate: compiling the numerical kernels")
    cache = tmp_path / "schemes" / "__pycache__"
    cache.mkdir(parents=True)
    (cache / "godunov._rates-257.py311.nbi").write_bytes(b"")
    cli._announce_compile("godunov")
    assert capsys.readouterr().err == ""


# --- predict ------------------------------------------------------------------------------------

SHOTS = Path(__file__).parent / "fixtures" / "own_shots.csv"


def test_predict_cli_equals_python_and_prints_errors_and_warnings(tmp_path):
    import pandas as pd

    out = tmp_path / "pred.csv"
    proc = run("predict", str(SHOTS), "--out", str(out), "--models", "forrestal,li_chen")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"wrote 3 rows to {out}\nerrors against depth_mm")
    assert re.search(r"li_chen_depth_mm +n = 2 +mean \|error\| +\d+\.\d %", proc.stdout)
    warned = [line for line in proc.stderr.splitlines() if line.startswith("replicate: warning:")]
    assert len(warned) == 5 and sum("f_c outside" in w for w in warned) == 1
    shots = pd.read_csv(SHOTS, dtype=str, keep_default_na=False)
    with pytest.warns(RangeWarning):
        python = rp.predict(shots, ["forrestal", "li_chen"])
    written = pd.read_csv(out)
    for col in ("forrestal_depth_mm", "li_chen_depth_mm", "recommended_depth_mm"):
        np.testing.assert_array_equal(written[col], python[col])
    assert list(written["note"]) == list(pd.read_csv(SHOTS)["note"])


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda text: text.replace("crh,", "nose,"), "missing required column(s) crh"),
        (lambda text: text.replace("A2,1.2,", "A2,heavy,"), "column mass_kg, row 2: 'heavy'"),
    ],
)
def test_predict_cli_bad_table_exits_2(tmp_path, edit, message):
    bad = tmp_path / "bad.csv"
    bad.write_text(edit(SHOTS.read_text()))
    proc = run("predict", str(bad))
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr


@pytest.mark.parametrize(
    "table, message",
    [
        ({"case": 3, "mass_kg": "abc"}, "mass_kg must be a finite number, got 'abc'"),
        ({"case": 3, "nodes": 1.5}, "nodes must be an integer >= 4, got 1.5"),
        ({"case": 3, "crater": "yes"}, "crater must be True or False"),
        ({"case": 3, "bogus_key": 1}, "unknown key 'bogus_key'"),
        ({**OWN_FILE, "forcing_b_pa_s_m": 3}, "--forcing-a-mpa is required"),
        ([3], "must be a .toml or .json table"),
    ],
)
def test_bad_input_files_exit_2(tmp_path, table, message):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(table))
    proc = run("simulate", "--input", str(path), "--velocity-m-s", "800")
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr


def test_a_runs_warnings_reach_stderr_and_json(capsys):
    argv = [
        "simulate",
        "--case",
        "3",
        "--velocity-m-s",
        "1024",
        "--scheme",
        "paper",
        "--nodes",
        "32",
    ]
    assert main([*argv, "--json"]) == 0
    captured = capsys.readouterr()
    warned = json.loads(captured.out)["warnings"]
    assert any("junction='printed'" in w for w in warned)  # the unloaded shank face
    assert all(f"replicate: warning: {w}" in captured.err for w in warned)
