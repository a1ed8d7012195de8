# Jupyter Book 1 configuration. The content lives under book/; this file and _toc.yml sit at the root.
title: "Abrasion of ogive-nose projectiles in concrete: an open replication"
author: The abrasion-replication contributors
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, .venv, "**.ipynb_checkpoints", .pytest_cache, .hypothesis, README.md, data, tests, benchmarks, scripts, src, .ci, .github]

# The chapters are executed by `make notebooks` (scripts/execute_notebooks.py, over both cores),
# which `make book` runs first; the build renders their outputs. `make test` re-executes every
# chapter and requires the committed outputs (nbval, and --check field by field).
execute:
  execute_notebooks: "off"
  timeout: 300
  allow_errors: false
  raise_on_error: true

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist

bibtex_bibfiles:
  - references.bib

html:
  use_issues_button: false
  use_repository_button: false
  use_edit_page_button: false
  use_download_button: false
  home_page_in_navbar: true
  extra_footer: "Code: MIT licence. Data: see the data appendix for the sources and their terms."

# Launch buttons (Binder, Colab) on every chapter. They are links, not requests: the build and the
# built pages stay offline. No repository URL of this project is recorded yet, and none may be
# invented, so they are off (book/_ext/book_fixes.py switches a service off while it cannot
# be served). THE ONE STEP that turns them on: set `url:` below to the public repository, e.g.
# https://github.com/ORG/REPO (Colab needs GitHub; Binder takes any git host), and `branch:` to the
# branch the book is published from; then run `make notebooks` so that each chapter's first,
# hidden cell (which pip-installs the package when a chapter runs where `replicate` is missing)
# carries the same URL (scripts/execute_notebooks.py writes it from this file).
repository:
  url: ""
  branch: main
  path_to_book: ""

launch_buttons:
  notebook_interface: classic
  binderhub_url: "https://mybinder.org"
  colab_url: "https://colab.research.google.com"
  jupyterhub_url: ""
  thebe: false

latex:
  latex_documents:
    targetname: book.tex

sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
  # book/_ext (see each module's docstring): book_fixes removes a browser-console error of JB1 +
  # Sphinx 7.4 and keeps the launch buttons off until `repository: url:` is set; numbering removes
  # Sphinx's automatic figure/table numbers (JB1 forces numfig on, so `numfig: false` has no effect)
  # and numbers the book's own equations (B.n) so that only the paper's equations (their
  # \tag{1}-\tag{22}) and figures ("Paper Fig. N:" captions) carry plain numbers; bib_style gives
  # the bibliography author-year labels matching the author-year citations;
  # book/_ext/static/book.css makes display math and tables fit a phone's column.
  local_extensions:
    book_fixes: book/_ext
    numbering: book/_ext
    bib_style: book/_ext
  config:
    bibtex_reference_style: author_year
    bibtex_default_style: authoryear
    book_equation_format: "B.{n}"
    math_eqref_format: "({number})"
    nb_execution_show_tb: true
    suppress_warnings: ["mystnb.unknown_mime_type"]
    html_show_copyright: false
    html_last_updated_fmt: ""
    html_static_path: [book/_ext/static]
    html_css_files: [book.css]
    # pydata-sphinx-theme logs "Got invalid theme mode: ." when a page has no default_mode (JB1).
    html_context: {default_mode: light}
    math_numfig: false  # else Sphinx prints its running numbers, not those of book/_ext/numbering
