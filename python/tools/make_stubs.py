"""Writes cascade_juggling/__init__.pyi: the type stubs of the package.

The functions made from the CLI's commands get their parameters from the binary's own
flag table (through the installed package), so the stubs cannot drift from the flags;
tests/test_api.py checks that the committed file is what this script writes.

    python tools/make_stubs.py          # rewrite the stubs
    python tools/make_stubs.py --check  # exit 1 if they are stale
"""

from __future__ import annotations

import inspect
import sys
from pathlib import Path

import cascade_juggling as cj
from cascade_juggling import _cli

HEAD = '''# Type stubs of cascade_juggling. Written by tools/make_stubs.py: do not edit by hand.
from __future__ import annotations

import os
from typing import Any, Dict, List, Literal, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
STANDARD_GRAVITY_M_S2: float
FLIGHT_COLUMNS: Tuple[str, ...]
AIM_COLUMNS: Tuple[str, ...]

_Point = Sequence[float]
_Path = Union[str, os.PathLike[str]]
_Method = Literal["hodograph", "integrator"]
_Ball = Literal["beanbag", "stage"]

class CascadeError(Exception): ...
class ParameterError(CascadeError, ValueError):
    parameter: Optional[str]
    value: Optional[str]
    allowed: Optional[str]
    def __init__(self, message: str, parameter: Optional[str] = ...) -> None: ...
class SiteswapError(CascadeError, ValueError): ...
class UnreachableError(CascadeError): ...
class MergeError(CascadeError, ValueError): ...
class CascadeIOError(CascadeError, OSError): ...
class InternalError(CascadeError): ...

class Positions(NamedTuple):
    t_s: npt.NDArray[np.float64]
    xyz_m: npt.NDArray[np.float64]
    in_flight: npt.NDArray[np.bool_]

class Siteswap:
    def __init__(self, pattern: str) -> None: ...
    @property
    def pattern(self) -> str: ...
    @property
    def valid(self) -> bool: ...
    @property
    def reason(self) -> Optional[str]: ...
    @property
    def balls(self) -> Optional[int]: ...
    @property
    def period(self) -> int: ...
    @property
    def position(self) -> Optional[int]: ...
    @property
    def jugglers(self) -> int: ...
    @property
    def minimal_period(self) -> int: ...
    @property
    def states(self) -> List[str]: ...
    @property
    def orbits(self) -> List[Dict[str, Any]]: ...
    @property
    def ground_state(self) -> bool: ...
    @property
    def prime(self) -> bool: ...
    def check(self) -> Siteswap: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def fly(self, **kwargs: Any) -> Dict[str, Any]: ...

def throw(
    *,
    speed: float,
    angle: float,
    azimuth: float = ...,
    from_: _Point = ...,
    catch_height: float = ...,
    wind: Optional[_Point] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[_Ball] = ...,
    drag_coefficient: Union[float, Literal["morrison"], None] = ...,
    method: _Method = ...,
) -> Dict[str, Any]: ...
def flights(
    speed: npt.ArrayLike,
    angle: npt.ArrayLike,
    *,
    azimuth: npt.ArrayLike = ...,
    catch_height: npt.ArrayLike = ...,
    wind: Optional[_Point] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[_Ball] = ...,
    drag_coefficient: Union[float, Literal["morrison"], None] = ...,
    method: _Method = ...,
    on_error: Literal["raise", "nan"] = ...,
    frame: bool = ...,
) -> Any: ...
def aim(
    to: npt.ArrayLike,
    *,
    from_: npt.ArrayLike = ...,
    flight_time: Optional[npt.ArrayLike] = ...,
    speed: Optional[npt.ArrayLike] = ...,
    arc: Literal["low", "high"] = ...,
    wind: Optional[_Point] = ...,
    gravity: float = ...,
    linear_drag: Optional[float] = ...,
    quadratic_drag: Optional[float] = ...,
    ball: Optional[_Ball] = ...,
    drag_coefficient: Union[float, Literal["morrison"], None] = ...,
    method: _Method = ...,
    on_error: Literal["raise", "nan"] = ...,
    frame: bool = ...,
) -> Any: ...
def merge(shards: Sequence[Union[Dict[str, Any], str, os.PathLike[str]]]) -> Dict[str, Any]: ...
def sweep(function: Any, parameter: str, values: Any, *, client: Any = ..., **kwargs: Any) -> List[Any]: ...
'''

TYPES = {"float": "float", "int": "int", "bool": "bool", "str": "str", "path": "_Path", "point": "_Point"}

# the functions made from commands, and what each returns
GENERATED = [
    ("schedule", "Dict[str, Any]"),
    ("stability", "Dict[str, Any]"),
    ("design", "Dict[str, Any]"),
    ("lagrange", "Dict[str, Any]"),
    ("pattern", "Dict[str, Any]"),
    ("animate", "Dict[str, Any]"),
    ("fit", "Dict[str, Any]"),
    ("take", "str"),
    ("siteswap", "Dict[str, Any]"),
    ("generate", "Dict[str, Any]"),
    ("transition", "Dict[str, Any]"),
    ("robot", "Any"),
    ("export", "str"),
    ("import_pattern", "Dict[str, Any]"),
    ("reproduce", "Dict[str, Any]"),
    ("flights_file", "str"),
    ("positions", "Positions"),
    ("montecarlo", "Dict[str, Any]"),
]
COMMAND_OF = {"flights_file": "flights", "positions": "pattern", "import_pattern": "import"}
EXTRA = {"shard": "Optional[Tuple[int, int]]", "client": "Any", "shards": "Optional[int]"}


def annotation(command: str, name: str) -> str:
    if name in EXTRA:
        return EXTRA[name]
    arg = next(a for a in _cli.COMMANDS[command]["args"] if _cli.keyword(a["id"]) == name)
    t = TYPES[arg["type"]]
    if arg["choices"]:
        t = "Literal[" + ", ".join(repr(c) for c in arg["choices"]) + "]"
    if arg["multiple"]:
        t = f"Sequence[{t}]"
    return t


def stub(name: str, returns: str) -> str:
    command = COMMAND_OF.get(name, name)
    sig = inspect.signature(getattr(cj, name))
    parts, star = [], False
    for p in sig.parameters.values():
        if p.kind is inspect.Parameter.KEYWORD_ONLY and not star:
            parts.append("*")
            star = True
        t = annotation(command, p.name)
        if p.default is inspect.Parameter.empty:
            parts.append(f"{p.name}: {t}")
        else:
            if p.default is None and not t.startswith("Optional") and t != "Any":
                t = f"Optional[{t}]"
            parts.append(f"{p.name}: {t} = ...")
    body = "".join(f"    {x},\n" for x in parts)
    return f"def {name}(\n{body}) -> {returns}: ...\n"


def render() -> str:
    return HEAD + "".join(stub(n, r) for n, r in GENERATED)


def main() -> int:
    path = Path(__file__).resolve().parent.parent / "cascade_juggling" / "__init__.pyi"
    text = render()
    if "--check" in sys.argv:
        if path.read_text(encoding="utf-8") != text:
            print(f"{path} is stale: run python tools/make_stubs.py", file=sys.stderr)
            return 1
        return 0
    path.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
