"""The command line: results on standard output, exit status 2 and one line on bad input.

Behaviour is tested in-process through ``replicate.cli.main`` (the same code ``python -m
replicate`` runs); a few subprocess tests check the real entry point, exit status and stderr.
"""

import io
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import replicate as rp
from replicate import cli
from replicate.cases import case
from replicate.cli import main
from replicate.predict import RangeWarning

SHOTS = Path(__file__).parent / "fixtures" / "own_shots.csv"
OWN = ["--mass-kg", "0.9", "--diameter-mm", "26.9", "--length-mm", "242", "--crh", "2"]
OWN += ["--fc-mpa", "40", "--target-density-kg-m3", "2370", "--moh", "5"]
#: The same as input-file keys.
OWN_FILE = dict(zip([a[2:].replace("-", "_") for a in OWN[::2]], map(float, OWN[1::2])))
CASE3 = ["--case", "3", "--velocity-m-s", "800"]


def run(*argv):
    """``python -m replicate`` in a separate process."""
    return subprocess.run(
        [sys.executable, "-m", "replicate", *argv], capture_output=True, text=True, check=False
    )


def own_projectile_and_target():
    projectile = rp.Projectile(0.9, 0.0269, 2.0, 0.242, 7850.0, 1481e6)  # the stated defaults
    return projectile, rp.Target(2370.0, 40e6, 5.0)


# --- the real entry point -----------------------------------------------------------------------


def test_version_without_installed_metadata():
    proc = run("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == f"replicate {rp.__version__}"


def test_bad_input_in_a_process_exits_2_with_one_line_and_no_traceback():
    proc = run("sweep", "--case", "3", "--velocities-m-s", "fast")
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("replicate: error: --velocities-m-s must be")


def test_simulate_in_a_process_prints_one_line_with_valid_and_reason():
    proc = run("simulate", *CASE3)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("case 3, Vs = 800.0 m/s, scheme godunov, abrasion on: depth ")
    assert proc.stdout.rstrip().endswith("stopped after 1.876 ms (232 steps), valid")


# --- in-process ---------------------------------------------------------------------------------


def test_simulate_json_matches_the_package_with_valid_and_reason(capsys):
    assert main(["simulate", *CASE3, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    c = case(3)
    res = rp.simulate(c.projectile, c.target, 800.0, forcing=c.forcing)
    assert out["depth_m"] == pytest.approx(res.depth)
    assert out["case"] == 3 and out["valid"] is True and out["reason"] == "stopped"
    assert out["tip_depth_m"] <= out["depth_m"]


def test_sweep_writes_csv_with_valid_and_reason(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    argv = ["sweep", "--case", "5", "--velocities-m-s", "400:1200:200", "--out", str(out)]
    assert main([*argv, "--no-abrasion"]) == 0
    assert capsys.readouterr().out == f"wrote 5 rows to {out}\n"
    lines = out.read_text().splitlines()
    assert len(lines) == 1 + 5
    assert {"case", "valid", "reason", "tip_depth_m"} <= set(lines[0].split(","))


@pytest.mark.parametrize(
    "argv, message",
    [
        (["simulate", "--case", "4", "--velocity-m-s", "800"], ""),
        (["simulate", "--case", "3", "--velocity-m-s", "-800"], "velocity"),
        (["simulate", "--case", "3"], "--velocity-m-s is required"),
        (["simulate", *CASE3, "--dt-s", "0"], "dt"),
        (["simulate", *CASE3, "--nodes", "10000000000"], "nodes must be at most"),
        (["simulate", *OWN[2:], "--velocity-m-s", "800"], "--mass-kg is required"),
        (["simulate", *CASE3, "--bogus", "1"], "--bogus"),
        (["simulate", *CASE3, "--input", "/nonexistent.toml"], "--input"),
        (["data", "--bogus"], "unrecognized arguments: --bogus"),
        (["nonsense"], "invalid choice"),
        ([], "required"),
        (["predict", "/nonexistent.csv"], "no such file"),
        # sweep's velocities, refused before any run
        (["sweep", "--case", "3"], "--velocities-m-s is required"),
        (["sweep", "--case", "3", "--velocities-m-s", "fast"], "START:STOP:STEP"),
        (
            ["sweep", "--case", "3", "--velocities-m-s", "400:1200:1e-9"],
            "asks for 800,000,000,001 runs, more than the 10,000 allowed",
        ),  # was: 5.8 TiB, traceback
        (["sweep", "--case", "3", "--velocities-m-s", "100:1e308:1e-300"], "infinitely many"),
        (["sweep", "--case", "3", "--velocities-m-s", "400:1200:0"], "STEP > 0"),
        (["sweep", "--case", "3", "--velocities-m-s", "400:1200:-50"], "STEP > 0"),
        (["sweep", "--case", "3", "--velocities-m-s", "1200:400:50"], "STOP >= START"),
        (["sweep", "--case", "3", "--velocities-m-s", "400:1200"], "START:STOP:STEP"),
        (["sweep", "--case", "3", "--velocities-m-s", "400:inf:50"], "START:STOP:STEP"),
        (
            ["sweep", "--case", "3", "--velocities-m-s", ",".join(["500"] * 10_001)],
            "lists 10,001 values, more than 10,000",
        ),
    ],
)
def test_every_bad_input_exits_2_with_one_line(capsys, argv, message):
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("replicate: error: "), captured.err
    assert message in lines[0]


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda d: d / "missing" / "x.csv", r"the folder '.*missing' does not exist"),
        (lambda d: d, r"is a directory; give a file name"),
    ],
)
def test_sweep_refuses_unwritable_out(tmp_path, capsys, make, message):
    argv = ["sweep", "--case", "3", "--velocities-m-s", "400,800", "--out", str(make(tmp_path))]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and len(captured.err.strip().splitlines()) == 1
    assert captured.err.startswith(f"replicate: error: --out '{make(tmp_path)}'"), captured.err
    assert re.search(message, captured.err), captured.err


@pytest.mark.skipif(not Path("/sys").is_dir(), reason="needs a read-only /sys")
def test_out_is_checked_by_opening_it_before_any_run(monkeypatch, capsys):
    monkeypatch.setattr(cli, "sweep", lambda *a, **k: pytest.fail("ran before checking --out"))
    argv = ["sweep", "--case", "3", "--velocities-m-s", "400,800", "--out", "/sys/x.csv"]
    assert main(argv) == 2
    assert "--out '/sys/x.csv' cannot be written" in capsys.readouterr().err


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
def test_bad_input_files_exit_2(tmp_path, capsys, table, message):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(table))
    assert main(["simulate", "--input", str(path), "--velocity-m-s", "800"]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert captured.out == "" and len(lines) == 1 and message in lines[0], captured.err


def test_internal_errors_are_one_line_with_a_debug_hint(monkeypatch, capsys):
    def broken(*_args, **_kwargs):
        return {}["no such key"]  # a bug, not an input error

    monkeypatch.setattr(cli, "simulate", broken)
    assert main(["simulate", *CASE3]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith("replicate: internal error: KeyError at test_cli.py:")
    assert err[0].endswith("(rerun with --debug for the traceback)")
    with pytest.raises(KeyError):
        main(["simulate", *CASE3, "--debug"])


def test_value_error_not_from_the_package_is_internal(monkeypatch, capsys):
    """Only the package's own input checks give exit 2; a ValueError from a library is a bug."""
    monkeypatch.setattr(cli, "simulate", lambda *a, **k: np.array([1.0, 2.0]).reshape(3))
    assert main(["simulate", *CASE3]) == 1
    assert "internal error: ValueError" in capsys.readouterr().err


# --- any projectile and target, input files, scheme options, --json -----------------------------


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


@pytest.mark.parametrize("velocities", [[400, 800], "400:800:400", 400])
def test_sweep_reads_velocities_from_an_input_file_as_a_list_text_or_number(
    tmp_path, capsys, velocities
):
    path = tmp_path / "shots.json"
    path.write_text(json.dumps({"case": 5, "velocity_m_s": 1, "velocities_m_s": velocities}))
    assert main(["sweep", "--input", str(path), "--no-abrasion"]) == 0
    rows = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert list(rows["striking_velocity_m_s"]) == [400.0, 800.0][: 1 if velocities == 400 else 2]


def test_scheme_options_reach_the_scheme_and_the_other_scheme_refuses_them(capsys):
    argv = ["simulate", *CASE3, "--scheme", "paper"]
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


def test_a_runs_warnings_reach_stderr_and_json(capsys):
    argv = ["simulate", "--case", "3", "--velocity-m-s", "1024", "--scheme", "paper"]
    assert main([*argv, "--nodes", "32", "--json"]) == 0
    captured = capsys.readouterr()
    warned = json.loads(captured.out)["warnings"]
    assert any("junction='printed'" in w for w in warned)  # the unloaded shank face
    assert all(f"replicate: warning: {w}" in captured.err for w in warned)


def test_compiling_is_announced_only_without_cached_kernels(tmp_path, monkeypatch, capsys):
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


def test_predict_cli_equals_python_and_prints_errors_and_warnings(tmp_path, capsys):
    out = tmp_path / "pred.csv"
    assert main(["predict", str(SHOTS), "--out", str(out), "--models", "forrestal,li_chen"]) == 0
    captured = capsys.readouterr()
    assert captured.out.startswith(f"wrote 3 rows to {out}\nerrors against depth_mm")
    assert re.search(r"li_chen_depth_mm +n = 2 +mean \|error\| +\d+\.\d %", captured.out)
    warned = [line for line in captured.err.splitlines() if line.startswith("replicate: warning:")]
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
def test_predict_cli_bad_table_exits_2(tmp_path, capsys, edit, message):
    bad = tmp_path / "bad.csv"
    bad.write_text(edit(SHOTS.read_text()))
    assert main(["predict", str(bad)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert captured.out == "" and len(lines) == 1 and message in lines[0], captured.err
