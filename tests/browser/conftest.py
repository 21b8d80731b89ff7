"""Fixtures of the browser tests (defined in browser_support, imported here so pytest finds them)."""

from browser_support import *  # noqa: F401,F403
