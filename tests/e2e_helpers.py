"""Checks of the built HTML book in headless Chromium, used by tests/test_e2e_book.py.

Every check returns a list of problems (strings); an empty list means the check passed. The page
tests assert that the lists are empty, and the self-check tests break a copy of the built book on
purpose and assert that the same functions report the problem, so each check is shown to be able to
fail.

Nothing here reaches the network: every request to a URL that is not file:, data:, blob: or about:
is recorded and aborted.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from urllib.parse import unquote, urlsplit

import yaml
from bs4 import BeautifulSoup

try:
    from playwright.sync_api import Error as PlaywrightError
except ImportError:  # the browser fixture skips (or fails) with a message
    PlaywrightError = Exception

# Folders of the built book that hold no pages of their own.
NON_PAGE_DIRS = ("_static", "_sources", "_images")
# Pages Sphinx always writes that are not content of the book.
NON_PAGE_FILES = ("search.html", "genindex.html")
# Schemes a page may load without touching the network.
LOCAL_SCHEMES = ("file", "data", "blob", "about")

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
INSTALL_HINT = (
    "Chromium is not on PATH: install Debian's browser with "
    "`apt-get update && apt-get install -y chromium` (or run `bash scripts/ensure_chromium.sh`)"
)

# Inputs of the book: the build in _build/html is reused only if it is newer than all of them.
BOOK_INPUTS = ("book", "_config.yml", "_toc.yml", "references.bib", "src/replicate")
IGNORED_INPUT_PARTS = {"__pycache__", ".ipynb_checkpoints", ".pytest_cache"}


# --------------------------------------------------------------------------------------------
# The pages of the book
# --------------------------------------------------------------------------------------------


def toc_pages(toc_file: Path) -> list[str]:
    """The HTML pages (relative to the html root, with .html) named by a jb-book _toc.yml."""
    if not toc_file.is_file():
        return []
    toc = yaml.safe_load(toc_file.read_text(encoding="utf-8")) or {}
    files: list[str] = []

    def walk(node):
        if isinstance(node, dict):
            if isinstance(node.get("file"), str):
                files.append(node["file"])
            for key in ("parts", "chapters", "sections"):
                for child in node.get(key) or []:
                    walk(child)
        elif isinstance(node, list):
            for child in node:
                walk(child)

    if isinstance(toc.get("root"), str):
        files.append(toc["root"])
    walk(toc)
    pages = []
    for f in files:
        stem = re.sub(r"\.(md|ipynb|rst)$", "", f.strip("/"))
        if stem + ".html" not in pages:
            pages.append(stem + ".html")
    return pages


def built_pages(html_root: Path) -> list[str]:
    """Every content page found by walking the built html folder (relative paths, sorted)."""
    pages = []
    for path in sorted(html_root.rglob("*.html")):
        rel = path.relative_to(html_root)
        if rel.parts[0] in NON_PAGE_DIRS or rel.as_posix() in NON_PAGE_FILES:
            continue
        pages.append(rel.as_posix())
    return pages


def redirect_target(html_file: Path) -> str | None:
    """The target of a <meta http-equiv="Refresh"> page (JB1's root index.html), else None."""
    text = html_file.read_text(encoding="utf-8", errors="replace")
    m = re.search(
        r"""<meta[^>]+http-equiv=["']?refresh["']?[^>]*content=["'][^"']*url=([^"'>\s]+)""",
        text,
        re.IGNORECASE,
    )
    return m.group(1) if m else None


def unchecked_pages(html_root: Path, checked: list[str]) -> list[str]:
    """Built pages the page tests would not visit (not listed, not a redirect to a listed page)."""
    missing = []
    for rel in built_pages(html_root):
        if rel in checked:
            continue
        target = redirect_target(html_root / rel)
        if target is not None:
            resolved = os.path.normpath((Path(rel).parent / target.split("#")[0]).as_posix())
            if resolved in checked:
                continue
        missing.append(rel)
    return missing


# --------------------------------------------------------------------------------------------
# Getting a built book
# --------------------------------------------------------------------------------------------


def newest_input_mtime(repo: Path) -> tuple[float, str]:
    newest, which = 0.0, ""
    for name in BOOK_INPUTS:
        p = repo / name
        paths = [p] if p.is_file() else (p.rglob("*") if p.is_dir() else [])
        for f in paths:
            if not f.is_file() or IGNORED_INPUT_PARTS & set(f.parts) or f.suffix == ".pyc":
                continue
            m = f.stat().st_mtime
            if m > newest:
                newest, which = m, str(f.relative_to(repo))
    return newest, which


def build_time(html_root: Path) -> float | None:
    """When Sphinx last wrote the html folder (.buildinfo), or None if there is no build."""
    marker = html_root / ".buildinfo"
    if marker.is_file() and (html_root / "index.html").is_file():
        return marker.stat().st_mtime
    return None


def fresh_build(repo: Path) -> Path | None:
    """<repo>/_build/html if it exists and is newer than every input of the book, else None."""
    html = repo / "_build" / "html"
    built = build_time(html)
    if built is None:
        return None
    newest, _ = newest_input_mtime(repo)
    return html if built >= newest else None


def build_book(repo: Path, out: Path, timeout: float = 900) -> tuple[Path | None, str]:
    """Build the book of `repo` into `out` with the jupyter-book of this interpreter.

    Returns (html root, "") on success and (None, build output) on failure.
    """
    bindir = Path(sys.executable).parent
    exe = bindir / "jupyter-book"
    env = dict(os.environ)
    env["PATH"] = f"{bindir}{os.pathsep}{env.get('PATH', '')}"
    env.pop("MPLBACKEND", None)  # a non-inline backend would leave every figure out of the pages
    cmd = [str(exe), "build", str(repo), "--path-output", str(out), "-W", "-n", "--keep-going"]
    try:
        proc = subprocess.run(
            cmd, check=False, cwd=repo, env=env, capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired as exc:
        return (
            None,
            f"{' '.join(cmd)} timed out after {timeout} s\n{exc.stdout or ''}\n{exc.stderr or ''}",
        )
    html = out / "_build" / "html"
    if proc.returncode != 0 or not (html / "index.html").is_file():
        full = re.sub(r"\x1b\[[0-9;]*m", "", f"{proc.stdout}\n{proc.stderr}")
        key = [
            ln.strip()
            for ln in full.splitlines()
            if re.search(r"error|warning|exception", ln, re.IGNORECASE) and not ln.startswith(" ")
        ]
        summary = "\n".join(dict.fromkeys(key))  # unique, in order
        output = (
            f"$ {' '.join(cmd)}\n(exit code {proc.returncode})\n"
            f"--- errors and warnings ---\n{summary[:5000]}\n--- end of the build's output ---\n"
            f"{full[-15000:]}"
        )
        return None, output
    return html, ""


# --------------------------------------------------------------------------------------------
# One page in the browser
# --------------------------------------------------------------------------------------------


@dataclass
class PageReport:
    page: str
    console_errors: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)
    failed_requests: list[str] = field(default_factory=list)
    external_requests: list[str] = field(default_factory=list)
    images: list[str] = field(default_factory=list)
    math: list[str] = field(default_factory=list)
    links: list[str] = field(default_factory=list)
    n_images: int = 0
    n_math: int = 0
    n_mjx: int = 0
    n_links: int = 0
    screenshot: Path | None = None

    def loading_problems(self) -> list[str]:
        return (
            [f"console error: {e}" for e in self.console_errors]
            + [f"uncaught exception: {e}" for e in self.page_errors]
            + [f"failed request: {e}" for e in self.failed_requests]
            + [f"request to the network (blocked): {e}" for e in self.external_requests]
        )

    def all_problems(self) -> list[str]:
        return self.loading_problems() + self.images + self.math + self.links


_IMAGES_JS = """
async () => {
  const imgs = Array.from(document.images);
  for (const img of imgs) { if (img.loading === 'lazy') img.loading = 'eager'; }
  await Promise.all(imgs.map(img => img.complete ? null : new Promise(resolve => {
    img.addEventListener('load', resolve); img.addEventListener('error', resolve);
    setTimeout(resolve, 5000);
  })));
  return imgs.map(img => ({src: img.getAttribute('src'), url: img.currentSrc || img.src,
                           complete: img.complete, width: img.naturalWidth}));
}
"""

_MATH_JS = r"""
() => {
  const unrendered = [];
  const math = Array.from(document.querySelectorAll('.math'));
  for (const el of math) {
    if (!el.querySelector('mjx-container')) unrendered.push(el.textContent.trim().slice(0, 100));
  }
  const errors = Array.from(document.querySelectorAll('mjx-merror, [data-mjx-error]'),
    e => (e.getAttribute('data-mjx-error') || e.getAttribute('title') || e.textContent || '')
         .slice(0, 100));
  // The noundefined extension typesets an unknown macro as red text (not an error): find it in the
  // assistive MathML, or as a red mjx-mtext whose first character is a backslash (mjx-c5C).
  for (const e of document.querySelectorAll('mjx-container mtext[mathcolor="red"]')) {
    if (e.textContent.startsWith('\\')) errors.push('undefined macro ' + e.textContent);
  }
  for (const e of document.querySelectorAll('mjx-container mjx-mtext')) {
    const first = e.querySelector('mjx-c');
    if (e.style.color === 'red' && first && first.classList.contains('mjx-c5C')
        && !e.closest('mjx-container').querySelector('mtext[mathcolor="red"]')) {
      errors.push('undefined macro (red text in the rendering)');
    }
  }
  const text = document.body ? document.body.innerText : '';
  for (const phrase of ['Math input error', 'Math Processing Error']) {
    if (text.includes(phrase)) errors.push(phrase);
  }
  return {n_math: math.length, n_mjx: document.querySelectorAll('mjx-container').length,
          rendered: math.length - unrendered.length, unrendered, errors};
}
"""

_LINKS_JS = """
() => ({
  links: Array.from(document.querySelectorAll('a[href]'),
                    a => ({raw: a.getAttribute('href'), url: a.href})),
  ids: Array.from(document.querySelectorAll('[id]'), e => e.id)
        .concat(Array.from(document.querySelectorAll('a[name]'), e => e.getAttribute('name'))),
})
"""


def scheme(url: str) -> str:
    return url.split(":", 1)[0].lower() if ":" in url else ""


def static_math_count(html_file: Path) -> int:
    """Elements with class "math" in the HTML as served (before MathJax runs)."""
    soup = BeautifulSoup(html_file.read_text(encoding="utf-8", errors="replace"), "html.parser")
    return len(soup.select(".math"))


@lru_cache(maxsize=256)
def _static_ids(path: str, mtime: float) -> frozenset[str]:
    soup = BeautifulSoup(Path(path).read_text(encoding="utf-8", errors="replace"), "html.parser")
    ids = {el["id"] for el in soup.find_all(id=True)}
    ids |= {el["name"] for el in soup.find_all("a", attrs={"name": True})}
    return frozenset(ids)


def static_ids(path: Path) -> frozenset[str]:
    return _static_ids(str(path), path.stat().st_mtime)


def check_links(
    html_root: Path, page_file: Path, links: list[dict], own_ids: set[str]
) -> list[str]:
    """Problems with a page's internal links: missing files, files outside the book, missing ids."""
    problems = []
    root = html_root.resolve()
    for link in links:
        url, raw = link["url"], link["raw"]
        if scheme(url) != "file":
            continue  # external links are not requests; they are not followed here
        parts = urlsplit(url)
        target = Path(unquote(parts.path)).resolve()
        fragment = unquote(parts.fragment)
        try:
            where = target.relative_to(root).as_posix()
        except ValueError:
            problems.append(f"link {raw!r} points outside the built book ({target})")
            continue
        if not target.exists():
            problems.append(f"link {raw!r}: {where} does not exist")
            continue
        if target.is_dir():
            problems.append(f"link {raw!r} points to a folder, not a page")
            continue
        if fragment and target.suffix == ".html":
            ids = own_ids if target == page_file.resolve() else static_ids(target)
            if fragment not in ids:
                problems.append(f"link {raw!r}: no element with id {fragment!r} in {where}")
    return problems


def check_page(
    context, html_root: Path, rel: str, screenshot: Path | None = None, math_timeout_ms: int = 15000
) -> PageReport:
    """Load one page of the built book in `context` and run every check on it."""
    report = PageReport(page=rel)
    page_file = html_root / rel
    if not page_file.is_file():
        report.failed_requests.append(f"{rel} was not built")
        return report
    url = page_file.resolve().as_uri()
    page = context.new_page()

    def on_route(route, request):
        if scheme(request.url) in LOCAL_SCHEMES:
            route.continue_()
        else:
            if request.url not in report.external_requests:
                report.external_requests.append(request.url)
            route.abort("blockedbyclient")

    def on_request(request):
        if scheme(request.url) not in LOCAL_SCHEMES and request.url not in report.external_requests:
            report.external_requests.append(request.url)

    def on_failed(request):
        if scheme(request.url) in LOCAL_SCHEMES:
            report.failed_requests.append(f"{request.url} ({request.failure})")

    def on_websocket(ws):
        if ws.url not in report.external_requests:
            report.external_requests.append(ws.url)

    def on_ws_route(ws):
        if ws.url not in report.external_requests:
            report.external_requests.append(ws.url)
        ws.close()  # never connected to a server

    page.route("**/*", on_route)
    page.route_web_socket(re.compile(".*"), on_ws_route)
    page.on("request", on_request)
    page.on("requestfailed", on_failed)
    page.on("websocket", on_websocket)
    page.on(
        "console",
        lambda m: (
            m.type == "error"
            and report.console_errors.append(
                f"{m.text} ({m.location.get('url', '')}:{m.location.get('lineNumber', '')})"
            )
        ),
    )
    page.on("pageerror", lambda exc: report.page_errors.append(str(exc)))
    try:
        page.goto(url, wait_until="load", timeout=30000)

        # Math: every element with class "math" in the served HTML must hold a MathJax rendering.
        n_static = static_math_count(page_file)
        if n_static:
            try:
                page.wait_for_function(
                    "() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                    timeout=math_timeout_ms,
                )
                page.evaluate("() => MathJax.startup.promise.then(() => true)")
            except PlaywrightError as exc:  # a timeout or a rejected promise
                report.math.append(
                    f"MathJax did not start or finish on a page with {n_static} math element(s): "
                    f"{str(exc).splitlines()[0]}"
                )
        m = page.evaluate(_MATH_JS)
        report.n_math, report.n_mjx = m["n_math"], m["n_mjx"]
        if m["n_math"] != n_static:
            report.math.append(f"{n_static} math element(s) served but {m['n_math']} in the page")
        if m["rendered"] != n_static or m["n_mjx"] < n_static:
            report.math.append(
                f"{n_static} math element(s) served, {m['rendered']} rendered by MathJax "
                f"({m['n_mjx']} mjx-container); not rendered: {' | '.join(m['unrendered'][:8])}"
            )
        for err in m["errors"]:
            report.math.append(f"MathJax error: {err}")

        # Images: all loaded.
        imgs = page.evaluate(_IMAGES_JS)
        report.n_images = len(imgs)
        for img in imgs:
            if not (img["complete"] and img["width"] > 0):
                report.images.append(f"image {img['src']!r} did not load ({img['url']})")

        # Internal links.
        data = page.evaluate(_LINKS_JS)
        report.n_links = len(data["links"])
        report.links = check_links(html_root, page_file, data["links"], set(data["ids"]))

        if screenshot is not None:
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(screenshot), full_page=True, animations="disabled")
            report.screenshot = screenshot
    finally:
        page.close()
    return report


# --------------------------------------------------------------------------------------------
# Layout at a given viewport: overflow, raw Markdown, legible figures
# --------------------------------------------------------------------------------------------

# Font sizes of book/matplotlibrc that text in a figure can have (relative sizes resolved).
RC_FONT_KEYS = (
    "font.size",
    "axes.titlesize",
    "axes.labelsize",
    "xtick.labelsize",
    "ytick.labelsize",
    "legend.fontsize",
    "legend.title_fontsize",
    "figure.titlesize",
)
# Legibility criteria (the figure code must not set fonts below the rc sizes, see book/matplotlibrc):
# at 1280 px the smallest figure text must be no smaller than the page's body text; at 390 px (a
# phone) no smaller than PHONE_MIN_FONT_PX, with at least MIN_PIXELS_PER_CSS_PX image pixels per CSS
# pixel so that the figure stays sharp when the reader zooms in; and every PNG at MIN_DPI or more.
PHONE_MIN_FONT_PX = 10.0
MIN_PIXELS_PER_CSS_PX = 2.0
MIN_DPI = 200


def smallest_rc_font_pt(rc_file: Path) -> float:
    """The smallest font size (pt) that book/matplotlibrc gives any text of a figure."""
    import matplotlib
    from matplotlib.font_manager import font_scalings

    rc = matplotlib.rc_params_from_file(str(rc_file), use_default_template=True)
    base = float(rc["font.size"])
    sizes = []
    for key in RC_FONT_KEYS:
        v = rc[key]
        sizes.append(base * font_scalings[v] if isinstance(v, str) else float(v))
    return min(sizes)


def png_dpi(path: Path) -> float | None:
    """The resolution a PNG records (pHYs chunk; Matplotlib writes its dpi), or None."""
    from PIL import Image

    with Image.open(path) as im:
        dpi = im.info.get("dpi")
    return float(dpi[0]) if dpi else None


_LAYOUT_JS = r"""
(phone) => {
  const article = document.querySelector('article') || document.querySelector('main') || document.body;
  const outer = article.getBoundingClientRect();
  const pad = getComputedStyle(article);
  // The text column: the article without its padding (688 px at 1280, 358 px at 390).
  const box = {width: outer.width - parseFloat(pad.paddingLeft) - parseFloat(pad.paddingRight)};
  const out = {overflow: [], raw_markdown: [], images: [], body_px: null, article_px: box.width};
  const p = article.querySelector('p');
  if (p) out.body_px = parseFloat(getComputedStyle(p).fontSize);
  const describe = (el) => (el.textContent || '').trim().replace(/\s+/g, ' ').slice(0, 60);
  // Display math: the typeset formula must fit the width its container gives it (else it is cut
  // off or needs a sideways scroll).
  for (const c of article.querySelectorAll('mjx-container[display="true"]')) {
    const math = c.querySelector('mjx-math') || c;
    const need = math.getBoundingClientRect().width;
    const have = Math.min(c.clientWidth || c.getBoundingClientRect().width, box.width);
    if (need > have + 1) out.overflow.push(`display math ${Math.round(need)} px wide in ${Math.round(have)} px: ${describe(c)}`);
  }
  // Tables (see check_layout for the criterion).
  for (const t of article.querySelectorAll('table')) {
    const w = t.getBoundingClientRect().width;
    const head = Array.from(t.querySelectorAll('th'), th => th.textContent.trim()).slice(0, 4).join(' | ');
    if (phone) {
      if (w <= box.width + 1) continue;
      // The nearest box between the table and the article that does not let it overflow freely.
      let scroller = null;
      for (let e = t.parentElement; e && e !== article; e = e.parentElement) {
        if (getComputedStyle(e).overflowX !== 'visible') { scroller = e; break; }
      }
      const how = scroller ? getComputedStyle(scroller).overflowX : '';
      const sw = scroller ? scroller.getBoundingClientRect().width : 0;
      if (!scroller || !(how === 'auto' || how === 'scroll')) {
        out.overflow.push(`table ${Math.round(w)} px wide in a ${Math.round(box.width)} px column, not in a box that scrolls sideways${scroller ? ' (cut off: overflow-x ' + how + ')' : ''}: ${head}`);
      } else if (sw > box.width + 1) {
        out.overflow.push(`table ${Math.round(w)} px wide in a scrolling box ${Math.round(sw)} px wide, wider than the ${Math.round(box.width)} px column: ${head}`);
      }
    } else {
      // No wider than the column, nor than the theme's scrolling box around it.
      const holder = t.closest('.pst-scrollable-table-container');
      const have = holder ? Math.min(holder.clientWidth, box.width) : box.width;
      if (w > have + 1) out.overflow.push(`table ${Math.round(w)} px wide in a ${Math.round(have)} px column: ${head}`);
    }
  }
  // Printed output (a cell's text output): no line wider than the column (it would be cut off or
  // need a sideways scroll inside its box). Outputs in a collapsed toggle have no width: skipped.
  for (const pre of article.querySelectorAll('div.cell_output pre, div.output pre')) {
    const have = Math.min(pre.clientWidth, box.width);
    if (have > 0 && pre.scrollWidth > have + 1) out.overflow.push(`printed output ${pre.scrollWidth} px wide in ${Math.round(have)} px: ${describe(pre)}`);
  }
  // The page itself must not scroll sideways (something wider than the window, or cut off).
  const doc = document.documentElement;
  const sw = Math.max(doc.scrollWidth, document.body ? document.body.scrollWidth : 0);
  if (sw > doc.clientWidth + 1) out.overflow.push(`the page scrolls sideways: ${sw} px of content in a ${doc.clientWidth} px window`);
  // Markdown that was not rendered (e.g. a Markdown table printed as text).
  for (const line of (article.innerText || '').split('\n')) {
    if (/\|\s*:?-{3,}:?\s*\|/.test(line)) out.raw_markdown.push(line.trim().slice(0, 80));
  }
  for (const img of article.querySelectorAll('img')) {
    if (!img.naturalWidth) continue;
    out.images.push({src: img.getAttribute('src'), natural: img.naturalWidth,
                     rendered: img.getBoundingClientRect().width});
  }
  return out;
}
"""


#: Longest page at 1280 px: about 12 screens of a 720 px high viewport.
MAX_PAGE_SCREENS = 12
SCREEN_PX = 720


@contextlib.contextmanager
def offline_page(context, html_root: Path, rel: str):
    """The page `rel` opened offline (only local files load), its images loaded and math typeset;
    closed on exit."""
    page_file = html_root / rel
    page = context.new_page()
    page.route(
        "**/*",
        lambda route, request: (
            route.continue_() if scheme(request.url) in LOCAL_SCHEMES else route.abort()
        ),
    )
    try:
        page.goto(page_file.resolve().as_uri(), wait_until="load", timeout=30000)
        if static_math_count(page_file):
            try:
                page.wait_for_function(
                    "() => window.MathJax && MathJax.startup && MathJax.startup.promise",
                    timeout=15000,
                )
                page.evaluate("() => MathJax.startup.promise.then(() => true)")
            except PlaywrightError:
                pass  # reported by the math check of check_page
        page.evaluate(_IMAGES_JS)
        yield page
    finally:
        page.close()


def page_height(context, html_root: Path, rel: str) -> float:
    """Height (CSS px) of a page at the context's viewport, its images loaded and math typeset."""
    with offline_page(context, html_root, rel) as page:
        return float(page.evaluate("() => document.documentElement.scrollHeight"))


def check_layout(context, html_root: Path, rel: str, min_font_pt: float, phone: bool) -> list[str]:
    """Problems of one page at the context's viewport: overflowing display math and tables, a page
    that scrolls sideways, raw Markdown, and figures (PNG) whose smallest text renders too small or
    that are below MIN_DPI.

    The column is the article without its padding (688 px at 1280, 358 px at 390). Criteria:

    - display math: the typeset formula fits the column (and its container) at both widths;
    - tables, at the desktop width (``phone=False``): the table fits the column and the theme's
      scrolling table box (.pst-scrollable-table-container) around it;
    - tables, at the phone width (``phone=True``): a table wider than the column passes only if the
      nearest box between it and the article that does not let it overflow (computed overflow-x
      other than visible: the theme's .pst-scrollable-table-container or myst-nb's output box)
      scrolls sideways (overflow-x auto or scroll) and is itself no wider than the column, so the
      reader can scroll the table and nothing is cut off; a table in no such box, or in one that
      clips it (hidden, clip) or is wider than the column, fails;
    - printed output (``pre`` of a cell's output): no wider than its box and the column, at both
      widths (a wider line is cut off or scrolls inside its box);
    - the page (document) does not scroll sideways: its scrollWidth is at most its clientWidth
      (+1 px for rounding), at both widths;
    - figures (PNG with a recorded dpi): the smallest rc font size, scaled by the dpi and the shown
      over the natural width, is at least the body text at 1280 px and PHONE_MIN_FONT_PX at 390 px.
    """
    with offline_page(context, html_root, rel) as page:
        data = page.evaluate(_LAYOUT_JS, phone)
        width = page.viewport_size["width"] if page.viewport_size else "?"
    problems = [f"overflow at {width} px: {o}" for o in data["overflow"]]
    problems += [f"raw Markdown in the page: {line!r}" for line in data["raw_markdown"]]
    body = data["body_px"] or 16.0
    for img in data["images"]:
        src = img["src"] or ""
        if not src.lower().endswith(".png") or scheme(src) or img["rendered"] <= 0:
            continue  # not a local PNG, or not shown (inside a collapsed toggle)
        f = ((html_root / rel).parent / unquote(src)).resolve()
        dpi = png_dpi(f) if f.is_file() else None
        if dpi is None:
            continue  # not a Matplotlib figure (no resolution recorded)
        name = Path(src).name
        if dpi < MIN_DPI - 0.5:
            problems.append(f"figure {name}: {dpi:.0f} dpi, below {MIN_DPI}")
        scale = img["rendered"] / img["natural"]
        font_px = min_font_pt / 72.0 * dpi * scale
        if phone:
            if font_px < PHONE_MIN_FONT_PX:
                problems.append(
                    f"figure {name} at the phone width: smallest text {font_px:.1f} px "
                    f"(< {PHONE_MIN_FONT_PX:g} px; {img['natural']} px image shown at "
                    f"{img['rendered']:.0f} px)"
                )
            if 1 / scale < MIN_PIXELS_PER_CSS_PX:
                problems.append(
                    f"figure {name} at the phone width: {1 / scale:.1f} image pixels per CSS px "
                    f"(< {MIN_PIXELS_PER_CSS_PX:g}: blurs when zoomed)"
                )
        elif font_px < body - 0.5:  # half a pixel for rounding of the rendered width
            problems.append(
                f"figure {name}: smallest text {font_px:.1f} px at the column width, smaller than "
                f"the body text ({body:.0f} px; {img['natural']} px image shown at "
                f"{img['rendered']:.0f} px: wider than 7 in, or below {MIN_DPI} dpi?)"
            )
    return problems


# --------------------------------------------------------------------------------------------
# Numbers that could be mistaken for the paper's (static HTML)
# --------------------------------------------------------------------------------------------

_BARE_FIGURE = re.compile(r"^\s*(?:Fig(?:ure|s?\.)?)\s*\d+\b", re.IGNORECASE)


def numbering_problems(html_file: Path) -> list[str]:
    """Figure and equation numbers in a page that could be read as the paper's.

    The paper's figures are redrawn with captions "Paper Fig. N: ..."; the book's own figures have
    no number of Sphinx's (numbering is switched off in book/_ext/numbering.py) and no bare
    "Figure N." of their own; the book's own numbered equations print "(B.n)", the paper's carry
    their \\tag (rendered by MathJax, not a Sphinx number).
    """
    soup = BeautifulSoup(html_file.read_text(encoding="utf-8", errors="replace"), "html.parser")
    article = soup.find("article") or soup.find("main") or soup
    problems = []
    for num in article.select(".caption-number"):
        problems.append(f"automatic caption number {num.get_text(strip=True)!r}")
    for cap in article.select("figcaption, .caption"):
        texts = cap.select(".caption-text")  # the number, if any, is reported above
        text = " ".join(t.get_text(" ", strip=True) for t in texts) or cap.get_text(" ", strip=True)
        if _BARE_FIGURE.match(text):
            problems.append(f"caption with a bare figure number: {text[:60]!r}")
    for strong in article.find_all(["strong", "b"]):
        text = strong.get_text(" ", strip=True)
        if _BARE_FIGURE.match(text):
            problems.append(f"bold caption label with a bare figure number: {text[:60]!r}")
    for eqno in article.select(".eqno"):
        text = eqno.get_text("", strip=True).rstrip("#").strip()
        if re.fullmatch(r"\(\d+\)", text):
            problems.append(f"equation number {text} of Sphinx's, readable as the paper's")
    return problems


# --------------------------------------------------------------------------------------------
# Figures of the paper
# --------------------------------------------------------------------------------------------


def find_page(html_root: Path, stem: str) -> Path | None:
    """The built page for a page stem ("mass_loss_laws" or "book/mass_loss_laws")."""
    stem = stem.removesuffix(".html")
    if "/" in stem:
        p = html_root / f"{stem}.html"
        return p if p.is_file() else None
    for rel in built_pages(html_root):
        if Path(rel).stem == stem:
            return html_root / rel
    return None


def _caption_text(fig) -> str:
    cap = fig.find("figcaption") or fig.find(class_="caption")
    if cap is None:
        return ""
    texts = cap.select(".caption-text")
    if texts:
        return " ".join(t.get_text(" ", strip=True) for t in texts)
    for num in cap.select(".caption-number, .headerlink"):
        num.decompose()
    return cap.get_text(" ", strip=True)


def _figure_image_problem(html_file: Path, fig) -> str | None:
    img = fig.find("img")
    if img is None:
        return "the figure has no image"
    src = img.get("src", "")
    if scheme(src):
        return f"the figure's image {src!r} is not part of the book"
    f = (html_file.parent / unquote(src.split("#")[0])).resolve()
    if not f.is_file() or f.stat().st_size == 0:
        return f"the figure's image {src!r} is missing or empty"
    return None


def paper_figure_problems(html_root: Path, number: int, where: str) -> list[str]:
    """Problems with the counterpart of the paper's Figure `number` expected at `where`.

    `where` is a page stem ("mass_loss_laws") or a stem with the figure's id
    ("mass_loss_laws#fig-1").
    With an id: that element must be (or sit in) a figure with an image and a non-empty caption.
    Without: some figure on the page must have an image and a caption (without the book's own
    "Fig. N" number) that names the paper's figure: "Figure N", "Fig. N" or "Figs. N".
    """
    stem, _, fid = where.partition("#")
    html_file = find_page(html_root, stem)
    if html_file is None:
        return [f"page {stem!r} not built"]
    soup = BeautifulSoup(html_file.read_text(encoding="utf-8", errors="replace"), "html.parser")
    if fid:
        el = soup.find(id=fid)
        if el is None:
            return [f"no element with id {fid!r} on {html_file.name}"]
        fig = (
            el
            if el.name == "figure" or "figure" in (el.get("class") or [])
            else (el.find_parent("figure") or el.find("figure"))
        )
        if fig is None:
            return [f"element {fid!r} on {html_file.name} is not a figure"]
        problems = [] if _caption_text(fig) else [f"figure {fid!r} has no caption"]
        img = _figure_image_problem(html_file, fig)
        return problems + ([img] if img else [])
    pattern = re.compile(rf"\bFig(?:ure|s?\.)\s*{number}(?!\d)", re.IGNORECASE)
    figures = soup.find_all("figure") + soup.select("div.figure")
    reasons = []
    for fig in figures:
        caption = _caption_text(fig)
        if not pattern.search(caption):
            continue
        img = _figure_image_problem(html_file, fig)
        if img is None:
            return []
        reasons.append(img)
    page = html_file.relative_to(html_root).as_posix()
    found = len(figures)
    msg = f"no figure on {page} has a caption naming the paper's Figure {number} ({found} figures)"
    return reasons or [msg]


# --------------------------------------------------------------------------------------------
# Breaking a copy of the book on purpose (self-checks)
# --------------------------------------------------------------------------------------------


def copy_book(html_root: Path, dest: Path) -> Path:
    """A full copy (no links to the original files) of a built html folder."""
    shutil.copytree(html_root, dest, symlinks=False)
    return dest


def insert_into_article(html_file: Path, snippet: str) -> None:
    """Insert `snippet` at the start of the page's article body (or before </body>)."""
    text = html_file.read_text(encoding="utf-8")
    m = re.search(r"<article\b[^>]*>", text) or re.search(r"<main\b[^>]*>", text)
    if m:
        text = text[: m.end()] + snippet + text[m.end() :]
    else:
        text = text.replace("</body>", snippet + "</body>", 1)
    html_file.unlink()  # never write through to another file
    html_file.write_text(text, encoding="utf-8")


def replace_in_page(html_file: Path, old: str, new: str) -> None:
    text = html_file.read_text(encoding="utf-8")
    assert old in text, f"{old!r} not found in {html_file}"
    html_file.unlink()
    html_file.write_text(text.replace(old, new), encoding="utf-8")


def local_images(html_file: Path) -> list[str]:
    """The src of the images of a page's content whose files exist in the book."""
    soup = BeautifulSoup(html_file.read_text(encoding="utf-8", errors="replace"), "html.parser")
    srcs = []
    for img in soup.select("article img, main img"):
        src = img.get("src", "")
        if src and not scheme(src) and (html_file.parent / unquote(src)).is_file():
            srcs.append(src)
    return srcs


def page_with(html_root: Path, pages: list[str], what: str) -> str | None:
    """The first page that loads MathJax (what="math") or has a local image (what="image")."""
    for rel in pages:
        f = html_root / rel
        if not f.is_file():
            continue
        text = f.read_text(encoding="utf-8", errors="replace")
        if what == "math" and "_static/mathjax/" in text and static_math_count(f):
            return rel
        if what == "image" and local_images(f):
            return rel
    return None
