"""Tests of replicate.data and replicate.datacheck: the data package, its SI loading, its checks.

The Table Schema is checked by frictionless (``data.validate`` and a direct run below); the
project's own checks (units, plausibility, cross-table, provenance) by ``replicate.datacheck``.
Broken copies of the data are written to tmp_path only; the real data are never modified.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from replicate import cli, data, datacheck

REAL = data.DATA_DIR

CASE3_ROWS = {240, 246, 247, 254, 256, 258}
CASE5_ROWS = {71, 72, 74, 75, 76}
AERMET_ROWS = {73, 79, 82, 88, 93}
ROWS_58_7 = {71, 72, 73, 74, 75, 76, 77, 79, 80, 82, 88, 89, 90, 91, 92, 93}


@pytest.fixture(scope="module")
def shots() -> pd.DataFrame:
    return data.load("shots").set_index("compilation_row", drop=False)


@pytest.fixture
def copy(tmp_path: Path) -> Path:
    dst = tmp_path / "data"
    shutil.copytree(REAL, dst)
    return dst


def edit_csv(path: Path, line: int, column: str, value: str) -> None:
    """Set one cell of a CSV (line 1 = header) in a copy, keeping everything else verbatim."""
    import csv

    rows = list(csv.reader(path.read_text(encoding="utf-8").splitlines()))
    rows[line - 1][rows[0].index(column)] = value
    with path.open("w", encoding="utf-8", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows(rows)


@pytest.fixture(scope="module")
def package() -> tuple[dict, dict[str, pd.DataFrame]]:
    return data.read_descriptor(), {n: data.load(n) for n in data.TABLES}


def problems(package, edit) -> list[str]:
    """The project's checks (datacheck) on the real package changed in memory by
    ``edit(desc, tables)`` (SI units): what data.validate reports once the schema is met."""
    desc, tables = json.loads(json.dumps(package[0])), {n: t.copy() for n, t in package[1].items()}
    edit(desc, tables)
    return datacheck.project_problems(desc, tables)


# --------------------------------------------------------------------------------------------
# the real tables


def test_every_table_loads_and_validates():
    assert data.validate() == {
        "shots": 96,
        "cases": 2,
        "paper_constants": 11,
        "second_transcription": 18,
        "mass_loss": 0,
    }
    for name in data.TABLES:
        assert isinstance(data.load(name), pd.DataFrame)


def test_mass_loss_has_no_rows():
    """No source of per-shot mass loss was reachable: adding rows must be a deliberate change."""
    ml = data.load("mass_loss")
    assert len(ml) == 0
    assert (REAL / "mass_loss.csv").read_text(encoding="utf-8").count("\n") == 1
    assert {
        "set",
        "paper_case",
        "striking_velocity_m_s",
        "mass_loss",
        "reference_key",
        "source",
        "method",
        "digitized_from",
    } <= set(ml.columns)


def test_shots_columns_and_dtypes(shots):
    expected = [
        "shot_id",
        "compilation_row",
        "set",
        "paper_case",
        "flags",
        "projectile_material",
        "projectile_uts_Pa",
        "projectile_yield_strength_Pa",
        "projectile_mass_kg",
        "projectile_diameter_m",
        "projectile_length_m",
        "crh",
        "projectile_density_kg_m3",
        "target_label",
        "target_density_kg_m3",
        "target_strength_Pa",
        "target_thickness_m",
        "target_face_area_m2",
        "striking_velocity_m_s",
        "depth_m",
        "cited_article",
        "reference_key",
        "compilation_author_label",
        "original_shot",
        "original_table",
    ]
    assert list(shots.columns) == expected
    assert str(shots["paper_case"].dtype) == "Int64"
    assert shots["shot_id"].is_unique and shots["compilation_row"].is_unique
    assert len(shots) == 96


def test_si_conversion_row_39(shots):
    r = shots.loc[39]
    assert r.striking_velocity_m_s == 800.0
    assert r.depth_m == pytest.approx(0.958, rel=1e-12)
    assert r.target_strength_Pa == pytest.approx(32.4e6, rel=1e-12)
    assert r.projectile_diameter_m == pytest.approx(0.0269, rel=1e-12)
    assert r.projectile_length_m == pytest.approx(0.2424, rel=1e-12)
    assert r.projectile_yield_strength_Pa == pytest.approx(1170e6, rel=1e-12)
    assert r.shot_id == "shot-039"


def test_shots_csv_keeps_published_units():
    header = (REAL / "shots.csv").read_text(encoding="utf-8").splitlines()[0].split(",")
    assert {
        "projectile_diameter_mm",
        "target_fc_MPa",
        "penetration_depth_mm",
        "cited_article",
        "compilation_row",
    } <= set(header)
    line39 = next(
        ln
        for ln in (REAL / "shots.csv").read_text(encoding="utf-8").splitlines()
        if ln.startswith("shot-039,")
    )
    assert ",32.4,1.83,1.47411726,800,958," in line39


def flags(shots, row):
    return set(filter(None, shots.loc[row, "flags"].split(";")))


def test_case3_shots(shots):
    case3 = shots[shots["paper_case"] == 3]
    assert set(case3.index) == CASE3_ROWS
    assert set(case3["set"]) == {"forrestal1996_62.8MPa_0.478kg"}
    assert set(case3["reference_key"]) == {"forrestal1996"}
    assert all("18(5), 465-476" in c for c in case3["cited_article"])
    for row in CASE3_ROWS:
        assert {"secondary_source", "generic_4340_strength", "concrete_labelled_grout"} <= flags(
            shots, row
        )
        assert shots.loc[row, "target_label"] == "Grout"
        assert shots.loc[row, "target_strength_Pa"] == pytest.approx(62.8e6)
    # the two fastest shots go less deep than 926 m/s: depth saturation (caveat 4)
    assert (
        shots.loc[246, "striking_velocity_m_s"] == 1024
        and shots.loc[247, "striking_velocity_m_s"] == 987
    )
    assert {row for row in CASE3_ROWS if "depth_saturation" in flags(shots, row)} == {246, 247}
    assert shots.loc[[246, 247], "depth_m"].max() < shots.loc[256, "depth_m"]


def test_case5_shots(shots):
    case5 = shots[shots["paper_case"] == 5]
    assert set(case5.index) == CASE5_ROWS
    assert set(case5["set"]) == {"frew1998_58.7MPa_0.478kg"}
    assert set(case5["reference_key"]) == {"frew1998"}
    assert set(case5["projectile_material"]) == {"4340 Rc 45"}
    assert (case5["projectile_mass_kg"] == 0.478).all()
    assert case5["projectile_yield_strength_Pa"].eq(1481e6).all()
    assert all(
        c.startswith("Frew, D.J., Forrestal, M.J., Cargile, J.D., 2006")
        for c in case5["cited_article"]
    )
    for row in CASE5_ROWS:
        assert flags(shots, row) == {
            "secondary_source",
            "credited_2006_probably_frew1998",
            "strength_differs_from_paper",
        }


def test_aermet_and_other_58_7_rows_are_kept_apart(shots):
    sel = shots[shots["target_strength_Pa"] == 58.7e6]
    assert set(sel.index) == ROWS_58_7
    assert {r for r in ROWS_58_7 if "aermet_steel" in flags(shots, r)} == AERMET_ROWS
    assert set(shots.index[shots["flags"].str.contains("aermet_steel")]) == AERMET_ROWS
    assert sel.loc[sorted(AERMET_ROWS), "paper_case"].isna().all()
    assert set(sel.loc[sorted(AERMET_ROWS), "set"]) == {
        "frew1998_58.7MPa_0.478kg_aermet",
        "frew1998_58.7MPa_1.62kg_aermet",
    }
    assert set(sel.loc[sorted(ROWS_58_7 - CASE5_ROWS - AERMET_ROWS), "set"]) == {
        "frew1998_58.7MPa_1.62kg"
    }
    assert all("credited_2006_probably_frew1998" in flags(shots, r) for r in ROWS_58_7)


def test_other_caveats_row_by_row(shots):
    assert set(shots.index[shots["flags"].str.contains("suspicious")]) == {261}
    assert set(shots.index[shots["flags"].str.contains("quoted_forrestal1994_shot14")]) == {52}
    assert set(shots.index[shots["flags"].str.contains("provenance_unresolved")]) == set(
        range(39, 56)
    )
    assert set(shots.loc[list(range(39, 56)), "reference_key"]) == {"forrestal2003"}
    assert shots["flags"].str.contains("secondary_source").all()
    assert set(shots.loc[list(range(56, 71)), "reference_key"]) == {"forrestal1994"}
    assert set(shots.loc[[78, 81, 83, 84, 85, 86, 87], "reference_key"]) == {"frew2006"}
    assert set(shots.loc[list(range(236, 277)), "reference_key"]) == {"forrestal1996"}
    assert shots["paper_case"].notna().sum() == len(CASE3_ROWS) + len(CASE5_ROWS)


def test_flags_come_from_the_vocabulary(shots):
    desc = data.read_descriptor()
    fld = data.field(data.resource(desc, "shots"), "flags")
    vocab = [v["value"] for v in fld["vocabulary"]]
    used = {t for f in shots["flags"] for t in f.split(";") if t}
    assert used == set(vocab)
    assert all(v["description"] for v in fld["vocabulary"])


def test_sets_are_homogeneous(shots):
    for _, grp in shots.groupby("set"):
        for col in (
            "projectile_material",
            "projectile_diameter_m",
            "crh",
            "target_density_kg_m3",
            "reference_key",
        ):
            assert grp[col].nunique() == 1, (grp["set"].iloc[0], col)
    assert shots["set"].nunique() == 18


def test_cases_table():
    cases = data.load("cases").set_index("case")
    assert list(data.load("cases").columns) == [
        "case",
        "label",
        "aggregate",
        "projectile_mass_kg",
        "projectile_diameter_m",
        "projectile_length_m",
        "crh",
        "projectile_density_kg_m3",
        "projectile_yield_strength_Pa",
        "target_density_kg_m3",
        "target_strength_Pa",
        "mohs",
        "forcing_A_Pa",
        "forcing_B_Pa_s_m",
        "forcing_C_kg_m3",
        "c0_s2_m2",
        "shots_set",
        "source",
    ]
    assert (
        cases.loc[3, "target_strength_Pa"] == 63e6 and cases.loc[5, "target_strength_Pa"] == 58.4e6
    )
    assert cases.loc[3, "mohs"] == 7 and cases.loc[5, "mohs"] == 3
    assert cases.loc[3, "forcing_A_Pa"] == 540e6 and cases.loc[5, "forcing_A_Pa"] == 530e6
    assert cases.loc[3, "c0_s2_m2"] == pytest.approx(0.13e-6) and cases.loc[
        5, "c0_s2_m2"
    ] == pytest.approx(0.067e-6)
    assert (cases["projectile_length_m"] / cases["projectile_diameter_m"]).round(9).eq(10).all()
    assert cases.loc[3, "shots_set"] == "forrestal1996_62.8MPa_0.478kg"
    assert cases.loc[5, "shots_set"] == "frew1998_58.7MPa_0.478kg"


def test_paper_constants():
    pc = data.load("paper_constants").set_index("name")
    assert pc.loc["p", "value"] == 0.0162 and pc.loc["q", "value"] == 0.805
    assert (
        pc.loc["c0_case3", "paper_value"] == 0.13 and pc.loc["c0_case3", "paper_unit"] == "s^2/km^2"
    )
    assert pc.loc["c0_case5", "value"] == pytest.approx(0.067e-6, rel=1e-12)
    assert pc.loc["A_case5", "value"] == 530e6 and pc.loc["C_case3", "value"] == 2300
    assert pc.loc["p", "case"] is pd.NA and pc.loc["A_case3", "case"] == 3


def test_descriptor_sources_and_units():
    desc = json.loads((REAL / "datapackage.json").read_text(encoding="utf-8"))
    assert desc["profile"] == "tabular-data-package"
    shots_sources = data.resource(desc, "shots")["sources"]
    assert shots_sources[0]["commit"] == "3463a15d33f619fd3677e362c449ff1576b4b937"
    assert (
        shots_sources[0]["sha256"]
        == "7a9bc4a8ae1b4ce3346ebbc05ca070e18a1bf0b84d7e89726cc001ad415acfac"
    )
    for res in desc["resources"]:
        assert res["profile"] == "tabular-data-resource" and res["sources"]
        for f in res["schema"]["fields"]:
            if f["type"] in ("integer", "number"):
                assert f["unit"]


def test_describe_and_schema():
    d = data.describe()
    assert list(d["name"]) == list(data.TABLES)
    assert dict(zip(d["name"], d["rows"])) == {
        "shots": 96,
        "cases": 2,
        "paper_constants": 11,
        "second_transcription": 18,
        "mass_loss": 0,
    }
    assert "3463a15d33f619fd3677e362c449ff1576b4b937" in d.loc[0, "sources"]
    fields = data.resource(data.read_descriptor(), "shots")["schema"]["fields"]
    loaded = {
        f["name"]: (data.loaded_name(f), data.UNITS[f["unit"]][0]) for f in fields if "unit" in f
    }
    assert loaded["penetration_depth_mm"] == ("depth_m", "m")
    assert loaded["target_fc_MPa"] == ("target_strength_Pa", "Pa")


def test_unknown_table():
    with pytest.raises(ValueError, match=r"unknown table 'shot' \(tables: shots, cases"):
        data.load("shot")


def test_project_does_not_read_shared():
    root = Path(__file__).parents[1]
    for mod in ("src/replicate/data.py", "src/replicate/datacheck.py", "scripts/digitize.py"):
        assert "shared" not in (root / mod).read_text(encoding="utf-8")


# --------------------------------------------------------------------------------------------
# the second transcription (provenance of case 5 and of the 51.0 MPa, 1.6 kg series)


def test_frictionless_validates_the_shipped_package():
    import frictionless

    report = frictionless.validate(str(REAL / "datapackage.json"))
    assert report.valid, report.flatten(["rowNumber", "fieldName", "type", "note"])
    assert len(report.tasks) == len(data.TABLES)


def test_second_transcription_matches_the_compilation(shots):
    tr = data.load("second_transcription")
    assert len(tr) == 18 and tr["shot"].is_unique
    for t in tr.itertuples(index=False):
        # the match is unique: exactly one shot of the series has this velocity and depth
        cands = shots[
            (shots["striking_velocity_m_s"] == t.striking_velocity_m_s)
            & ((shots["depth_m"] - t.depth_m).abs() < 1e-9)
        ]
        assert list(cands["compilation_row"]) == [t.compilation_row], t.shot
        assert cands["original_shot"].iloc[0] == t.shot
    frew = tr[tr["series"] == "FREW98"].set_index("compilation_row")
    assert set(frew.index) == CASE5_ROWS | (AERMET_ROWS & {73, 79, 93})
    assert (frew["target_strength_Pa"] == 58.4e6).all()  # the paper's 58.4 MPa, not 58.7
    assert set(frew.loc[sorted(CASE5_ROWS), "original_table"]) == {
        "Frew et al. 1998, Table 1 (p. 490)"
    }
    assert set(shots.loc[sorted(CASE5_ROWS), "original_shot"]) == {
        "1-0354",
        "1-0355",
        "1-0356",
        "1-0357",
        "1-0358",
    }
    for1996 = tr[tr["series"] == "FOR96"]
    assert set(for1996["compilation_row"]) == set(
        shots.index[shots["set"] == "forrestal1996_51.0MPa_1.6kg"]
    )
    # the 1.62 kg Frew shots are not in the transcription: their attribution stays open
    assert (
        shots.loc[shots["set"].str.startswith("frew1998_58.7MPa_1.62kg"), "original_shot"] == ""
    ).all()


def test_transcription_mismatch_is_reported(package):
    def edit(_desc, t):
        t["second_transcription"].loc[0, "depth_m"] = 0.288

    assert problems(package, edit) == [
        (
            "second_transcription.csv row 1 (line 2), column compilation_row: shot 1-0354 "
            "(442 m/s, 0.288 m) does not match shots.csv row 76 (442 m/s, 0.287 m)"
        )
    ]


def test_original_shot_must_agree_with_transcription(package):
    def edit(_desc, t):
        t["shots"].loc[t["shots"]["shot_id"] == "shot-076", "original_shot"] = "1-0359"

    found = "\n".join(problems(package, edit))
    assert "shots.csv compilation_row 76, column original_shot: '1-0359'" in found


# --------------------------------------------------------------------------------------------
# broken copies: the Table Schema (frictionless), every error reported with row and column


def test_negative_velocity(copy):
    edit_csv(copy / "shots.csv", 13, "striking_velocity_m_s", "-850")
    with pytest.raises(ValueError) as err:
        data.validate(copy)
    assert str(err.value).startswith(
        "shots.csv row 12 (line 13), column striking_velocity_m_s: '-850': constraint error"
    )
    assert 'constraint "minimum" is "0"' in str(err.value)


def test_every_schema_error_is_reported(copy):
    edit_csv(copy / "shots.csv", 13, "striking_velocity_m_s", "-850")
    edit_csv(copy / "shots.csv", 20, "paper_case", "4")
    edit_csv(copy / "cases.csv", 2, "case", "3.0")
    with pytest.raises(ValueError) as err:
        data.validate(copy)
    lines = str(err.value).splitlines()
    assert len(lines) == 4  # frictionless adds: the primary key of that row is then empty
    assert lines[1].startswith(
        "shots.csv row 19 (line 20), column paper_case: '4': constraint error"
    )
    assert lines[2].startswith("cases.csv row 1 (line 2), column case: '3.0': type error")


def test_text_in_number_column_on_load(copy):
    edit_csv(copy / "shots.csv", 5, "penetration_depth_mm", "deep")
    with pytest.raises(ValueError) as err:
        data.load("shots", copy)
    assert str(err.value) == (
        "shots.csv row 4 (line 5), column penetration_depth_mm: 'deep': type error "
        '(type is "number/default")'
    )
    edit_csv(copy / "cases.csv", 2, "case", "3.0")
    with pytest.raises(
        ValueError, match=r"^cases.csv row 1 \(line 2\), column case: '3.0': type error"
    ):
        data.load("cases", copy)


@pytest.mark.parametrize("value", ["nan", "inf", "-Infinity", "1e999"])
def test_non_finite_number_on_load(copy, value):
    """frictionless reads these as numbers (a range constraint would catch them; value has none):
    the loader refuses them, no measurement is one."""
    edit_csv(copy / "paper_constants.csv", 2, "value", value)
    with pytest.raises(
        ValueError,
        match=rf"^paper_constants.csv row 1 \(line 2\), column value: '{value}' is not a "
        "finite number$",
    ):
        data.load("paper_constants", copy)


def test_duplicated_shot(copy):
    path = copy / "shots.csv"
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    path.write_text("".join(lines + [lines[5]]), encoding="utf-8")
    with pytest.raises(ValueError) as err:
        data.validate(copy)
    assert str(err.value).startswith(
        "shots.csv row 97 (line 98), column shot_id: 'shot-043': unique error"
    )


def test_identical_row_except_primary_key(package):
    def edit(_desc, t):
        pc = t["paper_constants"]
        t["paper_constants"] = pd.concat(
            [pc, pc.iloc[[2]].assign(name="p_again")], ignore_index=True
        )

    assert problems(package, edit) == [
        (
            "paper_constants.csv row 12 (line 13), column name: the row repeats row 3 in every "
            "column but the primary key (a duplicated row)"
        )
    ]


def test_enum_and_flag_vocabulary(copy, package):
    def edit(_desc, t):
        t["shots"].loc[1, "flags"] = "secondary_source;secondary_source"

    assert problems(package, edit) == [
        "shots.csv row 2 (line 3), column flags: 'secondary_source' appears more than once"
    ]
    edit_csv(copy / "shots.csv", 3, "flags", "secondary_source;made_up")
    with pytest.raises(
        ValueError,
        match=r"^shots.csv row 2 \(line 3\), column flags: 'secondary_source;made_up': constraint error",
    ):
        data.validate(copy)


def test_required_cell_and_short_row(copy):
    edit_csv(copy / "shots.csv", 10, "cited_article", "")
    with pytest.raises(
        ValueError,
        match=r"^shots.csv row 9 \(line 10\), column cited_article: constraint error \(constraint \"required\"",
    ):
        data.validate(copy)
    path = copy / "cases.csv"
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    lines[2] = lines[2].rsplit(",", 1)[0] + "\n"
    path.write_text("".join(lines), encoding="utf-8")
    with pytest.raises(
        ValueError, match=r"^cases.csv row 2 \(line 3\), column source: missing cell"
    ):
        data.load("cases", copy)


def test_wrong_column_order(copy):
    path = copy / "cases.csv"
    path.write_text(
        path.read_text(encoding="utf-8").replace("case,label,", "label,case,", 1), encoding="utf-8"
    )
    with pytest.raises(
        ValueError,
        match=r"^cases.csv line 1 \(header\), column case: header 'label': incorrect label",
    ):
        data.load("cases", copy)


# --------------------------------------------------------------------------------------------
# broken copies: what the standard cannot say


def test_flag_vocabulary_and_pattern_must_agree(package):
    def edit(desc, _t):
        data.field(desc["resources"][0], "flags")["vocabulary"].append(
            {"value": "new_tag", "description": "added to the vocabulary, not to the pattern"}
        )

    assert problems(package, edit)[0].startswith(
        "datapackage.json resource shots, field flags: the pattern is not"
    )


def test_missing_source_in_descriptor(package):
    def edit(desc, _t):
        del desc["resources"][2]["sources"]

    assert problems(package, edit)[0].startswith(
        "datapackage.json resource paper_constants: 'sources' is missing or empty"
    )


def test_source_without_title_or_bad_commit(package):
    def edit(desc, _t):
        desc["resources"][0]["sources"][1]["title"] = " "
        desc["resources"][0]["sources"][0]["commit"] = "3463a15"

    assert problems(package, edit) == [
        "datapackage.json resource shots, source 1: commit '3463a15' is not a 40-digit hash",
        "datapackage.json resource shots, source 2: needs a non-empty 'title'",
    ]


def test_wrong_or_missing_unit_in_descriptor(copy):
    path = copy / "datapackage.json"
    desc = json.loads(path.read_text(encoding="utf-8"))
    fld = next(
        f for f in desc["resources"][0]["schema"]["fields"] if f["name"] == "penetration_depth_mm"
    )
    fld["unit"] = "m"
    path.write_text(json.dumps(desc), encoding="utf-8")
    with pytest.raises(
        ValueError,
        match=r"^datapackage.json resource shots, field penetration_depth_mm: unit 'm' is not the expected 'mm'",
    ):
        data.load("shots", copy)
    fld["unit"] = "mm"
    del desc["resources"][1]["schema"]["fields"][3]["unit"]
    path.write_text(json.dumps(desc), encoding="utf-8")
    with pytest.raises(
        ValueError,
        match=r"^datapackage.json resource cases, field projectile_mass_kg: numeric field without a 'unit'$",
    ):
        data.validate(copy)


def test_invalid_json(copy):
    (copy / "datapackage.json").write_text(
        '{"profile": "tabular-data-package",\n  oops}', encoding="utf-8"
    )
    with pytest.raises(ValueError, match=r"^datapackage.json line 2, column 3: invalid JSON"):
        data.validate(copy)


@pytest.mark.parametrize(
    "value, message",
    [
        ("0", r"column striking_velocity_m_s: 0 m/s; a shot needs a striking velocity > 0$"),
        (
            "0.85",
            r"column striking_velocity_m_s: 0.85 m/s looks like km/s \(values are in m/s; did you mean 850\?\)$",
        ),
    ],
)
def test_velocity_zero_or_in_km_s(package, value, message):
    def edit(_desc, t):
        t["shots"].loc[11, "striking_velocity_m_s"] = float(value)

    assert re.search(r"^shots.csv row 12 \(line 13\), " + message, problems(package, edit)[0])


def test_depth_in_m_in_a_mm_column(package):
    def edit(_desc, t):
        t["shots"].loc[11, "depth_m"] = 0.45 * 1e-3  # 0.45 in the mm column

    assert problems(package, edit)[0] == (
        "shots.csv row 12 (line 13), column penetration_depth_mm: 0.45 mm looks like metres "
        "(values are in mm; did you mean 450?)"
    )


def test_case_shorter_than_its_nose(package):
    def edit(_desc, t):
        t["cases"].loc[0, "projectile_length_m"] = 0.03

    assert re.search(
        r"^cases.csv row 1 \(line 2\), column projectile_length_m: length must be at least "
        r"the nose length 0.0336\d* m \(crh 3, diameter 0.0203 m\), got 0.03 \(the row in SI",
        problems(package, edit)[0],
    )


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda b: b"\xef\xbb\xbf" + b, r"^cases.csv line 1: starts with a UTF-8 byte-order mark"),
        (lambda b: b.replace(b"quartz", b"qu\x00rtz", 1), r"^cases.csv line 2: holds a NUL byte"),
    ],
)
def test_bom_and_nul_bytes_are_refused(copy, damage, message):
    path = copy / "cases.csv"
    path.write_bytes(damage(path.read_bytes()))
    for check in (data.load, lambda _name, d: data.validate(d)):
        with pytest.raises(ValueError, match=message):
            check("cases", copy)


def test_cross_check_cases_against_constants(copy, package):
    edit_csv(copy / "cases.csv", 3, "forcing_A_Pa", "531e6")
    data.load("cases", copy)  # the table alone loads: the check is the package's

    def edit(_desc, t):
        t["cases"].loc[1, "forcing_A_Pa"] = 531e6

    assert problems(package, edit)[0].startswith(
        "cases.csv row 2 (line 3), column forcing_A_Pa: 531000000 differs from A_case5"
    )


def test_cross_check_paper_constants_units(package):
    def edit(_desc, t):
        t["paper_constants"].loc[0, "value"] = 0.13

    assert problems(package, edit)[0].startswith(
        "paper_constants.csv row 1 (line 2), column value: 0.13 is not paper_value 0.13 "
        "s^2/km^2 in s^2/m^2"
    )


def test_cross_check_stray_paper_case(package):
    def edit(_desc, t):
        t["shots"].loc[0, "paper_case"] = 3

    found = "\n".join(problems(package, edit))
    assert "column paper_case: set 'forrestal2003_32-40MPa_0.9kg' mixes values" in found


# --------------------------------------------------------------------------------------------
# command line (all of it in replicate.cli)


def test_cli_lists_tables_and_checks(copy, capsys, monkeypatch):
    monkeypatch.chdir(copy.parent)  # the package's data, wherever the command runs
    assert cli.main(["data"]) == 0
    out = capsys.readouterr().out
    assert "shots                    96 rows" in out
    assert "3463a15d33f619fd3677e362c449ff1576b4b937" in out
    assert cli.main(["data", "--check", "--data-dir", str(copy)]) == 0
    assert capsys.readouterr().out.startswith("data OK")


def test_cli_check_lists_every_problem_without_traceback(copy):
    """A real process: exit status 1 and one line per problem on stderr, nothing on stdout."""
    edit_csv(copy / "shots.csv", 13, "striking_velocity_m_s", "-850")
    edit_csv(copy / "shots.csv", 14, "striking_velocity_m_s", "-851")
    proc = subprocess.run(
        [sys.executable, "-m", "replicate", "data", "--check", "--data-dir", str(copy)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 1 and proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 3 and "row 12 (line 13)" in lines[0] and "row 13 (line 14)" in lines[1]
    assert lines[2].endswith("2 problem(s) in " + str(copy))


@pytest.mark.parametrize("value", ["1-0354junk", "x1-0354", "LROD-2x"])
def test_original_shot_pattern_is_anchored(copy, value):
    """frictionless anchors a pattern as ^...$: an ungrouped alternation would let junk through."""
    line = next(
        k
        for k, ln in enumerate((copy / "shots.csv").read_text().splitlines(), 1)
        if ln.startswith("shot-077,")
    )
    edit_csv(copy / "shots.csv", line, "original_shot", value)
    with pytest.raises(
        ValueError,
        match=rf"column original_shot: '{value}': constraint error "
        r"\(constraint \"pattern\"",
    ):
        data.validate(copy)


# --------------------------------------------------------------------------------------------
# issue 21: refused with file, row and column, never a traceback; nothing fetched; any folder


def test_trailing_extra_column_is_named(copy):
    path = copy / "cases.csv"
    lines = path.read_text(encoding="utf-8").splitlines()
    path.write_text("\n".join([lines[0] + ",extra"] + [ln + ",1" for ln in lines[1:]]) + "\n")
    with pytest.raises(
        ValueError,
        match=r"^cases.csv line 1 \(header\), column extra: header 'extra': extra label",
    ):
        data.load("cases", copy)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d["resources"][1].update(path=["cases.csv"]), r"resource cases: path must be"),
        (
            lambda d: d["resources"][1].update(path="../../etc/passwd"),
            r"resource cases: path must be the name of a file in the data folder, got '\.\./",
        ),
        (lambda d: d["resources"][1].update(schema="schema.json"), r"resource cases: schema must"),
        (
            lambda d: d.update(profile="http://127.0.0.1:9/profile.json"),
            r"^datapackage.json: profile must be 'tabular-data-package', got 'http://127",
        ),
        (
            lambda d: d["resources"][0].update(profile="http://127.0.0.1:9/p.json"),
            r"resource shots: profile must be 'tabular-data-resource'",
        ),
        (
            lambda d: d["resources"][0].update(dialect="http://127.0.0.1:9/dialect.json"),
            r"resource shots: dialect must be an object",
        ),
    ],
)
def test_descriptor_that_points_elsewhere_is_refused(copy, edit, message):
    """Nothing outside the folder is opened and nothing is fetched: refused before frictionless."""
    path = copy / "datapackage.json"
    desc = json.loads(path.read_text(encoding="utf-8"))
    edit(desc)
    path.write_text(json.dumps(desc), encoding="utf-8")
    for call in (lambda: data.load("cases", copy), lambda: data.validate(copy)):
        with pytest.raises(ValueError, match=message):
            call()


@pytest.mark.parametrize("data_dir", [123, b"data", ["data"]])
def test_data_dir_of_the_wrong_type(data_dir):
    with pytest.raises(TypeError, match=r"^data_dir must be a folder path \(str or Path\)"):
        data.load("shots", data_dir)


def test_data_dir_that_is_no_folder(tmp_path):
    with pytest.raises(ValueError, match=r"^data_dir '.*nowhere' is not a folder"):
        data.validate(tmp_path / "nowhere")


def test_any_folder_name_validates(tmp_path, capsys):
    """frictionless read names like these as URLs or globs ('path ... is not safe', "'resources'
    is a required property"): it gets the descriptor as a dict and the folder as basepath."""
    dst = tmp_path / "what? hash#tag star* list[1]" / "data"
    shutil.copytree(REAL, dst)
    assert cli.main(["data", "--check", "--data-dir", str(dst)]) == 0
    assert capsys.readouterr().out.startswith("data OK")
    assert len(data.load("shots", dst)) == 96


def test_mass_in_grams_in_a_shot_row_is_named(package):
    def edit(_desc, t):
        t["shots"].loc[11, "projectile_mass_kg"] = 904.0

    found = problems(package, edit)[0]
    assert found.startswith(
        "shots.csv row 12 (line 13), column projectile_mass_kg: mass 904 kg: values are in kg"
    )
    assert "did you mean 904e-3 (g)?" in found


@pytest.mark.parametrize(("table", "column"), [("shots", "cited_article"), ("cases", "shots_set")])
def test_column_renamed_in_schema_and_csv_is_named(copy, table, column):
    """Valid for the standard, but the loader and the project's checks need the column."""
    path = copy / "datapackage.json"
    desc = json.loads(path.read_text(encoding="utf-8"))
    data.field(data.resource(desc, table), column)["name"] = "renamed"
    path.write_text(json.dumps(desc), encoding="utf-8")
    csv_path = copy / f"{table}.csv"
    lines = csv_path.read_text(encoding="utf-8").split("\n", 1)
    csv_path.write_text(lines[0].replace(column, "renamed") + "\n" + lines[1], encoding="utf-8")
    with pytest.raises(ValueError, match=column):
        data.validate(copy)
