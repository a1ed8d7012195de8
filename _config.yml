# Jupyter Book 1 configuration. The content lives under book/; this file and _toc.yml sit at the root.
title: "Abrasion of ogive-nose projectiles in concrete: an open replication"
author: The abrasion-replication contributors
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, .venv, "**.ipynb_checkpoints", .pytest_cache, .hypothesis, README.md, data, tests, benchmarks, scripts, src, .ci, .github]

execute:
  execute_notebooks: force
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

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  thebe: false
  colab_url: ""

latex:
  latex_documents:
    targetname: book.tex

sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
  # book/_ext/book_fixes.py: removes two browser-console errors of JB1 + Sphinx 7.4 (see its docstring).
  local_extensions:
    book_fixes: book/_ext
  config:
    bibtex_reference_style: author_year
    numfig: false
    math_numfig: false
    math_eqref_format: "({number})"
    nb_execution_show_tb: true
    suppress_warnings: ["mystnb.unknown_mime_type"]
    html_show_copyright: false
    html_last_updated_fmt: ""
