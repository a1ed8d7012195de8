"""Figure and equation numbers that cannot be mistaken for the paper's.

Jupyter Book 1 forces Sphinx's ``numfig`` on (``numfig: false`` in _config.yml is overridden), so
every captioned figure, table and code block would get a book-wide running number ("Fig. 8") that
clashes with the paper's Figs. 1-7. This extension removes those numbers after Sphinx has assigned
them: a caption is the author's own text, and a redrawn paper figure says which one it is
("Paper Fig. 4: ..."). Section numbers are kept. A ``{numref}`` to a figure, table or code block
then fails the build (-W), as it should: there is no number to print.

Equations: the paper's equations are displayed with their own number through ``\\tag{n}``
(MathJax prints it). Sphinx numbers every labelled display (``$$ ... $$ (label)``) and every
un-starred amsmath environment with a page-wide counter (1), (2), ... of its own, which both
duplicates the tag ("(13)" and a stray "(1)") and produces numbers that read like the paper's.
So: a display holding ``\\tag`` gets no Sphinx number; every other numbered display on a page gets
``book_equation_format`` (default "B.{n}", n counting the page's untagged numbered displays), in the
display and in ``{eq}`` references alike; an ``{eq}`` reference to a tagged display prints its tag.
A tagged display broken over lines (``\\begin{aligned}...\\end{aligned}\\tag{2}`` inside ``$$``) is
passed to MathJax without Sphinx's split wrapper, in which MathJax refuses a tag.
"""

from __future__ import annotations

import re

from docutils import nodes

# Enumerable node types whose automatic numbers are removed (section numbers stay).
UNNUMBERED_TYPES = ("figure", "table", "code-block")


def _page_equation_numbers(app, config):
    # With math_numfig, Sphinx would print its own running numbers from numfig instead of
    # node["number"], which _renumber_equations sets.
    config.math_numfig = False


def _drop_fignumbers(app, env):
    for numbers in env.toc_fignumbers.values():
        for figtype in UNNUMBERED_TYPES:
            numbers.pop(figtype, None)
    return []


def _renumber_equations(app, doctree):
    domain = app.env.get_domain("math")
    fmt = app.config.book_equation_format
    count = 0
    for node in list(doctree.findall(nodes.math_block)):
        tag = re.search(r"\\tag\{([^}]*)\}", node.astext())
        if tag:
            _unsplit(node)
        if not node.get("number"):
            continue
        if tag:
            node["number"] = None  # MathJax prints the tag; a second number would contradict it
            number = tag.group(1)
        else:
            count += 1
            number = node["number"] = fmt.format(n=count)
        label = node.get("label")
        if label in domain.equations:
            docname, _ = domain.equations[label]
            domain.equations[label] = (docname, number)  # what {eq}`label` prints


def _unsplit(node):
    """A tagged display broken over lines (an aligned block, then the tag) as MathJax accepts it.

    Sphinx wraps every display that contains a line break (a double backslash) in a split
    environment, where MathJax refuses the tag ("tag not allowed in split environment"). Written
    out unwrapped (nowrap), with the display delimiters, it renders as typed.
    """
    text = node.astext()
    if node.get("nowrap") or "\\\\" not in text or "\n\n" in text.strip():
        return
    node["nowrap"] = True
    node.children = [nodes.Text(f"\\[{text}\\]")]


def setup(app):
    app.add_config_value("book_equation_format", "B.{n}", "env", types=[str])
    app.connect("config-inited", _page_equation_numbers, priority=900)
    # After Sphinx's own TocTreeCollector (default priority 500) has assigned the numbers.
    app.connect("env-get-updated", _drop_fignumbers, priority=900)
    app.connect("doctree-read", _renumber_equations, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "env_version": 2}
