"""The package's one exception base.

Every error bt_arbrain raises on purpose derives from `ArbrainError`, so a caller (the
`arbrain` command, a script, a test) can tell "the system refused or failed, and says why"
from a programming error. Subclasses live next to the code that raises them and also
derive from the builtin that fits (ValueError for bad input, RuntimeError for a failure
at run time, KeyError for an unknown name), so existing `except ValueError` code keeps
working. `str(exc)` is always a one-line reason.
"""
from __future__ import annotations


class ArbrainError(Exception):
    """Base of every error bt_arbrain raises deliberately; str() is a one-line reason."""
