"""The commands of the ``cascade`` binary as Python functions.

Each function's keyword arguments are the command's flags (``--dwell-ratio`` is
``dwell_ratio=``, ``--from`` is ``from_=``), read from the binary's own flag table
(``_native.commands()``), and it returns the document ``cascade COMMAND ... --json``
prints, as ``json.loads`` gives it: the same code runs in-process, so the keys and
values are the CLI's for the same inputs. Nothing here computes.
"""

from __future__ import annotations

import inspect
import json
import math
import numbers
import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from . import _native
from ._errors import ParameterError, from_native, keyword, pythonic

#: Every command of the binary and its flags (name, type, default, help, ...).
COMMANDS: Dict[str, Dict[str, Any]] = {
    c["name"]: c for c in json.loads(_native.commands()) if c["name"] != "help"
}

#: Flags a Python call never takes: it always asks for the JSON document, quietly.
ALWAYS = {"json", "quiet"}


def _number(name: str, value: Any) -> str:
    if isinstance(value, bool) or value is None:
        raise ParameterError(f"{name} must be a number, got {value!r}", name)
    try:
        return repr(float(value))
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}", name) from None


def _integer(name: str, value: Any) -> str:
    if isinstance(value, numbers.Integral) and not isinstance(value, bool):
        return str(int(value))
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        v = float(value)
        if math.isfinite(v) and v == int(v):
            return str(int(v))
    raise ParameterError(f"{name} must be a whole number, got {value!r}", name)


def _values(arg: Mapping[str, Any], name: str, value: Any) -> List[str]:
    """The command-line words of one keyword argument (none for False or None)."""
    kind = arg["type"]
    if value is None or (kind == "bool" and value is False):
        return []
    if kind == "bool":
        if value is not True:
            raise ParameterError(f"{name} must be True or False, got {value!r}", name)
        return [f"--{arg['long']}"]
    if arg["multiple"] and not arg["positional"] and isinstance(value, numbers.Real):
        value = [value]  # one value of a list flag
    if kind == "point" or (arg["multiple"] and not arg["positional"]):
        if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
            want = "three numbers x, y, z" if kind == "point" else "a sequence"
            raise ParameterError(f"{name} must be {want}, got {value!r}", name)
        items = list(value)
        if kind == "point" and len(items) != 3:
            raise ParameterError(f"{name} must be three numbers x, y, z, got {value!r}", name)
        word = ",".join(_one("float" if kind == "point" else kind, name, v) for v in items)
        return [f"--{arg['long']}={word}"]
    if arg["positional"]:
        items = list(value) if arg["multiple"] else [value]
        return [_one(kind, name, v) for v in items]
    return [f"--{arg['long']}={_one(kind, name, value)}"]


def _one(kind: str, name: str, value: Any) -> str:
    if kind == "float":
        return _number(name, value)
    if kind == "int":
        return _integer(name, value)
    if kind == "path":
        return os.fspath(value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def argv(command: str, arguments: Mapping[str, Any], fixed: Sequence[str] = ()) -> List[str]:
    """The command line of ``command`` for keyword arguments (positional ones last)."""
    args = {keyword(a["id"]): a for a in COMMANDS[command]["args"]}
    words, tail = [command, *fixed], []
    for name, value in arguments.items():
        part = _values(args[name], name, value)
        (tail if args[name]["positional"] else words).extend(part)
    return words + (["--", *tail] if tail else [])


def call(words: List[str]) -> Tuple[int, str]:
    """Runs a command line in-process: its exit code and its stdout."""
    try:
        return _native.run(words)
    except _native.NativeError as e:
        raise from_native(e) from None


def _default(arg: Mapping[str, Any]) -> Any:
    d = arg["default"]
    if arg["type"] == "bool":
        return False
    if not d:
        return None
    if arg["type"] == "float":
        v = [float(x) for x in d]
        return v[0] if len(v) == 1 and not arg["multiple"] else v
    if arg["type"] == "int":
        return int(d[0])
    if arg["type"] == "point":
        return tuple(float(x) for x in d[0].split(","))
    return d[0]


def parameters(command: str, exclude: Iterable[str] = ()) -> List[inspect.Parameter]:
    """The signature's parameters of ``command``: positional ones first, the flags
    keyword-only, required ones without a default."""
    skip = ALWAYS | set(exclude)
    out: List[inspect.Parameter] = []
    for a in COMMANDS[command]["args"]:
        if a["id"] in skip:
            continue
        kind = (
            inspect.Parameter.POSITIONAL_OR_KEYWORD
            if a["positional"]
            else inspect.Parameter.KEYWORD_ONLY
        )
        default = inspect.Parameter.empty if a["required"] else _default(a)
        out.append(inspect.Parameter(keyword(a["id"]), kind, default=default))
    out.sort(key=lambda p: p.kind != inspect.Parameter.POSITIONAL_OR_KEYWORD)
    return out


_UNITS_NOTE = (
    "SI units throughout (m, s, kg; angles in degrees); every value is checked by the "
    "library, and one out of its range raises ParameterError naming it, its value and "
    "the valid range."
)


def docstring(command: str, summary: str, returns: str, exclude: Iterable[str] = ()) -> str:
    """A numpydoc docstring from the command's help: what it does, every parameter with
    its unit and range, what it returns."""
    spec = COMMANDS[command]
    # the command's own words, its flags written as keywords (without a repeat of the summary)
    text = spec["help"].split("\n\nUsage:")[0].strip()
    # the command line's examples stay in `cascade CMD --help`
    text = pythonic("\n\n".join(p for p in text.split("\n\n") if not p.startswith("Example")))
    lines = [summary, ""]
    if text and text != pythonic(spec["about"]):
        lines += [text, ""]
    lines += [_UNITS_NOTE, "", "Parameters", "----------"]
    skip = ALWAYS | set(exclude)
    for a in spec["args"]:
        if a["id"] in skip:
            continue
        t = a["type"] if not a["choices"] else " | ".join(repr(c) for c in a["choices"])
        d = "required" if a["required"] else f"default {_default(a)!r}"
        lines.append(f"{keyword(a['id'])} : {t}, {d}")
        for h in pythonic(a["help"]).splitlines():
            lines.append(f"    {h}".rstrip())
    lines += ["", "Returns", "-------", returns, ""]
    return "\n".join(lines)


def command(
    name: str,
    summary: str,
    returns: str,
    *,
    exclude: Iterable[str] = (),
    fixed: Sequence[str] = ("--json",),
    result: Optional[Callable[[int, str, Dict[str, Any]], Any]] = None,
    python_name: Optional[str] = None,
) -> Callable[..., Any]:
    """A Python function for the command ``name``, its signature and docstring read from
    the command's flags; ``result`` turns (exit code, stdout, arguments) into the value
    (default: the JSON document)."""
    exclude = set(exclude)
    sig = inspect.Signature(parameters(name, exclude))

    def run(*args: Any, **kwargs: Any) -> Any:
        bound = sig.bind(*args, **kwargs)
        code, out = call(argv(name, bound.arguments, fixed))
        if result is not None:
            return result(code, out, bound.arguments)
        return json.loads(out)

    run.__name__ = run.__qualname__ = python_name or name
    run.__module__ = "cascade_juggling"
    run.__signature__ = sig  # type: ignore[attr-defined]
    run.__doc__ = docstring(name, summary, returns, exclude)
    return run
