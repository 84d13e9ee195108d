"""The scenario layer's one named error."""

from __future__ import annotations


class ScenarioError(ValueError):
    """A scenario file that cannot be used; the message names the file, the key, the value and
    the range."""
