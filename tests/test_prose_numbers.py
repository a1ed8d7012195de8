"""Numbers in the chapters' prose come from the cells that compute them (myst-nb glue).

Every markdown cell of every book/*.ipynb, and every figure caption in a code cell's metadata
(mystnb.figure.caption), is scanned for a number followed by a unit or % ("21 %",
"0.94 m", "1024 m/s", "58.4 MPa", "1.5 km/s", "0.13 s^2/km^2", "200-1500 m/s"). Numbers inside a
glue role ({glue:text}`key:.1f`, {glue}`key`), inside math ($...$, $$...$$, ```{math}```,
\\begin{...}...\\end{...}), inside code (`...`, fenced blocks) or inside any other role's target
({ref}`...`, {cite:p}`...`) are not prose and are skipped. Each remaining one must be listed, exactly
as written (whitespace collapsed), in the notebook's metadata:

    nb.metadata["replicate"]["typed_numbers"] = ["0.1 %", "800 m/s", ...]

and the list may only hold values that were chosen (criteria, inputs) or quoted (from the paper or
the data); every computed number goes through glue. The test also fails when a listed number is no
longer in the prose (a stale list), and when the prose uses a glue key that no cell of the notebook
glues (the committed outputs are searched; under `jupyter-book build -W` myst-nb's warning for a
missing key would fail the build, but only after a full execution).

Across chapters (item "one number per quantity"): a glue key glued by two chapters must hold the
same value in both (a key has one meaning), and no chapter may type a headline number
(:mod:`analysis.headline`, the ``h_...`` keys): a typed number with the unit of a headline key
that equals one of its values at the typed precision fails.

The test_selfcheck_* tests run the same functions on synthetic notebooks, so each check is shown
to be able to fail.
"""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import numpy as np
import pytest
from analysis.headline import UNITS as HEADLINE_UNITS

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "book").glob("*.ipynb"))

# Units, longest first so that "mm" is not read as "m" and "MPa" not as "Pa".
UNITS = sorted(
    [
        "%",
        "per cent",
        "‰",
        "km/s",
        "m/s",
        "mm/s",
        "m/s²",
        "m/s^2",
        "km²/s²",
        "km^2/s^2",
        "m²/s²",
        "m^2/s^2",
        "s²/km²",
        "s^2/km^2",
        "s²/m²",
        "s^2/m^2",
        "kg/m³",
        "kg/m3",
        "kg/m^3",
        "g/cm³",
        "g/cm3",
        "km",
        "m",
        "cm",
        "mm",
        "µm",
        "μm",
        "nm",
        "in",
        "kg",
        "g",
        "t",
        "s",
        "ms",
        "µs",
        "μs",
        "ns",
        "min",
        "h",
        "Pa",
        "kPa",
        "MPa",
        "GPa",
        "N",
        "kN",
        "MN",
        "J",
        "kJ",
        "MJ",
        "W",
        "Hz",
        "kHz",
        "°",
        "°C",
        "K",
        "px",
        "pt",
        "dpi",
        "MB",
        "kB",
        "GB",
    ],
    key=len,
    reverse=True,
)
_NUM = r"[-−+]?\d+(?:[.,]\d+)*(?:\s*[×x]\s*10(?:\^\{?[-−]?\d+\}?|[⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+))?"
# "in" is a unit only after a number of inches ("7 in wide"), never in running text ("2 in the"):
# it is left out of the pattern; "t" (tonne) likewise ("3 times" is safe, but "case 3 t..." is not).
_UNIT = "|".join(re.escape(u) for u in UNITS if u not in ("in", "t"))
TYPED = re.compile(
    rf"(?<![\w.,/^_-]){_NUM}(?:\s*(?:-|–|−|to)\s*{_NUM})?[ \u00a0\u202f]?(?:{_UNIT})(?![\w²³⁻/^])"
)

GLUE_ROLE = re.compile(r"\{glue(?::[a-z]+)?\}`([^`]*)`")
GLUE_DIRECTIVE = re.compile(r"^```\{glue(?::[a-z]*)?\}\s+(\S+)", re.MULTILINE)
# What is not prose, removed before the scan (in this order).
NOT_PROSE = [
    re.compile(r"^(```+|~~~+).*?^\1[ \t]*$", re.MULTILINE | re.DOTALL),  # fenced blocks, {math}
    re.compile(r"\$\$.*?\$\$", re.DOTALL),
    re.compile(r"\\begin\{(\w+\*?)\}.*?\\end\{\1\}", re.DOTALL),
    re.compile(r"(?<![\\$])\$(?!\$)(?:\\.|[^$\\])+?\$"),
    re.compile(r"\{[\w:.-]+\}`[^`]*`"),  # any role: glue, ref, cite, doc, download, ...
    re.compile(r"`[^`]*`"),
    re.compile(r"<!--.*?-->", re.DOTALL),
    re.compile(r"\]\([^)]*\)"),  # link targets
    re.compile(r"<[^>]+>"),  # HTML tags and their attributes
]


def prose(markdown: str) -> str:
    """The markdown with math, code, roles, links and HTML removed (each replaced by a space)."""
    for pattern in NOT_PROSE:
        markdown = pattern.sub(" ", markdown)
    return markdown


def normalise(token: str) -> str:
    return re.sub(r"[\s\u00a0\u202f]+", " ", token).strip()


def typed_numbers(markdown: str) -> list[str]:
    """The numbers with a unit or % in the prose of one markdown text, as written."""
    return [normalise(m.group(0)) for m in TYPED.finditer(prose(markdown))]


def glue_keys_used(markdown: str) -> set[str]:
    keys = {
        m.group(1).split(":")[0].strip()
        for m in GLUE_ROLE.finditer(markdown)
        if "::" not in m.group(1)  # "notebook::key" is glued in another notebook
    }
    keys |= set(GLUE_DIRECTIVE.findall(markdown))
    keys -= {key for _, key in cross_keys_used(markdown) if f"::{key}" not in markdown}
    return {k for k in keys if "::" not in k}  # "notebook::key" is glued in another notebook


def glue_keys_defined(nb) -> set[str]:
    """Keys glued by the notebook's code cells (myst-nb stores them in the outputs' metadata)."""
    keys = set()
    for cell in nb.cells:
        for out in cell.get("outputs", []) if cell.cell_type == "code" else []:
            name = out.get("metadata", {}).get("scrapbook", {}).get("name")
            if name:
                keys.add(name)
    return keys


def prose_texts(nb) -> list[str]:
    """The markdown cells, and the figure captions that code cells carry in their metadata."""
    texts = []
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            texts.append(cell.source)
        else:
            caption = cell.metadata.get("mystnb", {}).get("figure", {}).get("caption")
            if caption:
                texts.append(str(caption))
    return texts


def problems(nb) -> list[str]:
    """Everything wrong with the numbers and glue keys of one notebook (empty: all good)."""
    listed = list(nb.metadata.get("replicate", {}).get("typed_numbers", []))
    found: list[str] = []
    used: set[str] = set()
    for text in prose_texts(nb):
        found += typed_numbers(text)
        used |= glue_keys_used(text)
    out = []
    unlisted = sorted(set(found) - set(listed), key=found.index)
    if unlisted:
        out.append(
            "typed numbers in the prose that are not in metadata.replicate.typed_numbers "
            f"(glue them if a cell computes them, list them if chosen or quoted): {unlisted}"
        )
    stale = [n for n in listed if n not in found]
    if stale:
        out.append(f"listed in metadata.replicate.typed_numbers but not in the prose: {stale}")
    missing = sorted(used - glue_keys_defined(nb))
    if missing:
        out.append(f"glue keys used in the prose that no cell glues: {missing}")
    return out


def glued_values(nb) -> dict[str, str]:
    """Key -> the text/plain value of every glue in the notebook's committed outputs."""
    out = {}
    for cell in nb.cells:
        for o in cell.get("outputs", []) if cell.cell_type == "code" else []:
            name = o.get("metadata", {}).get("scrapbook", {}).get("name")
            text = o.get("data", {}).get("application/papermill.record/text/plain")
            if name and text is not None:
                out[name] = text
    return out


def conflicts(books: dict[str, dict[str, str]]) -> list[str]:
    """Keys glued with different values by different chapters (chapter -> glued_values)."""
    seen: dict[str, dict[str, str]] = {}
    for chapter, values in books.items():
        for key, value in values.items():
            seen.setdefault(key, {})[chapter] = value
    return [f"{k}: {v}" for k, v in sorted(seen.items()) if len(set(v.values())) > 1]


_PARTS = re.compile(r"(?<![\d.])[-−+]?\d+(?:\.\d+)?")


# The headline keys a chapter must never type. Where a scheme converges (h_converged_to_*,
# h_first_failure_*) is a velocity of the convergence map's grid, which chapters type as an input
# of their own sweeps ("at 1300 m/s"); those keys are held to one value by the consistency test.
NEVER_TYPED = ("h_v_fastest_", "h_yield_", "h_effect_", "h_exact_gap_")


def typed_headlines(typed: list[str], headline: dict[str, str]) -> list[str]:
    """The typed numbers that equal a headline value (same unit, at the typed precision).

    Numbers of one significant digit ("5 %", "2 mm") are too coarse to name a quantity and are
    not compared (criteria such as "within 10 %" are typed)."""
    out = []
    for token in typed:
        for key, value in headline.items():
            unit = next((u for p, u in HEADLINE_UNITS.items() if key.startswith(p)), None)
            if not key.startswith(NEVER_TYPED) or unit is None or not token.endswith(unit):
                continue
            for number in _PARTS.findall(token[: -len(unit)].replace("−", "-")):
                digits = len(number.split(".")[1]) if "." in number else 0
                if len(number.strip("-−+0.").replace(".", "")) < 2:
                    continue
                if round(float(value), digits) == float(number):
                    out.append(f"{token} (= {key} {value})")
    return out


def _all_notebooks():
    return {p.name: nbformat.read(p, as_version=4) for p in NOTEBOOKS}


def cross_keys_used(markdown: str) -> set[tuple[str, str]]:
    """The (notebook, key) pairs that the prose pastes from another chapter ("doc.ipynb::key",
    as role text or a glue directive's :doc: option)."""
    pairs = {
        tuple(m.group(1).rsplit(":", 1)[0].split("::", 1))
        if m.group(1).count(":") > 2
        else tuple(m.group(1).split("::", 1))
        for m in GLUE_ROLE.finditer(markdown)
        if "::" in m.group(1)
    }
    for key, doc in re.findall(
        r"^```\{glue(?::[a-z]*)?\}\s+(\S+)\n:doc:\s*(\S+)", markdown, re.MULTILINE
    ):
        pairs.add((doc, key))
    return pairs


UNFORMATTED_PASTE = re.compile(r"\{glue:text\}`[^`:]+::[^`:]+`")


def test_keys_pasted_from_other_chapters_exist():
    books = _all_notebooks()
    missing = []
    for name, nb in books.items():
        for text in prose_texts(nb):
            # myst-nb reads "doc::key" without a format as key "doc:" and format "key"
            missing += [f"{name}: {m} needs a format (:s)" for m in UNFORMATTED_PASTE.findall(text)]
            for doc, key in cross_keys_used(text):
                if key not in glued_values(books[doc]) and key not in glue_keys_defined(books[doc]):
                    missing.append(f"{name}: {doc}::{key}")
    assert not missing, "pasted keys that the other chapter does not glue: " + ", ".join(missing)


def test_one_value_per_glue_key_across_chapters():
    found = conflicts({name: glued_values(nb) for name, nb in _all_notebooks().items()})
    assert not found, "keys glued with different values:\n  " + "\n  ".join(found)


def test_no_chapter_types_a_headline_number():
    books = _all_notebooks()
    headline = {}
    for nb in books.values():
        headline |= {k: v for k, v in glued_values(nb).items() if k.startswith("h_")}
    assert headline, "no chapter glues the headline numbers (analysis.headline.glue_headline)"
    found = []
    for name, nb in books.items():
        typed = [t for text in prose_texts(nb) for t in typed_numbers(text)]
        found += [f"{name}: {t}" for t in typed_headlines(typed, headline)]
    assert not found, "headline numbers typed in the prose (glue them):\n  " + "\n  ".join(found)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_prose_numbers_come_from_cells(path):
    found = problems(nbformat.read(path, as_version=4))
    assert not found, f"{path.name}:\n  " + "\n  ".join(found)


# --------------------------------------------------------------------------------------------
# Self-checks on synthetic notebooks
# --------------------------------------------------------------------------------------------


def _nb(markdown: list[str], listed=None, glued=()):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(m) for m in markdown]
    code = nbformat.v4.new_code_cell("glue(...)")
    code.outputs = [
        nbformat.v4.new_output(
            "display_data", data={"text/plain": "1"}, metadata={"scrapbook": {"name": k}}
        )
        for k in glued
    ]
    nb.cells.append(code)
    if listed is not None:
        nb.metadata["replicate"] = {"typed_numbers": listed}
    return nb


def test_selfcheck_finds_typed_numbers_with_units():
    text = (
        "Mass loss 6.4 % and -21.2 %, depth 0.94 m at 1024 m/s, 58.4 MPa, 1.5 km/s, "
        "c0 = 0.13 s^2/km^2 (0.067 s²/km²), over 200-1500 m/s, 3 to 4 %, 7.8 × 10⁻⁸ s²/m², "
        "2320 kg/m³, 20.3 mm."
    )
    assert typed_numbers(text) == [
        "6.4 %", "-21.2 %", "0.94 m", "1024 m/s", "58.4 MPa", "1.5 km/s", "0.13 s^2/km^2",
        "0.067 s²/km²", "200-1500 m/s", "3 to 4 %", "7.8 × 10⁻⁸ s²/m²", "2320 kg/m³", "20.3 mm",
    ]  # fmt: skip


def test_selfcheck_skips_what_is_not_prose():
    text = (
        "Case 3 at {glue:text}`v:.0f` m/s gives {glue}`loss` %; $V_s = 800$ m/s is math, so is "
        "$$x = 5 \\%$$ and\n```{math}\n y = 3 m\n```\n\\begin{align} z &= 2 m \\end{align}\n"
        "code `dt = 2 s`, a ref {ref}`1 m <eq-1>`, [a link](page.html#x-5-m), "
        "<span title='4 m'>x</span>, case 3 mass, 2 meshes, 128 nodes, Eq. (2) s."
    )
    assert typed_numbers(text) == []


def test_selfcheck_unlisted_stale_and_missing_glue_are_reported():
    nb = _nb(["Loss 6.4 % at 1024 m/s.", "Speed {glue:text}`v_max:.0f` m/s."], ["1024 m/s", "7 %"])
    found = problems(nb)
    assert len(found) == 3, found
    assert "['6.4 %']" in found[0] and "not in metadata" in found[0]
    assert "['7 %']" in found[1] and "not in the prose" in found[1]
    assert "['v_max']" in found[2]


def test_selfcheck_figure_captions_are_prose():
    nb = _nb([], [])
    nb.cells[0].metadata["mystnb"] = {"figure": {"caption": "Paper Fig. 4: up to 1500 m/s."}}
    assert "['1500 m/s']" in problems(nb)[0]


def test_selfcheck_clean_notebook_passes():
    nb = _nb(
        ["Loss {glue:text}`loss:.1f` % at 1024 m/s, criterion 0.1 %.", "```{glue:figure} fig\n```"],
        ["1024 m/s", "0.1 %"],
        glued=("loss", "fig"),
    )
    assert problems(nb) == []
    assert problems(_nb(["No number here."])) == []
    assert problems(_nb(["At 800 m/s."])) != []  # no metadata at all: unlisted


def test_selfcheck_cross_keys():
    assert UNFORMATTED_PASTE.findall("{glue:text}`a.ipynb::k` {glue:text}`a.ipynb::k:s`") == [
        "{glue:text}`a.ipynb::k`"
    ]
    text = "{glue:text}`verdicts.ipynb::h_x:.2g` and {glue:text}`a.ipynb::y`\n```{glue:} t\n:doc: b.ipynb\n```"
    assert cross_keys_used(text) == {("verdicts.ipynb", "h_x"), ("a.ipynb", "y"), ("b.ipynb", "t")}


def test_selfcheck_conflicts_and_typed_headlines():
    books = {"a": {"h_effect_paper_3": "6.11", "x": "1"}, "b": {"h_effect_paper_3": "6.3"}}
    assert conflicts(books) == ["h_effect_paper_3: {'a': '6.11', 'b': '6.3'}"]
    assert conflicts({"a": {"x": "1"}, "b": {"x": "1"}}) == []
    head = {"h_effect_paper_3": "6.11444", "h_v_fastest_3": "1024.0", "other": "6.1"}
    assert typed_headlines(["6.1 %", "6.11 %", "6.2 %", "200-1024 m/s", "6.1 m", "6 %"], head) == [
        "6.1 % (= h_effect_paper_3 6.11444)",
        "6.11 % (= h_effect_paper_3 6.11444)",
        "200-1024 m/s (= h_v_fastest_3 1024.0)",
    ]


def test_headline_glue_stores_stable_python_numbers(monkeypatch):
    from analysis import headline

    calls = []
    monkeypatch.setattr(headline, "_glue", lambda *a, **kw: calls.append((a, kw)))
    headline.glue("x", np.float64(1.23456789))
    headline.glue("n", np.int64(11))
    headline.glue("s", "holds")
    kw = {"display": False}
    assert calls == [(("x", 1.23457), kw), (("n", 11), kw), (("s", "holds"), kw)]
    assert type(calls[0][0][1]) is float and type(calls[1][0][1]) is int
