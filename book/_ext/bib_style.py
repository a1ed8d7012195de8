"""Author-year labels in the bibliography, to match the author-year citations of the text.

pybtex's default list style ("alpha") would label "Silling and Forrestal (2007)" [SF07]. The style
``authoryear`` (``bibtex_default_style`` in _config.yml) labels it "Silling and Forrestal, 2007"
("Forrestal et al., 1996" for three or more authors, the title for an entry without authors) and
sorts the list by author, year and title.
"""

from __future__ import annotations

from collections import Counter

from pybtex.plugin import register_plugin
from pybtex.style.formatting.unsrt import Style as UnsrtStyle
from pybtex.style.labels import BaseLabelStyle


def _label(entry) -> str:
    people = entry.persons.get("author") or entry.persons.get("editor") or []
    last = [" ".join(p.last_names) for p in people]
    if not last:
        names = entry.fields.get("title", entry.key).replace("{", "").replace("}", "")
    else:
        names = " and ".join(last) if len(last) <= 2 else f"{last[0]} et al."
    year = entry.fields.get("year")
    return f"{names}, {year}" if year else names


class AuthorYearLabels(BaseLabelStyle):
    def format_labels(self, sorted_entries):
        labels = [_label(entry) for entry in sorted_entries]
        count, seen = Counter(labels), Counter()
        for label in labels:
            # "Wen, 2000a", "Wen, 2000b"
            yield label + chr(ord("a") + seen[label]) if count[label] > 1 else label
            seen[label] += 1


class AuthorYearStyle(UnsrtStyle):
    default_label_style = AuthorYearLabels
    default_sorting_style = "author_year_title"


def setup(app):
    register_plugin("pybtex.style.formatting", "authoryear", AuthorYearStyle)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
