"""Notebook hygiene: what nbval and the book build rely on."""

import json
import re
import sys
from pathlib import Path

import nbformat
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "book").glob("*.ipynb"))
sys.path[:0] = [str(ROOT / "scripts"), str(ROOT / "tests")]
import e2e_helpers
import execute_notebooks as executor


def toc_files():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    files = [toc["root"]]
    stack = list(toc.get("chapters", [])) + [
        c for p in toc.get("parts", []) for c in p.get("chapters", [])
    ]
    while stack:
        entry = stack.pop(0)
        files.append(entry["file"])
        stack.extend(entry.get("sections", []))
    return files


def test_every_toc_entry_exists():
    for entry in toc_files():
        assert any((ROOT / f"{entry}{ext}").exists() for ext in (".md", ".ipynb")), entry


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_is_clean_and_listed(path):
    nb = json.loads(path.read_text())
    assert nb["metadata"]["kernelspec"]["name"] == "python3"
    counts = [c.get("execution_count") for c in nb["cells"] if c["cell_type"] == "code"]
    assert counts == list(range(1, len(counts) + 1)), "re-run `make notebooks`"
    for cell in nb["cells"]:
        for out in cell.get("outputs", []):
            assert out["output_type"] != "error", f"error output in {path.name}"
            # text/plain, and glued values (myst-nb stores them as .../text/plain)
            plain = [v for k, v in out.get("data", {}).items() if k.endswith("text/plain")]
            text = "".join(out.get("text", "")) + "".join("".join(v) for v in plain)
            for bare in ("np.float64(", "dtype: ", "array(["):
                assert bare not in text, f"bare repr {bare!r} in an output of {path.name}"
    assert f"book/{path.stem}" in toc_files(), f"{path.name} is not in _toc.yml"
    for cell in nb["cells"]:
        if cell["cell_type"] == "code" and "plt.show()" in "".join(cell["source"]):
            kinds = {k for out in cell.get("outputs", []) for k in out.get("data", {})}
            assert "image/png" in kinds, (
                f"a plotting cell of {path.name} has no image (non-inline backend?)"
            )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_install_cell_is_the_executors(path):
    """A cell tagged install-package holds what `make notebooks` writes (_config.yml's repository)."""
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if executor.INSTALL_TAG in cell.metadata.get("tags", []):
            assert cell.source == executor.install_cell_source(), "re-run `make notebooks`"
            assert not cell.get("outputs"), "the install cell must print nothing where installed"


def test_executor_reports_the_first_difference():
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell("a"), nbformat.v4.new_code_cell("print(1)")]
    nb.cells[1].outputs = [nbformat.v4.new_output("stream", name="stdout", text="1\n")]
    committed = nbformat.writes(nb)
    assert executor.first_difference(committed, committed) == ""
    nb.cells[1].outputs[0].text = "2\n"
    where = executor.first_difference(committed, nbformat.writes(nb))
    assert where.startswith("cell 1 (code), field 'outputs'") and '"1\\n"' in where, where
    nb.cells.append(nbformat.v4.new_markdown_cell("b"))
    nb.cells[1].outputs[0].text = "1\n"
    assert "number of cells: 2 committed, 3 executed" in executor.first_difference(
        committed, nbformat.writes(nb)
    )
    nb.cells.pop()
    nb.cells[1].metadata["tags"] = [executor.IGNORE_OUTPUT_TAG]
    tagged = nbformat.writes(nb)
    nb.cells[1].outputs[0].text = "machine-dependent\n"
    assert executor.first_difference(tagged, nbformat.writes(nb)) == ""


def test_executor_merges_split_streams_and_keeps_the_books_metadata():
    nb = nbformat.v4.new_notebook()
    nb.metadata.update({"replicate": {"typed_numbers": ["1 %"]}, "widgets": {}, "title": "x"})
    cell = nbformat.v4.new_code_cell("")
    cell.outputs = [
        nbformat.v4.new_output("stream", name="stdout", text="a"),
        nbformat.v4.new_output("stream", name="stdout", text="b\n"),
        nbformat.v4.new_output("stream", name="stderr", text="w\n"),
    ]
    cell.metadata["execution"] = {"iopub.status.busy": "2026-01-01"}
    nb.cells = [cell]
    executor.clean(nb)
    assert [o.text for o in cell.outputs] == ["ab\n", "w\n"]
    assert "execution" not in cell.metadata
    assert set(nb.metadata) == {"kernelspec", "language_info", "replicate"}


# Figure code: no text smaller than book/matplotlibrc's sizes, no figure wider than 7 in. The
# browser test (test_e2e_book.py) measures legibility from the rc sizes and the PNG, so a size set
# in the code below them would escape it; this check reads the code instead.
MIN_FONT_PT = e2e_helpers.smallest_rc_font_pt(ROOT / "book" / "matplotlibrc")
MAX_FIGURE_WIDTH_IN = 7.0
FIGURE_CODE = sorted((ROOT / "src" / "replicate" / "figures").glob("*.py")) + NOTEBOOKS
_FONT = re.compile(
    r"""(?<![\w])(?:fontsize|labelsize|size|["']size["'])\s*[=:]\s*([0-9]+(?:\.[0-9]*)?)\b"""
)
_FIGSIZE = re.compile(r"figsize\s*=\s*\(\s*([0-9]+(?:\.[0-9]*)?)")


def _code(path: Path) -> str:
    if path.suffix == ".py":
        return path.read_text(encoding="utf-8")
    nb = nbformat.read(path, as_version=4)
    return "\n".join(c.source for c in nb.cells if c.cell_type == "code")


@pytest.mark.parametrize("path", FIGURE_CODE, ids=[p.name for p in FIGURE_CODE])
def test_figure_code_keeps_text_legible(path):
    code = _code(path)
    small = [m.group(0) for m in _FONT.finditer(code) if float(m.group(1)) < MIN_FONT_PT]
    wide = [m.group(0) for m in _FIGSIZE.finditer(code) if float(m.group(1)) > MAX_FIGURE_WIDTH_IN]
    assert not small, (
        f"{path.name}: font sizes below the {MIN_FONT_PT:g} pt of book/matplotlibrc "
        f"(text smaller than the body text at the column width): {sorted(set(small))}"
    )
    assert not wide, (
        f"{path.name}: figures wider than {MAX_FIGURE_WIDTH_IN:g} in: {sorted(set(wide))}"
    )


def test_selfcheck_figure_code_patterns():
    code = (
        'ax.legend(fontsize=9); ax.errorbar(x, y, capsize=1.5); prop={"size": 8}; figsize=(8.0, 3)'
    )
    assert [m.group(1) for m in _FONT.finditer(code)] == ["9", "8"]
    assert [m.group(1) for m in _FIGSIZE.finditer(code)] == ["8.0"]


# Reader-facing hygiene: every chapter can install its package, code is shown by one rule, results
# are tables or sentences (no printed dumps), and the prose speaks of the work, not of its history.
# The code is the point of these chapters (book/appendix_rerun.md states the rule).
# Code is open where it is the point: the symbolic checks, and the tutorial (the reader's own code).
CODE_OPEN = {"rederivation.ipynb", "tutorial_predict.ipynb"}
# Printed output is allowed only there (the checks and the tutorial print their result).
PRINTS_ALLOWED = CODE_OPEN
CHATTER = re.compile(
    r"\(issue \d+\)|\bissue \d+\b|earlier version|Every planned|not yet in the solver",
    re.IGNORECASE,
)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_chapter_has_install_cell_and_one_code_rule(path):
    nb = nbformat.read(path, as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    # a page that runs no code (the landing page shows other pages' glued numbers) installs nothing
    assert not code or executor.INSTALL_TAG in code[0].metadata.get("tags", []), (
        f"{path.name}: the first code cell must be the install cell (tag {executor.INSTALL_TAG})"
    )
    assert code or path.name == "intro.ipynb", f"{path.name}: a chapter without code"
    if path.name not in CODE_OPEN:
        shown = [
            c.source.splitlines()[0]
            for c in code
            if not {"hide-input", "remove-input"} & set(c.metadata.get("tags", []))
        ]
        assert not shown, f"{path.name}: code cells neither collapsed nor removed: {shown}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_no_printed_dumps_and_no_chatter(path):
    nb = nbformat.read(path, as_version=4)
    streams = (
        []
        if path.name in PRINTS_ALLOWED
        else [
            c.source.splitlines()[0]
            for c in nb.cells
            if c.cell_type == "code"
            for o in c.get("outputs", [])
            if o.get("output_type") == "stream"
        ]
    )
    assert not streams, f"{path.name}: printed output (show a table or a sentence): {streams}"
    said = [
        m.group(0)
        for c in nb.cells
        if c.cell_type == "markdown"
        for m in CHATTER.finditer(c.source)
    ]
    assert not said, f"{path.name}: text about the project's history or plans: {said}"
