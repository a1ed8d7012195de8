"""Binder and Colab launch buttons that switch on when _config.yml names the repository.

_config.yml sets ``launch_buttons: binderhub_url`` and ``colab_url`` once and for all; the buttons
need the repository's URL, which this project has not recorded anywhere. sphinx-book-theme 1.3
crashes (TypeError in add_launch_buttons) when a launch service is set and ``repository: url`` is
empty, and it warns (which fails a -W build) when Colab is asked for a repository not on GitHub.
So, before the theme reads them, the services that cannot be served are switched off: none without
a repository URL, and Colab only for a GitHub URL. Setting ``repository: url:`` is then the one step
that turns the buttons on. The buttons are links: they make no request when the book is built or read.
"""

from __future__ import annotations

from sphinx.util import logging

logger = logging.getLogger(__name__)

SERVICES = ("binderhub_url", "jupyterhub_url", "colab_url", "deepnote_url", "jupyterlite_url")


def _usable_services(app, config):
    options = config.html_theme_options
    buttons = dict(options.get("launch_buttons") or {})
    url = (options.get("repository_url") or "").strip()
    if not url:
        off = [s for s in SERVICES if buttons.get(s)]
        for s in off:
            buttons[s] = ""
        if off:
            logger.info("launch buttons off until _config.yml sets repository: url: (%s)", off)
    elif buttons.get("colab_url") and not url.startswith("https://github.com/"):
        buttons["colab_url"] = ""
        logger.info("Colab button off: Colab opens notebooks from GitHub only, not %s", url)
    options["launch_buttons"] = buttons


def setup(app):
    app.connect("config-inited", _usable_services, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
