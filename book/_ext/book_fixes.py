"""Fixes for two browser-console errors of Jupyter Book 1.0.4 + Sphinx 7.4 + pydata-sphinx-theme 0.17.

1. Inline <script> blocks registered after builder-inited (sphinx-thebe's `const THEBE_JS_URL`,
   sphinx-togglebutton's selector) are written twice into every page; the second `const` raises
   "Identifier 'THEBE_JS_URL' has already been declared". Keep the first copy of each script.
2. pydata-sphinx-theme logs "Got invalid theme mode: . Resetting to auto." when the page context has
   no default_mode, as under Jupyter Book 1. Give it one (unless html_context sets it).
"""


def _fix_page(app, pagename, templatename, context, doctree):
    seen, kept = set(), []
    for js in context.get("script_files", []):
        key = (js.filename or "", tuple(sorted(js.attributes.items())))
        if key not in seen:
            seen.add(key)
            kept.append(js)
    context["script_files"] = kept
    if not context.get("default_mode"):
        context["default_mode"] = "light"


def setup(app):
    app.connect("html-page-context", _fix_page, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
