"""The exceptions of cascade_juggling: every failure is a :class:`CascadeError`."""

from __future__ import annotations

import re
from typing import Optional

__all__ = [
    "CascadeError",
    "ParameterError",
    "SiteswapError",
    "UnreachableError",
    "MergeError",
    "CascadeIOError",
    "InternalError",
]


class CascadeError(Exception):
    """The base class of every error cascade_juggling raises."""


class ParameterError(CascadeError, ValueError):
    """A keyword argument out of its valid range, unreadable, or in conflict with another.

    The message names the argument, its value and the valid range, as in
    ``speed must be in [0.000001, 100000] m/s, got -1``; the parts are also attributes:
    ``parameter`` (the keyword's name), ``value`` and ``allowed`` (as written in the
    message; ``None`` where the message has no such part).
    """

    parameter: Optional[str]
    value: Optional[str]
    allowed: Optional[str]

    def __init__(self, message: str, parameter: Optional[str] = None) -> None:
        super().__init__(message)
        m = re.match(r"^(?:element \d+: )?(\S+?):? must be (.*), got (.*)$", message, re.S)
        named = re.match(r"^(?:element \d+: )?([a-z][a-z0-9_]*)(?::| must | needs | is )", message)
        self.parameter = parameter or (m.group(1) if m else named.group(1) if named else None)
        self.allowed = m.group(2) if m else None
        self.value = m.group(3) if m else None


class SiteswapError(CascadeError, ValueError):
    """A pattern that is not siteswap notation, or not a valid siteswap (the message
    says why and where)."""


class UnreachableError(CascadeError):
    """No flight reaches the asked catch height or target (the message names the
    arguments that set it and the nearest reachable value)."""


class MergeError(CascadeError, ValueError):
    """Shards that are not slices of one Monte Carlo run."""


class CascadeIOError(CascadeError, OSError):
    """A file that could not be read or written."""


class InternalError(CascadeError):
    """A failure inside the native library (a bug: please report it). The interpreter
    goes on; the call had no effect."""


_KINDS = {
    "parameter": ParameterError,
    "siteswap": SiteswapError,
    "unreachable": UnreachableError,
    "merge": MergeError,
    "io": CascadeIOError,
    "internal": InternalError,
    "other": CascadeError,
}

# the keyword names that differ from the flag's (a Python keyword)
_RENAMED = {"from": "from_"}
_FLAG = re.compile(r"--([a-z][a-z0-9-]*)(?: <[^>]*>)?(?:\.\.\.)?")


def keyword(flag_id: str) -> str:
    """The keyword argument of the flag whose clap id is ``flag_id``."""
    return _RENAMED.get(flag_id, flag_id)


def pythonic(message: str) -> str:
    """A command-line message with every ``--flag-name`` written as its keyword."""
    message = message.replace("--from/--to", "from_/to")
    return _FLAG.sub(lambda m: keyword(m.group(1).replace("-", "_")), message)


def from_native(e: BaseException) -> CascadeError:
    """The exception for a ``NativeError(kind, message)`` of the native module."""
    kind, message = e.args if len(e.args) == 2 else ("other", str(e))
    return _KINDS.get(kind, CascadeError)(pythonic(message))
