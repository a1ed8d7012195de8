"""``python -m replicate``: see :mod:`replicate.cli`."""

import sys

from .cli import main

sys.exit(main())
