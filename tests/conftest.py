"""Hypothesis profiles: "ci" (deterministic) when the environment sets CI, "dev" otherwise.

``HYPOTHESIS_PROFILE`` picks a profile by name, for example ``HYPOTHESIS_PROFILE=thorough`` for a
long search. Every profile has no deadline: run times depend on how busy the machine is.
"""

import os

from hypothesis import settings

# CI: the same examples on every run (derandomized) and no example database, so that a fresh
# clone and a CI run test exactly what was tested here.
settings.register_profile("ci", derandomize=True, database=None, deadline=None, max_examples=100)
# Developers: random examples, more of them, failures remembered in .hypothesis/.
settings.register_profile("dev", deadline=None, max_examples=200)
settings.register_profile("thorough", deadline=None, max_examples=3000)
settings.load_profile(
    os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "dev")
)
