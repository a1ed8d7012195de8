"""Helpers of the figure tests: a figure measured as the book shows it."""

import io
from pathlib import Path

import matplotlib.pyplot as plt
from PIL import Image

BOOK_RC = Path(__file__).resolve().parents[1] / "book" / "matplotlibrc"


def book_png_width(draw) -> int:
    """Width (px) of the PNG of draw()'s figure as the book shows it: drawn with
    book/matplotlibrc and saved as the inline backend saves it (200 dpi, bbox_inches="tight")."""
    with plt.rc_context(fname=str(BOOK_RC)):
        fig, _ = draw()
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=200, bbox_inches="tight")
    plt.close(fig)
    return Image.open(buf).size[0]
