"""Helpers of the figure tests: a figure measured as the book shows it."""

import io
from pathlib import Path

import matplotlib.pyplot as plt
from e2e_helpers import PHONE_MIN_FONT_PX, smallest_rc_font_pt
from PIL import Image

BOOK_RC = Path(__file__).resolve().parents[1] / "book" / "matplotlibrc"
#: The text column on a phone (390 px window) in CSS px (the smallest legible text there:
#: e2e_helpers.PHONE_MIN_FONT_PX, as the browser tests measure it).
PHONE_COLUMN_PX = 358
__all__ = ["PHONE_MIN_FONT_PX", "book_png", "book_png_width", "phone_font_px", "rc_min_font_pt"]


def rc_min_font_pt() -> float:
    """The smallest font size (pt) book/matplotlibrc gives any text (as the browser tests read it)."""
    return smallest_rc_font_pt(BOOK_RC)


def book_png(draw):
    """draw()'s figure drawn with book/matplotlibrc and saved as the inline backend saves it
    (200 dpi, bbox_inches="tight"): (figure, PNG width in px, PNG dpi). The figure stays open."""
    with plt.rc_context(fname=str(BOOK_RC)):
        fig, _ = draw()
        buf = io.BytesIO()
        fig.savefig(buf, format="png", bbox_inches="tight")
    im = Image.open(buf)
    return fig, im.size[0], float(im.info["dpi"][0])


def phone_font_px(font_pt: float, width_px: int, dpi: float) -> float:
    """CSS px of font_pt text of a PNG width_px wide at dpi, shown in the phone's column (never
    enlarged beyond its natural CSS size, one image pixel per CSS px)."""
    return font_pt / 72.0 * dpi * min(PHONE_COLUMN_PX, width_px) / width_px


def book_png_width(draw) -> int:
    """Width (px) of the PNG of draw()'s figure as the book shows it (see book_png)."""
    fig, width, _ = book_png(draw)
    plt.close(fig)
    return width
