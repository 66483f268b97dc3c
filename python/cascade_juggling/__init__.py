"""cascade_juggling: the physics of juggling and rhythmic throwing.

The ``cascade`` Rust library for Python, a thin shell over it exactly like the
``cascade`` command line (and through the same code):

- arrays: :func:`flights` (many throws, numpy in and out, all cores), :func:`aim`
  (launches that reach given points), :func:`positions` (every ball of a pattern over
  time, shaped (samples, balls, 3));
- one call per CLI command, keywords named like its flags (``--dwell-ratio`` is
  ``dwell_ratio=``, ``--from`` is ``from_=``), returning the dict its ``--json`` prints:
  :func:`throw`, :func:`schedule`, :func:`stability`, :func:`design`, :func:`pattern`, :func:`animate`, :func:`fit`, :func:`take`,
  :func:`siteswap` (and the :class:`Siteswap` class), :func:`generate`,
  :func:`transition`, :func:`lagrange`, :func:`robot` (a DataFrame),
  :func:`export` and :func:`import_pattern` (Juggling Lab and Passist files),
  :func:`montecarlo` (``shard=(i, n)``, ``client=`` for dask) and :func:`merge`,
  :func:`reproduce`, :func:`flights_file`;
- :func:`sweep`: any call over the values of one keyword, serially or on a dask client.

SI units throughout (m, s, kg), angles in degrees. Every error is a
:class:`CascadeError`; a bad value is a :class:`ParameterError` (also a ValueError)
that names the keyword, its value and the valid range.

Example::

    import cascade_juggling as cj
    cj.throw(speed=6, angle=50, quadratic_drag=0.01)["flight_time_s"]   # 0.889... s
    cj.flights([5, 6, 7], 50, quadratic_drag=0.01)["range_m"]            # 3 ranges, m
"""

from ._api import (
    AIM_COLUMNS,
    FLIGHT_COLUMNS,
    STANDARD_GRAVITY_M_S2,
    Positions,
    Siteswap,
    aim,
    animate,
    fit,
    take,
    design,
    export,
    flights,
    flights_file,
    generate,
    import_pattern,
    lagrange,
    merge,
    montecarlo,
    pattern,
    positions,
    reproduce,
    robot,
    schedule,
    siteswap,
    stability,
    throw,
    transition,
)
from ._dask import sweep
from ._errors import (
    CascadeError,
    CascadeIOError,
    InternalError,
    MergeError,
    ParameterError,
    SiteswapError,
    UnreachableError,
)
from ._native import __version__

__all__ = [
    "AIM_COLUMNS",
    "FLIGHT_COLUMNS",
    "STANDARD_GRAVITY_M_S2",
    "CascadeError",
    "CascadeIOError",
    "InternalError",
    "MergeError",
    "ParameterError",
    "Positions",
    "Siteswap",
    "SiteswapError",
    "UnreachableError",
    "__version__",
    "aim",
    "animate",
    "fit",
    "take",
    "design",
    "export",
    "flights",
    "flights_file",
    "generate",
    "import_pattern",
    "lagrange",
    "merge",
    "montecarlo",
    "pattern",
    "positions",
    "reproduce",
    "robot",
    "schedule",
    "siteswap",
    "stability",
    "sweep",
    "throw",
    "transition",
]
