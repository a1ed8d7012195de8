"""Book-wide CSS (book/_ext/static/book.css): display math and result tables that fit a phone's
column, wrapped table headers. See the CSS file for each rule and tests/test_e2e_book.py for the
checks."""

from __future__ import annotations

from pathlib import Path

STATIC = Path(__file__).parent / "static"


def _add_static(app):
    app.config.html_static_path.append(str(STATIC))
    app.add_css_file("book.css")


def setup(app):
    app.connect("builder-inited", _add_static)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
