"""Fixes for Jupyter Book 1.0.4 + Sphinx 7.4 + sphinx-book-theme 1.3 (see also html_context).

1. Inline <script> blocks registered after builder-inited (sphinx-thebe's `const THEBE_JS_URL`,
   sphinx-togglebutton's selector) are written twice into every page; the second `const` raises
   "Identifier 'THEBE_JS_URL' has already been declared" in the browser. Keep the first copy.
2. sphinx-book-theme crashes (TypeError in add_launch_buttons) when a launch service is set and
   ``repository: url`` is empty, and warns (failing a -W build) when Colab is asked for a repository
   not on GitHub. So those services are switched off before the theme reads them; setting
   ``repository: url:`` is the one step that turns the buttons on (links: they make no request).
"""

from sphinx.util import logging

logger = logging.getLogger(__name__)


def _dedup_scripts(app, pagename, templatename, context, doctree):
    first = {}
    for js in context.get("script_files", []):
        first.setdefault((js.filename or "", tuple(sorted(js.attributes.items()))), js)
    context["script_files"] = list(first.values())


def _usable_services(app, config):
    options = config.html_theme_options
    buttons = dict(options.get("launch_buttons") or {})
    url = (options.get("repository_url") or "").strip()
    if not url:
        off = [s for s, service_url in buttons.items() if s.endswith("_url") and service_url]
        buttons |= dict.fromkeys(off, "")
        if off:
            logger.info("launch buttons off until _config.yml sets repository: url: (%s)", off)
    elif buttons.get("colab_url") and not url.startswith("https://github.com/"):
        buttons["colab_url"] = ""
        logger.info("Colab button off: Colab opens notebooks from GitHub only, not %s", url)
    options["launch_buttons"] = buttons


def setup(app):
    app.connect("html-page-context", _dedup_scripts, priority=900)
    app.connect("config-inited", _usable_services, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
