"""Errors: one base class, a ValueError for a bad parameter naming it, its value and
range, typed exceptions per kind, and no panic across the boundary."""

from __future__ import annotations

import json

import pytest

import cascade_juggling as cj


def test_a_bad_parameter_is_a_value_error_naming_it():
    with pytest.raises(cj.ParameterError) as e:
        cj.throw(speed=-1, angle=50)
    assert isinstance(e.value, ValueError) and isinstance(e.value, cj.CascadeError)
    assert str(e.value) == "speed must be in [0.000001, 100000] m/s, got -1"
    assert (e.value.parameter, e.value.value, e.value.allowed) == ("speed", "-1", "in [0.000001, 100000] m/s")


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: cj.throw(speed=6, angle=50, gravity=0), r"gravity must be in \[0.000001, 10000\] m/s², got 0"),
        (lambda: cj.stability(balls=0, beat=0.25, speed=6, angle=50), r"^balls must be"),
        (lambda: cj.design(balls=3, beat=0.3, dwell=5, angle=45), r"^dwell must be"),
        (lambda: cj.pattern("3", beat=0.25, dwell_ratio=1.5), r"^dwell_ratio must be in \[0, "),
        (lambda: cj.montecarlo(pattern="3", beat=0.25, trials=0), r"^trials must be"),
        (lambda: cj.montecarlo(pattern="3", beat=0.25, nu=3), r"nu is the degrees of freedom"),
        (lambda: cj.throw(speed=6, angle=50, linear_drag=1, quadratic_drag=1), r"'linear_drag' cannot be used with 'quadratic_drag'"),
        (lambda: cj.throw(speed=6, angle=50, method="euler"), r"invalid value 'euler' for 'method'"),
        (lambda: cj.schedule(balls=3, speed=6, angle=50), r"required arguments were not provided:\n  period"),
        (lambda: cj.stability(balls=2.5, beat=0.25, speed=6, angle=50), r"balls must be a whole number, got 2.5"),
        (lambda: cj.throw(speed="fast", angle=50), r"speed must be a number, got 'fast'"),
        (lambda: cj.throw(speed=6, angle=50, from_=(1, 2)), r"from_ must be three numbers"),
        (lambda: cj.montecarlo(pattern="3", beat=0.25, shard=(3, 2)), r"shard must be I/N with 0 <= I < N"),
        (lambda: cj.montecarlo(pattern="3", beat=0.25, shard="x"), r"shard must be a pair"),
    ],
)
def test_bad_parameters(call, match):
    with pytest.raises(cj.ParameterError, match=match):
        call()


def test_a_missing_or_unknown_keyword_is_a_type_error():
    with pytest.raises(TypeError, match="speed"):
        cj.stability(balls=3, beat=0.25, angle=50)
    with pytest.raises(TypeError, match="bogus"):
        cj.design(balls=3, beat=0.3, angle=45, bogus=1)


def test_kinds_of_errors():
    with pytest.raises(cj.UnreachableError, match="catch_height"):
        cj.throw(speed=3, angle=30, catch_height=1)
    with pytest.raises(cj.SiteswapError, match="not a valid pattern"):
        cj.pattern("532", beat=0.25, dwell_ratio=0.4)
    with pytest.raises(cj.SiteswapError, match="cannot read the pattern"):
        cj.pattern("5p3", beat=0.25, dwell_ratio=0.4)  # a pass outside < | >
    kw = dict(pattern="3", beat=0.25, dwell_ratio=0.4, sigma_time=0.01, trials=20, throws=20)
    a = cj.montecarlo(**kw, seed=1, shard=(0, 2))
    b = cj.montecarlo(**kw, seed=2, shard=(1, 2))
    with pytest.raises(cj.MergeError):
        cj.merge([a, b])
    with pytest.raises(cj.MergeError):
        cj.merge([a])  # half of the run only
    with pytest.raises(cj.CascadeIOError):
        cj.merge(["/nonexistent/shard.json"])
    with pytest.raises(cj.CascadeError):
        cj.merge([json.dumps({"format": "nonsense"})])


def test_an_output_that_cannot_be_written(tmp_path):
    f = tmp_path / "a-file"
    f.write_text("x")
    with pytest.raises(cj.CascadeIOError):
        cj.reproduce(out=f / "below-a-file")


def test_no_panic_reaches_the_interpreter():
    # extreme values everywhere: each raises a CascadeError or returns, never aborts
    import numpy as np

    for speed in [1e-6, 1e5, np.nextafter(1e5, 2e5)]:
        for angle in [-89.999999, 1e-300, 90]:
            for b in [0.0, 1e-300, 1e4]:
                try:
                    cj.throw(speed=speed, angle=angle, quadratic_drag=b, catch_height=-1e3)
                except cj.CascadeError:
                    pass
    cj.flights(np.geomspace(1e-6, 1e5, 200), np.linspace(-89.9, 90, 200), quadratic_drag=50, catch_height=-10, on_error="nan")
