"""Figure and equation numbers that cannot be mistaken for the paper's.

Jupyter Book 1 forces Sphinx's ``numfig`` on, so every captioned figure, table and code block would
get a running number ("Fig. 8") that clashes with the paper's Figs. 1-7. They are removed after
Sphinx assigned them: a redrawn paper figure says which one it is ("Paper Fig. 4: ..."). Section
numbers stay; a ``{numref}`` to a figure then fails the build (-W), as it should.

The paper's equations carry their own number through ``\\tag{n}`` (MathJax prints it). Sphinx
numbers every labelled display with a page counter (1), (2), ... that duplicates the tag and reads
like the paper's. So a display holding ``\\tag`` gets no Sphinx number and ``{eq}`` prints its tag;
every other numbered display gets ``book_equation_format`` ("B.{n}", n counting the page's untagged
numbered displays). ``math_numfig: false`` (_config.yml) makes Sphinx print these numbers.
"""

from __future__ import annotations

import re

from docutils import nodes


def _drop_fignumbers(app, env):
    for numbers in env.toc_fignumbers.values():
        for figtype in ("figure", "table", "code-block"):
            numbers.pop(figtype, None)
    return []


def _renumber_equations(app, doctree):
    domain = app.env.get_domain("math")
    count = 0
    for node in list(doctree.findall(nodes.math_block)):
        text = node.astext()
        tag = re.search(r"\\tag\{([^}]*)\}", text)
        # Sphinx wraps a display with a line break in a split environment, where MathJax refuses
        # a tag: a tagged multi-line display is written out unwrapped (nowrap), as typed.
        if tag and not node.get("nowrap") and "\\\\" in text and "\n\n" not in text.strip():
            node["nowrap"] = True
            node.children = [nodes.Text(f"\\[{text}\\]")]
        if not node.get("number"):
            continue
        if tag:
            node["number"] = None  # MathJax prints the tag; a second number would contradict it
            number = tag.group(1)
        else:
            count += 1
            number = node["number"] = app.config.book_equation_format.format(n=count)
        if node.get("label") in domain.equations:
            docname, _ = domain.equations[node["label"]]
            domain.equations[node["label"]] = (docname, number)  # what {eq}`label` prints


def setup(app):
    app.add_config_value("book_equation_format", "B.{n}", "env", types=[str])
    # After Sphinx's own TocTreeCollector (default priority 500) has assigned the numbers.
    app.connect("env-get-updated", _drop_fignumbers, priority=900)
    app.connect("doctree-read", _renumber_equations, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "env_version": 2}
