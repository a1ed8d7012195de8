"""End-to-end tests of the built HTML book in headless Chromium (offline).

For every page of the book (the pages of _toc.yml): it loads with no console error, no uncaught
exception, no failed request and no request to the network (every non-file: request is recorded and
aborted); every image has loaded; every element with class "math" is rendered by MathJax with no
MathJax error; every internal link points to an existing file and, with an anchor, to an
existing id.
A full-page screenshot of each page is saved under _build/screenshots/ for review.
Layout, at 1280 px and at 390 px (a phone): no display equation wider than its column; no table
wider than its column at 1280 px, while at 390 px a wider table passes if it sits in a box that
scrolls sideways and fits the column (e2e_helpers.check_layout); no page that scrolls sideways; no
raw Markdown (a "|---|" table printed as text), no printed output wider than the column, and every
figure legible (its smallest text, from
book/matplotlibrc's font sizes and the PNG's dpi, scaled as the page shows the image: no smaller
than the body text at 1280 px, at least e2e_helpers.PHONE_MIN_FONT_PX at 390 px, at 200 dpi or
more). Numbering: no automatic "Fig. N" caption number, no bare "Figure N" caption and no Sphinx
equation number "(n)" that could be read as one of the paper's.

Page length: at 1280 px no page is longer than e2e_helpers.MAX_PAGE_SCREENS screens of
e2e_helpers.SCREEN_PX (each page's height is printed; run with -s to see them).

Book-level: every built page is one of the pages checked, and each figure of the paper has its
regenerated counterpart with a caption on the page given in PAPER_FIGURE_PAGES.

The self-check tests (test_selfcheck_*) break a temporary copy of the built book on purpose (never
the book's sources or _build/html) and assert that the same checking functions report the problem.

The built book is $E2E_BOOK_HTML if set (the _build/html folder of a build made elsewhere, e.g.
`jupyter-book build . --path-output DIR`), else _build/html if it is newer than every input of the
book (book/, _config.yml, _toc.yml, references.bib, src/replicate); otherwise the book is built into
a temporary folder.
Chromium: Debian's `chromium` on PATH. Without it the tests are skipped, unless REQUIRE_BROWSER=1,
in which case they fail.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import e2e_helpers as h

pytestmark = pytest.mark.e2e

REPO = Path(__file__).resolve().parents[1]
SCREENSHOTS = REPO / "_build" / "screenshots"

# Where each figure of the paper has its regenerated counterpart: {figure number: page stem}.
# A stem is a page name without .html ("mass_loss_laws" or "book/mass_loss_laws"), optionally with
# the figure's id ("mass_loss_laws#fig-mass-loss-v2"). Without an id, a figure on that page must
# have a caption that names the paper's figure ("... the paper's Figure 1 ..."); the book's own
# number ("Fig. 3", which book/_ext/numbering.py removes) does not count. None: not assigned yet (the
# test xfails).
PAPER_FIGURE_PAGES: dict[int, str | None] = {
    1: "mass_loss_laws#fig-paper-1",
    2: "mass_loss_laws#fig-paper-2",
    3: "procedure",
    4: "fig4_mass_loss#fig-paper-4",
    5: "fig5_depth",
    6: "fig6_7_nose_shapes",
    7: "fig6_7_nose_shapes",
}

TOC_PAGES = h.toc_pages(REPO / "_toc.yml")
MIN_FONT_PT = h.smallest_rc_font_pt(REPO / "book" / "matplotlibrc")
PHONE = {"width": 390, "height": 844}


# --------------------------------------------------------------------------------------------
# Fixtures: the built book, the browser, one report per page
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def built_html(tmp_path_factory) -> Path:
    given = os.environ.get("E2E_BOOK_HTML")  # a book built elsewhere (its _build/html folder)
    if given:
        if not (Path(given) / "index.html").is_file():
            pytest.fail(f"E2E_BOOK_HTML={given} holds no built book (index.html)", pytrace=False)
        return Path(given)
    html = h.fresh_build(REPO)
    if html is not None:
        return html
    out = tmp_path_factory.mktemp("book-build")
    html, output = h.build_book(REPO, out)
    if html is None:
        pytest.fail(f"building the book failed:\n{output}", pytrace=False)
    return html


@pytest.fixture(scope="session")
def browser_context():
    exe = shutil.which("chromium")
    required = os.environ.get("REQUIRE_BROWSER") == "1"
    if exe is None:
        if required:
            pytest.fail(f"REQUIRE_BROWSER=1 but {h.INSTALL_HINT}", pytrace=False)
        pytest.skip(h.INSTALL_HINT)
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as exc:  # pragma: no cover - playwright is pinned in requirements.txt
        msg = f"playwright is not installed ({exc}); install requirements.txt"
        if required:
            pytest.fail(msg, pytrace=False)
        pytest.skip(msg)
    pw = sync_playwright().start()
    browser = pw.chromium.launch(executable_path=exe, headless=True, args=h.CHROMIUM_ARGS)
    context = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")
    try:
        yield context
    finally:
        context.close()
        browser.close()
        pw.stop()


@pytest.fixture(scope="session")
def phone_context(browser_context):
    """A second context of the same browser with a phone's viewport."""
    context = browser_context.browser.new_context(viewport=PHONE, service_workers="block")
    try:
        yield context
    finally:
        context.close()


_REPORTS: dict[str, h.PageReport] = {}


@pytest.fixture
def report(request, browser_context, built_html) -> h.PageReport:
    """The checks of one page, run once per session and shared by the four page tests."""
    rel = request.param
    if rel not in _REPORTS:
        shot = SCREENSHOTS / Path(rel).with_suffix(".png")
        _REPORTS[rel] = h.check_page(browser_context, built_html, rel, screenshot=shot)
    return _REPORTS[rel]


def _fmt(problems: list[str]) -> str:
    return "\n  ".join(problems)


# --------------------------------------------------------------------------------------------
# Page tests
# --------------------------------------------------------------------------------------------

page_params = pytest.mark.parametrize("report", TOC_PAGES, indirect=True, ids=lambda p: p[:-5])


@page_params
def test_page_loads_offline_without_errors(report):
    problems = report.loading_problems()
    assert not problems, f"{report.page}:\n  {_fmt(problems)}"


@page_params
def test_page_images_load(report):
    assert not report.images, f"{report.page} ({report.n_images} images):\n  {_fmt(report.images)}"


@page_params
def test_page_math_rendered_by_mathjax(report):
    assert not report.math, f"{report.page} ({report.n_math} math elements):\n  {_fmt(report.math)}"


@page_params
def test_page_internal_links_resolve(report):
    assert not report.links, f"{report.page} ({report.n_links} links):\n  {_fmt(report.links)}"
    assert report.screenshot is not None and report.screenshot.is_file()


@pytest.mark.parametrize("rel", TOC_PAGES, ids=lambda p: p[:-5])
def test_page_layout_desktop(browser_context, built_html, rel):
    problems = h.check_layout(browser_context, built_html, rel, MIN_FONT_PT, phone=False)
    assert not problems, f"{rel} at 1280 px:\n  {_fmt(problems)}"


@pytest.mark.parametrize("rel", TOC_PAGES, ids=lambda p: p[:-5])
def test_page_layout_phone(phone_context, built_html, rel):
    problems = h.check_layout(phone_context, built_html, rel, MIN_FONT_PT, phone=True)
    assert not problems, f"{rel} at 390 px:\n  {_fmt(problems)}"


@pytest.mark.parametrize("rel", TOC_PAGES, ids=lambda p: p[:-5])
def test_page_is_at_most_twelve_screens_at_desktop_width(browser_context, built_html, rel):
    height = h.page_height(browser_context, built_html, rel)
    screens = height / h.SCREEN_PX
    print(f"{rel}: {height:.0f} px at 1280 px = {screens:.1f} screens of {h.SCREEN_PX} px")
    assert screens <= h.MAX_PAGE_SCREENS, (
        f"{rel} is {height:.0f} px long at 1280 px: {screens:.1f} screens of {h.SCREEN_PX} px "
        f"(at most {h.MAX_PAGE_SCREENS})"
    )


@pytest.mark.parametrize("rel", TOC_PAGES, ids=lambda p: p[:-5])
def test_page_numbers_cannot_be_mistaken_for_the_papers(built_html, rel):
    if not (built_html / rel).is_file():
        pytest.fail(f"{rel} was not built")
    problems = h.numbering_problems(built_html / rel)
    assert not problems, f"{rel}:\n  {_fmt(problems)}"


# --------------------------------------------------------------------------------------------
# Book-level tests
# --------------------------------------------------------------------------------------------


def test_every_built_page_is_checked(built_html):
    """No page is built that the page tests do not visit (root redirects count as their target)."""
    assert TOC_PAGES, "no pages in _toc.yml"
    extra = h.unchecked_pages(built_html, TOC_PAGES)
    assert not extra, f"built pages that no page test checks (not in _toc.yml): {extra}"
    target = h.redirect_target(built_html / "index.html")
    if target is not None:
        assert (built_html / target.split("#")[0]).is_file(), (
            f"index.html redirects to missing {target}"
        )


@pytest.mark.parametrize("number", sorted(PAPER_FIGURE_PAGES), ids=lambda n: f"figure{n}")
def test_paper_figure_has_counterpart(built_html, number):
    where = PAPER_FIGURE_PAGES[number]
    if not where:
        pytest.xfail(f"the paper's Figure {number}: no page assigned yet in PAPER_FIGURE_PAGES")
    stem = where.partition("#")[0]
    if h.find_page(built_html, stem) is None:
        pytest.xfail(f"the paper's Figure {number}: page {stem!r} does not exist yet")
    problems = h.paper_figure_problems(built_html, number, where)
    assert not problems, f"the paper's Figure {number} (expected on {where!r}):\n  {_fmt(problems)}"


# --------------------------------------------------------------------------------------------
# Self-checks: each check fails on a copy of the book broken on purpose
# --------------------------------------------------------------------------------------------


@pytest.fixture
def broken(built_html, tmp_path) -> Path:
    """A fresh full copy of the built html, to break."""
    return h.copy_book(built_html, tmp_path / "html")


def _first_page(root: Path) -> str:
    pages = [p for p in TOC_PAGES if (root / p).is_file()]
    if not pages:
        pytest.fail("no page of _toc.yml was built")
    return pages[0]


def _math_page(root: Path) -> str:
    rel = h.page_with(root, TOC_PAGES, "math")
    if rel is None:
        pytest.skip("no built page has math rendered by the offline MathJax yet")
    return rel


def test_selfcheck_intact_copy_passes(browser_context, broken):
    """Control: the unbroken copy passes, so the failures below come from the breakage."""
    rel = _first_page(broken)
    r = h.check_page(browser_context, broken, rel)
    assert not r.all_problems(), r.all_problems()


def test_selfcheck_removed_image_is_reported(browser_context, broken):
    """An image file of the book removed: the image check and the request check fail."""
    rel = h.page_with(broken, TOC_PAGES, "image")
    if (
        rel is None
    ):  # no figure built yet: add an image to the first page (its file is removed below)
        rel = _first_page(broken)
        (broken / "_images").mkdir(exist_ok=True)
        shutil.copy(broken / "_static" / "file.png", broken / "_images" / "selfcheck.png")
        depth = "../" * (len(Path(rel).parts) - 1)
        h.insert_into_article(broken / rel, f'<img src="{depth}_images/selfcheck.png" alt="x">')
    src = h.local_images(broken / rel)[0]
    (broken / rel).parent.joinpath(src).resolve().unlink()
    r = h.check_page(browser_context, broken, rel)
    name = Path(src).name
    assert any(name in p and "did not load" in p for p in r.images), r.images
    assert any(name in p for p in r.failed_requests), r.failed_requests


def test_selfcheck_broken_links_are_reported(browser_context, broken):
    """Links to a missing page, to missing ids (other page, same page), and outside the book."""
    rel = _first_page(broken)
    other = Path(TOC_PAGES[-1]).name if len(TOC_PAGES) > 1 else Path(rel).name
    depth = "../" * len(Path(rel).parts)  # one level above the html root
    h.insert_into_article(
        broken / rel,
        (
            '<p><a href="no_such_page.html">a</a> '
            f'<a href="{other}#no-such-anchor">b</a> '
            '<a href="#no-such-local-anchor">c</a> '
            f'<a href="{depth}outside.html">d</a></p>'
        ),
    )
    (broken.parent / "outside.html").write_text("<html></html>", encoding="utf-8")
    r = h.check_page(browser_context, broken, rel)
    assert any("no_such_page.html" in p and "does not exist" in p for p in r.links), r.links
    assert any("no element with id 'no-such-anchor'" in p for p in r.links), r.links
    assert any("no element with id 'no-such-local-anchor'" in p for p in r.links), r.links
    assert any("outside the built book" in p for p in r.links), r.links
    assert len(r.links) == 4, r.links


# Broken math inserted into a page with math, and the problem the math check must report for each.
TEX_DEFECTS = {
    # Unbalanced braces: MathJax finds no closing delimiter and leaves the text as it is.
    r"\[\frac{1}{\]": r"not rendered: \[\frac{1}{\]",
    r"\[\frac{1}\]": r"MathJax error: Missing argument for \frac",
    r"\[a}\]": "MathJax error: Extra close brace",
    r"\[\nosuchmacro x\]": r"undefined macro \nosuchmacro",
    # An element with class math but no TeX delimiters: nothing for MathJax to typeset.
    "no delimiters": "no delimiters",
}


def test_selfcheck_tex_errors_are_reported(browser_context, broken):
    rel = _math_page(broken)
    h.insert_into_article(
        broken / rel,
        "".join(f'<div class="math notranslate nohighlight">{tex}</div>' for tex in TEX_DEFECTS),
    )
    r = h.check_page(browser_context, broken, rel)
    for tex, expected in TEX_DEFECTS.items():
        assert any(expected in p for p in r.math), (tex, expected, r.math)


def test_selfcheck_mathjax_from_cdn_is_reported(browser_context, broken):
    """Sphinx's default set-up (MathJax from a CDN): the request is blocked and no math renders."""
    rel = _math_page(broken)
    text = (broken / rel).read_text(encoding="utf-8")
    old = next(
        s for s in ("../_static/mathjax/tex-chtml.js", "_static/mathjax/tex-chtml.js") if s in text
    )
    h.replace_in_page(broken / rel, old, "https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-chtml.js")
    r = h.check_page(browser_context, broken, rel, math_timeout_ms=1500)
    assert any("cdn.jsdelivr.net" in u for u in r.external_requests), r.external_requests
    assert any("MathJax did not start" in p for p in r.math), r.math


def test_selfcheck_network_requests_are_reported(browser_context, broken):
    """A remote <img>, a fetch() and a WebSocket are recorded as network requests and blocked."""
    rel = _first_page(broken)
    h.insert_into_article(
        broken / rel,
        (
            '<img src="https://example.org/x.png" alt="remote">'
            "<script>fetch('http://example.org/api').catch(() => {});"
            "try { new WebSocket('ws://example.org/socket'); } catch (e) {}</script>"
        ),
    )
    r = h.check_page(browser_context, broken, rel)
    assert "https://example.org/x.png" in r.external_requests, r.external_requests
    assert "http://example.org/api" in r.external_requests, r.external_requests
    assert any(u.startswith("ws://example.org/socket") for u in r.external_requests), (
        r.external_requests
    )
    assert any("example.org/x.png" in p for p in r.images), r.images
    assert any("request to the network" in p for p in r.loading_problems())


def test_selfcheck_console_error_and_exception_are_reported(browser_context, broken):
    rel = _first_page(broken)
    h.insert_into_article(
        broken / rel,
        (
            "<script>console.error('selfcheck console error');</script>"
            "<script>throw new Error('selfcheck exception');</script>"
        ),
    )
    r = h.check_page(browser_context, broken, rel)
    assert any("selfcheck console error" in e for e in r.console_errors), r.console_errors
    assert any("selfcheck exception" in e for e in r.page_errors), r.page_errors


def test_selfcheck_unlisted_page_is_reported(broken):
    before = h.unchecked_pages(broken, TOC_PAGES)
    shutil.copy(broken / _first_page(broken), broken / "stray_page.html")
    assert h.unchecked_pages(broken, TOC_PAGES) == sorted([*before, "stray_page.html"])


def test_selfcheck_paper_figure_check(broken):
    """The figure check finds a caption naming the paper's figure, and nothing else."""
    (broken / "_images").mkdir(exist_ok=True)
    shutil.copy(broken / "_static" / "file.png", broken / "_images" / "selfcheck_fig.png")
    page = broken / "book" / "selfcheck_figures.html"
    page.parent.mkdir(exist_ok=True)
    page.write_text("<html><body><article></article></body></html>", encoding="utf-8")
    stem = "selfcheck_figures"

    def add_figure(fid, number_text, caption, src="../_images/selfcheck_fig.png"):
        h.insert_into_article(
            page,
            (
                f'<figure id="{fid}"><img src="{src}" alt="f"><figcaption><p>'
                f'<span class="caption-number">{number_text} </span>'
                f'<span class="caption-text">{caption}</span></p></figcaption></figure>'
            ),
        )

    assert h.paper_figure_problems(broken, 5, stem)  # no figure at all
    add_figure("fig-a", "Fig. 5", "Depth against velocity.")
    # The book's own number "Fig. 5" is not a mention of the paper's Figure 5.
    assert h.paper_figure_problems(broken, 5, stem)
    add_figure("fig-b", "Fig. 6", "Counterpart of the paper's Figure 5.")
    assert h.paper_figure_problems(broken, 5, stem) == []
    assert h.paper_figure_problems(broken, 5, f"{stem}#fig-b") == []
    assert h.paper_figure_problems(broken, 5, f"{stem}#no-such-figure")
    # Figure 15 is not Figure 1.
    add_figure("fig-c", "Fig. 7", "As the paper's Figure 15.")
    assert h.paper_figure_problems(broken, 1, stem)
    # A captioned figure whose image is missing does not count.
    add_figure("fig-d", "Fig. 8", "The paper's Figure 3.", src="gone.png")
    assert any("missing" in p for p in h.paper_figure_problems(broken, 3, stem))
    assert h.paper_figure_problems(broken, 3, "no_such_page") == ["page 'no_such_page' not built"]


def _png(path: Path, width: int, dpi: int) -> None:
    from PIL import Image

    Image.new("RGB", (width, width // 4), "white").save(path, dpi=(dpi, dpi))


def test_selfcheck_layout_problems_are_reported(browser_context, phone_context, broken):
    """A wide table, a wide equation, raw Markdown and a 100-dpi figure are reported; a
    200-dpi figure of 3.5 in is not."""
    rel = _math_page(broken)
    depth = "../" * (len(Path(rel).parts) - 1)
    (broken / "_images").mkdir(exist_ok=True)
    _png(broken / "_images" / "selfcheck_100dpi.png", 1400, 100)
    _png(broken / "_images" / "selfcheck_200dpi.png", 700, 200)
    h.insert_into_article(
        broken / rel,
        (
            '<table style="width: 3000px"><tr><th>wide</th></tr><tr><td>x</td></tr></table>'
            '<div class="math notranslate nohighlight">\\['
            + " + ".join(["x_{1}"] * 150)
            + "\\]</div>"
            "<p>| method | time |<br>|---|---|</p>"
            f'<img src="{depth}_images/selfcheck_100dpi.png" alt="low">'
            f'<img src="{depth}_images/selfcheck_200dpi.png" alt="ok">'
        ),
    )
    desk = h.check_layout(browser_context, broken, rel, MIN_FONT_PT, phone=False)
    assert any("table 3000 px wide" in p for p in desk), desk
    assert any("display math" in p and "x" in p for p in desk), desk
    assert any("raw Markdown" in p and "|---|" in p for p in desk), desk
    assert any("selfcheck_100dpi.png: 100 dpi" in p for p in desk), desk
    assert any("selfcheck_100dpi.png: smallest text" in p for p in desk), desk
    assert not any("selfcheck_200dpi" in p for p in desk), desk
    phone = h.check_layout(phone_context, broken, rel, MIN_FONT_PT, phone=True)
    assert any("at 390 px" in p and "table" in p for p in phone), phone
    assert any("selfcheck_100dpi.png at the phone width" in p for p in phone), phone


def test_selfcheck_wide_output_small_figure_and_long_page_are_reported(
    browser_context, phone_context, broken
):
    """A printed output line wider than the column (one whose style keeps it from wrapping: the
    book's CSS wraps the others), a figure whose text is below 10 px on a phone (7 in at 200 dpi),
    and a page of 30 screens are reported; the control page is not."""
    rel = _first_page(broken)
    assert h.page_height(browser_context, broken, rel) > 0
    depth = "../" * (len(Path(rel).parts) - 1)
    (broken / "_images").mkdir(exist_ok=True)
    _png(broken / "_images" / "selfcheck_7in.png", 1400, 200)
    h.insert_into_article(
        broken / rel,
        # the book's CSS wraps printed text; an output whose own style forbids it must be caught
        '<div class="cell_output"><pre>' + "y" * 400 + "</pre></div>"
        '<div class="cell_output"><pre style="white-space: pre">' + "x" * 400 + "</pre></div>"
        f'<div class="cell_output"><img src="{depth}_images/selfcheck_7in.png" alt="wide"></div>'
        f'<div style="height: {30 * h.SCREEN_PX}px"></div>',
    )
    for context, phone in ((phone_context, True), (browser_context, False)):
        found = h.check_layout(context, broken, rel, MIN_FONT_PT, phone=phone)
        assert any("printed output" in p and "xxxx" in p for p in found), found
        assert not any("yyyy" in p for p in found), found  # wrapped by the book's CSS
    phone = h.check_layout(phone_context, broken, rel, MIN_FONT_PT, phone=True)
    assert any("selfcheck_7in.png at the phone width: smallest text" in p for p in phone), phone
    assert h.page_height(browser_context, broken, rel) > 30 * h.SCREEN_PX


def test_selfcheck_phone_tables_may_scroll_in_their_box(browser_context, phone_context, broken):
    """At 390 px a wide table passes inside a sideways-scrolling box that fits the column (the
    theme's or any overflow-x: auto box); it fails outside one, in a box that clips it or that is
    itself too wide; at 1280 px the one in the theme's box still fails."""
    rel = _first_page(broken)

    def table(name: str) -> str:
        return f'<table style="width: 3000px"><tr><th>{name}</th></tr><tr><td>x</td></tr></table>'

    h.insert_into_article(
        broken / rel,
        '<div class="pst-scrollable-table-container" style="overflow-x: auto">'
        + table("in-theme-box")
        + "</div>"
        + '<div style="overflow-x: scroll">'
        + table("in-scroll-box")
        + "</div>"
        + table("in-no-box")
        + '<div style="overflow-x: hidden">'
        + table("in-clipping-box")
        + "</div>"
        + '<div style="overflow-x: auto; width: 2000px">'
        + table("in-wide-box")
        + "</div>",
    )
    phone = h.check_layout(phone_context, broken, rel, MIN_FONT_PT, phone=True)
    assert not any("in-theme-box" in p or "in-scroll-box" in p for p in phone), phone
    assert any("not in a box that scrolls sideways: in-no-box" in p for p in phone), phone
    assert any("cut off: overflow-x hidden" in p and "in-clipping-box" in p for p in phone), phone
    assert any("scrolling box 2000 px wide" in p and "in-wide-box" in p for p in phone), phone
    desk = h.check_layout(browser_context, broken, rel, MIN_FONT_PT, phone=False)
    assert any("table 3000 px wide" in p and "in-theme-box" in p for p in desk), desk


def test_selfcheck_page_that_scrolls_sideways_is_reported(browser_context, phone_context, broken):
    """A page with an element wider than the window scrolls sideways: reported at both widths; the
    same page without it is not."""
    page = broken / "book" / "selfcheck_scroll.html"
    page.parent.mkdir(exist_ok=True)
    page.write_text("<html><body><article><p>Text.</p></article></body></html>", encoding="utf-8")
    rel = page.relative_to(broken).as_posix()
    for context, phone in ((phone_context, True), (browser_context, False)):
        assert h.check_layout(context, broken, rel, MIN_FONT_PT, phone=phone) == []  # control
    h.replace_in_page(
        page, "</body>", '<div style="position: absolute; width: 3000px">x</div></body>'
    )
    for context, phone in ((phone_context, True), (browser_context, False)):
        found = h.check_layout(context, broken, rel, MIN_FONT_PT, phone=phone)
        assert any("the page scrolls sideways" in p for p in found), found


def test_selfcheck_numbering_problems_are_reported(broken):
    page = broken / "book" / "selfcheck_numbers.html"
    page.parent.mkdir(exist_ok=True)
    page.write_text("<html><body><article><p>Text.</p></article></body></html>", encoding="utf-8")
    assert h.numbering_problems(page) == []  # control: a page without numbers
    h.insert_into_article(
        page,
        (
            '<figure><img src="x.png" alt="a"><figcaption><p><span class="caption-number">'
            'Fig. 8 </span><span class="caption-text">The paper\'s Figure 4.</span></p>'
            "</figcaption></figure>"
            '<figure><img src="x.png" alt="b"><figcaption><p>Figure 5. Depth.</p></figcaption>'
            "</figure>"
            "<p><strong>Figure 3.</strong> A caption paragraph.</p>"
            '<div class="math"><span class="eqno">(2)<a class="headerlink" href="#e">#</a></span></div>'
            "<figure><figcaption><p>Paper Fig. 5: depth.</p></figcaption></figure>"
            "<p><strong>Figure B1.</strong> A chapter-prefixed number.</p>"
            '<div class="math"><span class="eqno">(B.1)<a class="headerlink" href="#f">#</a></span></div>'
        ),
    )
    found = h.numbering_problems(page)
    assert any("automatic caption number 'Fig. 8'" in p for p in found), found
    assert any("bare figure number: 'Figure 5. Depth.'" in p for p in found), found
    assert any("bold caption label" in p and "Figure 3." in p for p in found), found
    assert any("equation number (2)" in p for p in found), found
    assert len(found) == 4, found
