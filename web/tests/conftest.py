"""Fixtures of the viewer tests (defined in viewer_support, imported here so pytest finds them)."""

from viewer_support import *  # noqa: F401,F403
