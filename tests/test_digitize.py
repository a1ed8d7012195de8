"""Tests of scripts/digitize.py on SYNTHETIC fixtures (tests/fixtures/synthetic_*.csv).

Every import writes into a copy of data/ under tmp_path; the real data/ is never modified.
"""

from __future__ import annotations

import hashlib
import importlib.util
import multiprocessing
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from replicate import data

_SPEC = importlib.util.spec_from_file_location(
    "digitize", Path(__file__).parents[1] / "scripts" / "digitize.py"
)
digitize = importlib.util.module_from_spec(_SPEC)
sys.modules["digitize"] = digitize  # the concurrent-import test's worker processes find it
_SPEC.loader.exec_module(digitize)
main = digitize.main

FIX = Path(__file__).parent / "fixtures"
SET3 = "forrestal1996_62.8MPa_0.478kg"
#: Trials of the concurrent-import test (10 of 10 pass in a manual run with TRIALS = 10).
TRIALS = int(os.environ.get("REPLICATE_LOCK_TRIALS", "3"))


@pytest.fixture
def copy(tmp_path: Path) -> Path:
    dst = tmp_path / "data"
    shutil.copytree(data.DATA_DIR, dst)
    return dst


@pytest.fixture(scope="module")
def imported_once(tmp_path_factory) -> Path:
    dst = tmp_path_factory.mktemp("imported") / "data"
    shutil.copytree(data.DATA_DIR, dst)
    digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=dst)
    return dst


@pytest.fixture
def imported(imported_once, tmp_path) -> Path:
    """A copy of data/ into which synthetic_wpd_velocity.csv was imported (3 rows)."""
    dst = tmp_path / "imported"
    shutil.copytree(imported_once, dst)
    return dst


def test_import_velocity_fraction(copy):
    before = (data.DATA_DIR / "mass_loss.csv").read_bytes()
    rows = digitize.import_wpd(
        FIX / "synthetic_wpd_velocity.csv",
        SET3,
        "SYNTHETIC test fixture",
        figure="synthetic figure",
        data_dir=copy,
    )
    assert list(rows["striking_velocity_m_s"]) == [500.0, 800.0, 1000.0]
    assert list(rows["mass_loss"]) == [0.01, 0.02, 0.03]
    assert set(rows["paper_case"]) == {3}  # taken from the set
    assert set(rows["reference_key"]) == {"forrestal1996"}
    assert set(rows["method"]) == {"digitized"} and set(rows["digitized_from"]) == {
        "synthetic figure"
    }
    digest = hashlib.sha256((FIX / "synthetic_wpd_velocity.csv").read_bytes()).hexdigest()
    assert set(rows["input_sha256"]) == {digest}
    assert list(rows["input_line"]) == [1, 2, 3]
    assert list(rows["raw_y"]) == ["0.01", "0.02", "0.03"]
    loaded = data.load("mass_loss", copy)
    assert len(loaded) == 3 and list(loaded["point_id"]) == list(rows["point_id"])
    assert data.validate(copy)["mass_loss"] == 3
    assert (data.DATA_DIR / "mass_loss.csv").read_bytes() == before  # the real table is untouched


def test_import_header_velocity_squared_percent(imported):
    rows = digitize.import_wpd(
        FIX / "synthetic_wpd_header.csv",
        "frew1998_58.7MPa_0.478kg",
        "SYNTHETIC",
        x="velocity_squared",
        x_unit="km^2/s^2",
        y_unit="percent",
        paper_case=5,
        data_dir=imported,
    )
    assert list(rows["striking_velocity_m_s"]) == pytest.approx([500.0, 800.0], rel=1e-12)
    assert list(rows["mass_loss"]) == pytest.approx([0.01, 0.02], rel=1e-12)
    assert list(rows["input_line"]) == [3, 4]
    assert set(rows["paper_case"]) == {5} and set(rows["reference_key"]) == {"frew1998"}
    # appended after the 3 rows of the first file
    assert list(data.load("mass_loss", imported)["input_line"]) == [1, 2, 3, 3, 4]


def test_same_file_twice_is_refused(imported):
    with pytest.raises(
        ValueError,
        match=r"synthetic_wpd_velocity.csv: 3 of 3 points are already in "
        r"mass_loss.csv for set 'forrestal1996_62.8MPa_0.478kg'",
    ):
        digitize.import_wpd(
            FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=imported
        )
    assert len(data.load("mass_loss", imported)) == 3


@pytest.mark.parametrize(
    "text, y_unit",
    [
        ("500,0.01\r\n800,0.02\r\n1000,0.03\r\n", "fraction"),  # CRLF line endings
        ("X,Y\n500,0.01\n800,0.02\n1000,0.03\n", "fraction"),  # WebPlotDigitizer's header
        ("500,1\n800,2\n1000,3\n", "percent"),  # the same points in percent
        ("\ufeff500,0.010000001\n", "fraction"),  # BOM, one point within the tolerance
    ],
)
def test_same_points_in_another_file_are_refused(tmp_path, imported, text, y_unit):
    f = tmp_path / "synthetic_again.csv"
    f.write_bytes(text.encode("utf-8"))
    before = (imported / "mass_loss.csv").read_bytes()
    with pytest.raises(
        ValueError, match=r"synthetic_again.csv: \d of \d points are already in mass_loss.csv"
    ):
        digitize.import_wpd(f, SET3, "SYNTHETIC", data_dir=imported, y_unit=y_unit)
    assert (imported / "mass_loss.csv").read_bytes() == before


def test_failed_validation_writes_nothing_and_retry_works(copy):
    """A problem found only by validating the whole package leaves mass_loss.csv untouched."""
    cases = copy / "cases.csv"
    good = cases.read_bytes()
    cases.write_bytes(good.replace(b",530e6,", b",531e6,"))  # disagrees with paper_constants.csv
    before = (copy / "mass_loss.csv").read_bytes()
    with pytest.raises(
        ValueError,
        match=r"synthetic_wpd_velocity.csv: the data package with the new "
        r"rows is not valid, nothing written: cases.csv row 2 \(line 3\), column forcing_A_Pa",
    ):
        digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=copy)
    assert (copy / "mass_loss.csv").read_bytes() == before
    cases.write_bytes(good)  # the retry is not refused as "already imported"
    rows = digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=copy)
    assert len(rows) == 3 and len(data.load("mass_loss", copy)) == 3


def test_write_is_atomic(copy, monkeypatch):
    """If the write fails midway, the table keeps its old content and no temporary file stays."""
    before = (copy / "mass_loss.csv").read_bytes()

    def fail(*_args):
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(digitize.os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=copy)
    assert (copy / "mass_loss.csv").read_bytes() == before
    left = sorted(p.name for p in copy.iterdir() if p.name.startswith("."))
    assert left in ([], [digitize.LOCK_NAME])  # the lock file stays: removing it would race


def test_nul_byte_in_input_is_refused(tmp_path, copy):
    f = tmp_path / "synthetic_nul.csv"
    f.write_bytes(b"500,0.01\x00\n")
    with pytest.raises(ValueError, match=r"synthetic_nul.csv line 1: holds a NUL byte"):
        digitize.import_wpd(f, SET3, "SYNTHETIC", data_dir=copy)


@pytest.mark.parametrize(
    "name, message",
    [
        ("synthetic_bad_empty.csv", r"synthetic_bad_empty.csv line 1: the file is empty"),
        (
            "synthetic_bad_columns.csv",
            r"synthetic_bad_columns.csv line 2: 3 columns, expected 2 \(x, y\)",
        ),
        (
            "synthetic_bad_text.csv",
            r"synthetic_bad_text.csv line 2, column 2 \(y\): 'abc' is not a number",
        ),
        (
            "synthetic_bad_negative.csv",
            r"synthetic_bad_negative.csv line 2, column 1 \(x\): -5 is negative",
        ),
        (
            "synthetic_bad_nonfinite.csv",
            r"synthetic_bad_nonfinite.csv line 2, column 1 \(x\): 'nan' is not a finite number",
        ),
        (
            "synthetic_bad_above_one.csv",
            (
                r"synthetic_bad_above_one.csv: the data package with the new rows is not valid, "
                r"nothing written: mass_loss.csv row 2 \(line 3\), column mass_loss: '1.5': "
                r"constraint error \(constraint \"maximum\" is \"1\".* \(the point of line 2\)$"
            ),
        ),
    ],
)
def test_malformed_fixtures_are_refused(copy, name, message):
    before = (copy / "mass_loss.csv").read_bytes()
    with pytest.raises(ValueError, match=message) as err:
        digitize.import_wpd(FIX / name, SET3, "SYNTHETIC", data_dir=copy)
    assert "\n" not in str(err.value)
    assert (copy / "mass_loss.csv").read_bytes() == before


def test_header_only(tmp_path, copy):
    f = tmp_path / "synthetic_header_only.csv"
    f.write_text("X,Y\n", encoding="utf-8")
    with pytest.raises(
        ValueError, match=r"synthetic_header_only.csv: no data line after the header"
    ):
        digitize.import_wpd(f, SET3, "SYNTHETIC", data_dir=copy)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (
            {"set_name": "no_such_set"},
            r"unknown set 'no_such_set' \(known sets: forrestal1994_23MPa_13kg_crh3",
        ),
        (
            {"paper_case": 5},
            (
                r"not valid, nothing written: mass_loss.csv row 1 \(line 2\), column paper_case: "
                r"5 but the shots of set 'forrestal1996_62.8MPa_0.478kg' have paper_case 3 \(the "
                r"point of line 1\)$"
            ),
        ),
        (
            {"reference_key": "nobody2020"},
            r"column reference_key: 'nobody2020': constraint error \(constraint \"enum\"",
        ),
        ({"source": "  "}, r"source must be one non-empty line"),
        (
            {"x_unit": "km/s"},
            (
                r"column striking_velocity_m_s: '500000.0': constraint error "
                r"\(constraint \"maximum\" is \"3000\".* \(the point of line 1\)$"
            ),
        ),
    ],
)
def test_bad_arguments_are_refused(copy, kwargs, message):
    args = {"set_name": SET3, "source": "SYNTHETIC", "data_dir": copy} | kwargs
    with pytest.raises(ValueError, match=r"synthetic_wpd_velocity.csv(:| line)") as err:
        digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", **args)
    assert re.search(message, str(err.value)), str(err.value)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"x_unit": "ft/s"}, "x_unit must be one of 'm/s', 'km/s', got 'ft/s'"),
        ({"x": "velocity_squared"}, "x_unit must be one of 'm^2/s^2', 'km^2/s^2', got 'm/s'"),
        ({"x": "speed"}, "x must be one of 'velocity', 'velocity_squared', got 'speed'"),
        ({"y_unit": "permille"}, "y_unit must be one of 'fraction', 'percent', got 'permille'"),
    ],
)
def test_unknown_quantity_or_unit_is_refused(copy, kwargs, message):
    with pytest.raises(ValueError) as err:
        digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, "S", data_dir=copy, **kwargs)
    assert str(err.value) == message


def test_cli_digitize(copy, capsys):
    argv = [
        str(FIX / "synthetic_wpd_header.csv"),
        "--set",
        SET3,
        "--source",
        "SYNTHETIC",
        "--x",
        "velocity_squared",
        "--x-unit",
        "km^2/s^2",
        "--y-unit",
        "percent",
        "--case",
        "3",
        "--figure",
        "synthetic",
        "--data-dir",
        str(copy),
    ]
    before = (copy / "mass_loss.csv").read_bytes()
    assert main(argv + ["--dry-run"]) == 0
    assert "dry run: 2 rows" in capsys.readouterr().out
    assert (copy / "mass_loss.csv").read_bytes() == before  # a dry run writes nothing
    assert main(argv) == 0
    assert "appended 2 rows" in capsys.readouterr().out
    assert len(data.load("mass_loss", copy)) == 2


def test_cli_bad_input_exits_2_with_one_line(copy):
    """A real process: exit status 2 and one line on stderr, no traceback."""
    script = Path(__file__).parents[1] / "scripts" / "digitize.py"
    bad = [
        str(FIX / "synthetic_bad_text.csv"),
        "--set",
        SET3,
        "--source",
        "S",
        "--data-dir",
        str(copy),
    ]
    proc = subprocess.run(
        [sys.executable, str(script), *bad], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert (
        proc.stderr.startswith("digitize: error: ")
        and "synthetic_bad_text.csv line 2" in proc.stderr
    )
    assert len(proc.stderr.strip().splitlines()) == 1


def test_missing_input_file_is_an_input_error(tmp_path, copy, capsys):
    missing = tmp_path / "synthetic_missing.csv"
    argv = [
        str(missing),
        "--set",
        SET3,
        "--source",
        "SYNTHETIC",
        "--data-dir",
        str(copy),
    ]
    assert main(argv) == 2
    assert capsys.readouterr().err.strip() == (
        f"digitize: error: {missing}: no such file (expected a WebPlotDigitizer CSV export)"
    )


def test_unwritable_data_folder_is_an_input_error(copy, monkeypatch):
    """Checked before anything is written (an installed package's data may be read-only)."""
    monkeypatch.setattr(digitize.os, "access", lambda *_args: False)  # the tests may run as root
    with pytest.raises(ValueError, match=r"cannot write .*mass_loss.csv \(permission denied\)"):
        digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=copy)
    rows = digitize.import_wpd(
        FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=copy, dry_run=True
    )
    assert len(rows) == 3


# --------------------------------------------------------------------------------------------
# issue 21: nothing lost


def _import_in_child(name, copy, barrier, queue):
    barrier.wait()  # both children start the import at the same moment
    try:
        rows = digitize.import_wpd(name, SET3, "SYNTHETIC", data_dir=copy)
        queue.put(("ok", len(rows)))
    except ValueError as exc:
        queue.put(("refused", str(exc)))


@pytest.mark.parametrize("same_file", [False, True])
def test_concurrent_imports_lose_nothing(tmp_path, same_file):
    """Two imports at once into one folder: both kept, or the second waits and refuses the
    first one's points as duplicates (issue 21: without the lock one run's rows were lost)."""
    mp = multiprocessing.get_context("fork")
    other = tmp_path / "synthetic_other.csv"
    other.write_text("600,0.015\n900,0.025\n1100,0.035\n", encoding="utf-8")
    files = (
        [FIX / "synthetic_wpd_velocity.csv"] * 2
        if same_file
        else [FIX / "synthetic_wpd_velocity.csv", other]
    )
    for trial in range(TRIALS):
        copy = tmp_path / f"data{trial}"
        shutil.copytree(data.DATA_DIR, copy)
        barrier, queue = mp.Barrier(2), mp.Queue()
        procs = [mp.Process(target=_import_in_child, args=(f, copy, barrier, queue)) for f in files]
        for p in procs:
            p.start()
        for p in procs:
            p.join(60)
        outcomes = sorted(queue.get(timeout=5)[0] for _ in procs)
        table = data.load("mass_loss", copy)
        if same_file:
            assert outcomes == ["ok", "refused"] and len(table) == 3, trial
        else:
            assert outcomes == ["ok", "ok"] and len(table) == 6, trial


def test_duplicates_inside_one_file_are_refused(tmp_path, copy):
    f = tmp_path / "synthetic_twice.csv"
    f.write_text("500,0.01\n800,0.02\n500.0001,0.01\n", encoding="utf-8")
    with pytest.raises(
        ValueError,
        match=r"synthetic_twice.csv: 1 points repeat an earlier point of the file"
        r" .*: line 3 = line 1$",
    ):
        digitize.import_wpd(f, SET3, "SYNTHETIC", data_dir=copy)
    assert len(data.load("mass_loss", copy)) == 0


def test_no_temporary_folder_is_left_and_stale_ones_are_removed(tmp_path, copy, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    # a folder a SIGKILLed import left (a process id that cannot be running) and a live one
    stale = tmp_path / f"replicate-digitize-{2**22 + 1}-abc"
    live = tmp_path / f"replicate-digitize-{os.getpid()}-xyz"
    stale.mkdir(), live.mkdir()
    (copy / ".mass_loss.csv.abc.tmp").write_text("half-written", encoding="utf-8")
    digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=copy)
    with pytest.raises(ValueError, match="already in mass_loss.csv"):
        digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, "SYNTHETIC", data_dir=copy)
    assert sorted(p.name for p in tmp_path.glob("replicate-digitize-*")) == [live.name]
    assert not (copy / ".mass_loss.csv.abc.tmp").exists()


def test_directory_and_huge_input_are_refused_up_front(tmp_path, copy):
    with pytest.raises(ValueError, match=r": is a directory \(expected a WebPlotDigitizer"):
        digitize.import_wpd(tmp_path, SET3, "SYNTHETIC", data_dir=copy)
    huge = tmp_path / "synthetic_huge.csv"
    with huge.open("wb") as fh:
        fh.truncate(200 * 2**20)  # 200 MB, sparse: refused from its size, never read
    with pytest.raises(ValueError, match=r"209,715,200 bytes, more than the 1,000,000"):
        digitize.import_wpd(huge, SET3, "SYNTHETIC", data_dir=copy, dry_run=True)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"figure": 123}, "figure"),
        ({"source": b"x"}, "source"),
        ({"data_dir": 123}, "data_dir"),
        ({"paper_case": "3"}, "paper_case"),
    ],
)
def test_wrong_argument_types_are_type_errors(copy, kwargs, name):
    args = {"source": "SYNTHETIC", "data_dir": copy} | kwargs
    with pytest.raises(TypeError, match=f"^{name} must be"):
        digitize.import_wpd(FIX / "synthetic_wpd_velocity.csv", SET3, **args)
    with pytest.raises(TypeError, match="^path must be a file path"):
        digitize.import_wpd(123, SET3, "SYNTHETIC", data_dir=copy)
