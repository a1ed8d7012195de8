"""Notebook hygiene: what nbval and the book build rely on."""

import json
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "book").glob("*.ipynb"))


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
            text = "".join(out.get("text", "")) + "".join(out.get("data", {}).get("text/plain", ""))
            for bare in ("np.float64(", "dtype: ", "array(["):
                assert bare not in text, f"bare repr {bare!r} in an output of {path.name}"
    assert f"book/{path.stem}" in toc_files(), f"{path.name} is not in _toc.yml"
    for cell in nb["cells"]:
        if cell["cell_type"] == "code" and "plt.show()" in "".join(cell["source"]):
            kinds = {k for out in cell.get("outputs", []) for k in out.get("data", {})}
            assert "image/png" in kinds, f"a plotting cell of {path.name} has no image (non-inline backend?)"
