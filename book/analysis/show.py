"""How the chapters show a result that is not a figure: an HTML table or sentences, never a printout.

A printed line is cut at the column's edge on a phone and is read by nbval as one long string;
HTML wraps and is what the book's tables already are.
"""

from __future__ import annotations

import html

import pandas as pd
from IPython.display import HTML


def sentences(*lines: str) -> HTML:
    """Each line as a paragraph (the text is escaped)."""
    return HTML("".join(f"<p>{html.escape(line)}</p>" for line in lines))


def facts(values: dict, header: tuple[str, str] = ("", "")) -> HTML:
    """A two-column table, one row per item of ``values`` (already formatted strings)."""
    frame = pd.DataFrame({header[0]: list(values), header[1]: [str(v) for v in values.values()]})
    return HTML(frame.to_html(index=False))
