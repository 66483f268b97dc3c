"""Monte Carlo runs and parameter sweeps on a ``dask.distributed`` client.

A run is split into shards (slices of its trials; every trial has its own random
stream, so a slice does not depend on where it runs), the shards are mapped over the
workers and merged: the result equals the serial run's for the same seed, to the last
bit. A sweep maps one call per value. dask is needed only here, and only when a client
is given.
"""

from __future__ import annotations

from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence

from ._errors import ParameterError

#: Shards per worker when montecarlo(client=...) is not told how many.
SHARDS_PER_WORKER = 4


def _shard(i: int, n: int, args: Sequence[Any], kwargs: Dict[str, Any]) -> Dict[str, Any]:
    from ._api import montecarlo

    return montecarlo(*args, shard=(i, n), **kwargs)


def _workers(client: Any) -> int:
    try:
        return max(1, len(client.scheduler_info()["workers"]))
    except Exception as e:  # a client of another kind
        raise ParameterError(f"client must be a dask.distributed.Client, got {type(client).__name__} ({e})", "client") from None


def montecarlo_on(client: Any, shards: Optional[int], args: Sequence[Any], kwargs: Dict[str, Any]) -> Dict[str, Any]:
    """``montecarlo(*args, **kwargs)`` as shards on the client's workers, merged."""
    from ._api import _MC_SIG, merge

    if kwargs.get("sweep") is not None:
        raise ParameterError(
            "client= runs one Monte Carlo run in shards; for a sweep over a noise level, map the runs: "
            "cascade_juggling.sweep(montecarlo, 'sigma_time', values, client=client, ...)",
            "sweep",
        )
    bound = _MC_SIG.bind(*args, **kwargs)
    bound.apply_defaults()
    trials = int(bound.arguments["trials"])
    if shards is None:
        shards = SHARDS_PER_WORKER * _workers(client)
    if isinstance(shards, bool) or not isinstance(shards, int) or shards < 1:
        raise ParameterError(f"shards must be a whole number >= 1, got {shards!r}", "shards")
    n = max(1, min(shards, trials))
    futures = client.map(_shard, range(n), [n] * n, [tuple(args)] * n, [dict(kwargs)] * n, pure=False)
    return merge(client.gather(futures))


def _apply(function: Callable[..., Any], parameter: str, value: Any, kwargs: Dict[str, Any]) -> Any:
    return function(**{parameter: value}, **kwargs)


def sweep(
    function: Callable[..., Any],
    parameter: str,
    values: Iterable[Any],
    *,
    client: Any = None,
    **kwargs: Any,
) -> List[Any]:
    """Call ``function(**{parameter: v}, **kwargs)`` for every value, in order.

    Any function of the package is swept this way (``throw``, ``design``,
    ``stability``, ``montecarlo``, ...). With ``client`` (a ``dask.distributed.Client``)
    the calls are mapped over its workers; the results are the serial ones, in the
    order of ``values``.

    Parameters
    ----------
    function : callable
        A function of cascade_juggling (or any picklable function taking keywords).
    parameter : str
        The keyword to sweep, e.g. ``"angle"`` or ``"sigma_time"``.
    values : iterable
        Its values (in the keyword's unit).
    client : dask.distributed.Client, optional
        Where to run the calls; serially in this process without it.
    **kwargs
        The other keyword arguments, the same for every call.

    Returns
    -------
    list
        One result a value.
    """
    values = list(values)
    if not isinstance(parameter, str):
        raise ParameterError(f"parameter must be a keyword name, got {parameter!r}", "parameter")
    if parameter in kwargs:
        raise ParameterError(f"{parameter} is swept; it cannot also be given as a keyword", parameter)
    if client is None:
        return [_apply(function, parameter, v, kwargs) for v in values]
    _workers(client)
    k = len(values)
    futures = client.map(_apply, [function] * k, [parameter] * k, values, [kwargs] * k, pure=False)
    return list(client.gather(futures))
