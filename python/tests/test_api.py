"""Every command as a function: its keywords are the CLI's flags, its dict the CLI's
--json for the same inputs (compared with the real binary where it is built), help()
with units, the stubs in step with the flags, and the Siteswap class."""

from __future__ import annotations

import inspect
import json
import subprocess
import sys
from pathlib import Path

import pytest

import cascade_juggling as cj
from cascade_juggling import _cli, _native

PYTHON = Path(__file__).resolve().parents[1]


def cli_json(binary, *args):
    out = subprocess.run([binary, *args], capture_output=True, text=True)
    assert out.returncode in (0, 1), out.stderr
    return json.loads(out.stdout)


THROWS = [
    (dict(speed=6, angle=50), []),
    (dict(speed=6, angle=50, quadratic_drag=0.01), ["--quadratic-drag", "0.01"]),
    (dict(speed=9, angle=70, ball="stage", drag_coefficient="morrison"), ["--ball", "stage", "--drag-coefficient", "morrison"]),
    (dict(speed=3, angle=-10, from_=(0, 1.2, 0), catch_height=-0.4, azimuth=30), ["--from", "0,1.2,0", "--catch-height", "-0.4", "--azimuth", "30"]),
    (dict(speed=6, angle=70, quadratic_drag=0.01, wind=(2, 0, -1), method="integrator"), ["--quadratic-drag", "0.01", "--wind", "2,0,-1", "--method", "integrator"]),
]


@pytest.mark.parametrize("kw,flags", THROWS)
def test_throw_equals_the_cli_json(kw, flags, cascade_bin):
    speed, angle = kw["speed"], kw["angle"]
    want = cli_json(cascade_bin, "throw", "--speed", str(speed), "--angle", str(angle), *flags, "--json")
    assert cj.throw(**kw) == want


@pytest.mark.parametrize(
    "call,args",
    [
        (lambda: cj.stability(balls=3, beat=0.25, speed=6, angle=50, quadratic_drag=0.01),
         ["stability", "--balls", "3", "--beat", "0.25", "--speed", "6", "--angle", "50", "--quadratic-drag", "0.01", "--json"]),
        (lambda: cj.design(balls=5, period=1.5, dwell=0.2, angle=70, ball="beanbag"),
         ["design", "--balls", "5", "--period", "1.5", "--dwell", "0.2", "--angle", "70", "--ball", "beanbag", "--json"]),
        (lambda: cj.schedule(balls=3, beat=0.3, speed=5, angle=60, cycles=1, step=0.05),
         ["schedule", "--balls", "3", "--beat", "0.3", "--speed", "5", "--angle", "60", "--cycles", "1", "--step", "0.05", "--format", "json"]),
        (lambda: cj.pattern("(4,2x)*", beat=0.2, dwell_ratio=0.3, depth_offset=[0.05, -0.05]),
         ["pattern", "(4,2x)*", "--beat", "0.2", "--dwell-ratio", "0.3", "--depth-offset", "0.05,-0.05", "--json"]),
        (lambda: cj.siteswap("[43]14"), ["siteswap", "[43]14", "--json"]),
        (lambda: cj.siteswap("532"), ["siteswap", "532", "--json"]),
        (lambda: cj.lagrange(coords="x", lagrangian="0.5*x_dot^2 - 0.5*x^2", initial="x=1,x_dot=0", t_end=1, step=0.5),
         ["lagrange", "--coords", "x", "--lagrangian", "0.5*x_dot^2 - 0.5*x^2", "--initial", "x=1,x_dot=0", "--t-end", "1", "--step", "0.5", "--json"]),
        (lambda: cj.montecarlo(pattern="3", beat=0.25, dwell_ratio=0.4, sigma_time=0.01, trials=50, throws=40, seed=9),
         ["montecarlo", "--pattern", "3", "--beat", "0.25", "--dwell-ratio", "0.4", "--sigma-time", "0.01", "--trials", "50", "--throws", "40", "--seed", "9", "--json", "--quiet"]),
        (lambda: cj.montecarlo(pattern="3", beat=0.25, dwell_ratio=0.4, trials=20, throws=20, sweep="sigma-time", values=[0.002, 0.01]),
         ["montecarlo", "--pattern", "3", "--beat", "0.25", "--dwell-ratio", "0.4", "--trials", "20", "--throws", "20", "--sweep", "sigma-time", "--values", "0.002,0.01", "--json", "--quiet"]),
    ],
)
def test_commands_equal_the_cli_json(call, args, cascade_bin):
    assert call() == cli_json(cascade_bin, *args)


def test_every_keyword_is_a_flag_of_its_command():
    # the parameters of each function are the command's flags (minus --json/--quiet and
    # the output format, which a function always sets)
    for fn, command, extra in [
        (cj.schedule, "schedule", {"format"}),
        (cj.stability, "stability", set()),
        (cj.design, "design", set()),
        (cj.pattern, "pattern", set()),
        (cj.lagrange, "lagrange", {"format"}),
        (cj.reproduce, "reproduce", set()),
        (cj.throw, "throw", set()),
    ]:
        flags = {_cli.keyword(a["id"]) for a in _cli.COMMANDS[command]["args"]} - _cli.ALWAYS - extra
        assert set(inspect.signature(fn).parameters) == flags, command
    mc = set(inspect.signature(cj.montecarlo).parameters)
    flags = {_cli.keyword(a["id"]) for a in _cli.COMMANDS["montecarlo"]["args"]} - _cli.ALWAYS
    assert mc == flags | {"client", "shards"}


def test_help_gives_units_and_ranges():
    for fn in [cj.throw, cj.stability, cj.design, cj.pattern, cj.montecarlo, cj.positions]:
        doc = inspect.getdoc(fn)
        assert "Parameters" in doc and "Returns" in doc, fn.__name__
    doc = inspect.getdoc(cj.throw)
    assert "speed : float, required" in doc
    assert "m/s, in [1e-6, 1e5]" in doc
    assert "gravity : float, default 9.80665" in doc
    for fn in [cj.flights, cj.aim, cj.merge, cj.sweep, cj.Siteswap]:
        assert "Returns" in (inspect.getdoc(fn) or "") or fn is cj.Siteswap
    assert inspect.getdoc(cj)


def test_stubs_are_in_step_with_the_flags():
    out = subprocess.run([sys.executable, str(PYTHON / "tools" / "make_stubs.py"), "--check"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    installed = Path(cj.__file__).with_name("py.typed")
    assert installed.exists()


def test_siteswap_class():
    s = cj.Siteswap("531")
    assert (s.valid, s.balls, s.period, s.prime, s.ground_state) == (True, 3, 3, True, True)
    assert s.states[0] == "11100"
    assert sum(o["balls"] for o in s.orbits) == 3
    assert s.to_dict() == cj.siteswap("531")
    bad = cj.Siteswap("532")
    assert not bad.valid and "not a whole number" in bad.reason
    with pytest.raises(cj.SiteswapError, match="532"):
        bad.check()
    with pytest.raises(cj.SiteswapError, match="cannot read the pattern"):
        cj.Siteswap("5p3")  # a pass outside < | >
    # Juggling Lab's notation: passing, mixed, repeats
    assert (cj.Siteswap("<3p|3p><3|3>").balls, cj.Siteswap("<3p|3p><3|3>").jugglers) == (6, 2)
    assert cj.Siteswap("41x(4x,3)").balls == 3
    assert cj.Siteswap("(3^10)(531^2)").period == 16
    with pytest.raises(cj.SiteswapError):
        cj.Siteswap(531)  # type: ignore[arg-type]


@pytest.mark.parametrize("pattern", ["3", "441", "531", "97531", "51", "423", "6316131", "744", "86", "55550", "b97531", "[54]24", "24[54]", "[33]33"])
def test_siteswap_balls_are_the_average_throw(pattern):
    # brute force over the notation: balls = the sum of all throws / the beats (a
    # multiplex [..] is one beat whose throws all count)
    total, beats, i = 0, 0, 0
    while i < len(pattern):
        if pattern[i] == "[":
            j = pattern.index("]", i)
            total += sum(int(d, 36) for d in pattern[i + 1 : j])
            i = j + 1
        else:
            total += int(pattern[i], 36)
            i += 1
        beats += 1
    s = cj.Siteswap(pattern)
    assert s.valid, s.reason
    assert s.balls * beats == total


@pytest.mark.parametrize("pattern,balls", [("(4,4)", 4), ("(4,2x)*", 3), ("(6x,4)*", 5), ("(4,2x)(2x,4)", 3)])
def test_synchronous_balls(pattern, balls):
    # a synchronous pair takes two beats: (a,b) carries (a + b)/2 balls
    assert cj.Siteswap(pattern).balls == balls


def test_montecarlo_shards_merge_into_the_serial_run():
    kw = dict(pattern="531", beat=0.25, dwell_ratio=0.4, sigma_time=0.005, sigma_angle=0.5, trials=90, throws=60, seed=11)
    serial = cj.montecarlo(**kw)
    shards = [cj.montecarlo(**kw, shard=(i, 4)) for i in range(4)]
    assert cj.merge(shards) == serial
    assert cj.merge([json.dumps(s) for s in reversed(shards)]) == serial
    # the survival curve: every trial alive before the first throw, one entry per throw
    assert serial["survival"][0] == 1.0 and len(serial["survival"]) == 60 + 1


def test_reproduce_writes_the_figures(tmp_path):
    r = cj.reproduce(out=tmp_path / "out")
    assert "table1.csv" in r["files"] and "fig11.svg" in r["files"]
    assert (tmp_path / "out" / "errata.md").exists()


def test_flights_file(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("id,speed_m_s,angle_deg\na,6,50\n")
    out = cj.flights_file(input=src, output=tmp_path / "out.csv", gravity=9.8)
    text = Path(out).read_text()
    assert "a,6,50,0.938013603819156" in text  # eq. 6 at g = 9.8


def test_native_version_is_the_workspace_version():
    assert cj.__version__ == _native.__version__ and cj.__version__.count(".") == 2


def test_animate_writes_the_viewer_and_returns_its_scene(tmp_path):
    # the dict is the scene the page carries; flights last v·b - D (D = 2·r·b)
    out = tmp_path / "531.html"
    scene = cj.animate("531", beat=0.27, dwell_ratio=0.3, quadratic_drag=0.02, out=out)
    assert scene["balls"] == 3 and out.stat().st_size > 10_000
    for th in scene["throws"]:
        assert abs(th["flight_time_s"] - (th["value"] * 0.27 - 2 * 0.3 * 0.27)) < 1e-15
    assert '"pattern":"531"' in out.read_text(encoding="utf-8")
    with pytest.raises(cj.SiteswapError, match="not a valid pattern"):
        cj.animate("54", out=tmp_path / "x.html")
    assert not (tmp_path / "x.html").exists()


def test_fit_recognizes_a_synthetic_take(tmp_path):
    # a 531 written as a QTM export with known truth, read back: the siteswap and the
    # 0.25 s beat to a millisecond; a file that is not a take raises with its line
    take = cj.take("531", out=tmp_path / "t.tsv", seconds=6, truth=tmp_path / "truth.json")
    r = cj.fit(input=take, plot=tmp_path / "fit.svg")
    assert r["summary"]["siteswap"] == "531"
    assert abs(r["summary"]["beat_s"] - 0.25) < 1e-3
    assert (tmp_path / "fit.svg").read_text(encoding="utf-8").startswith("<svg")
    bad = tmp_path / "bad.tsv"
    bad.write_text("hello\n", encoding="utf-8")
    with pytest.raises(cj.CascadeError, match=r"bad.tsv:1: not a format"):
        cj.fit(input=bad)


def test_generate_and_transition():
    # the 3-ball patterns of period 3 with throws up to 5 (each as its greatest
    # rotation), worked by hand from the permutation test
    g = cj.generate(balls=3, max_throw=5, period="3")
    assert sorted(g["patterns"]) == ["333", "423", "441", "504", "522", "531"]
    assert g["count"] == 6
    with pytest.raises(cj.ParameterError, match="max-throw"):
        cj.generate(balls=3, max_throw=99, period="3")
    t = cj.transition("3", "51")
    assert (t["into"], t["back"]) == (["4"], ["2"])
    assert cj.Siteswap("3" + t["into"][0] + "51" + t["back"][0]).valid
    # hand by hand between a cascade and a synchronous box: the row is one pattern
    # an invalid pattern says where: the 3x of the second pair
    bad = cj.Siteswap("(4,2x)(4,3x)")
    assert (bad.valid, bad.position) == (False, 10)
    t = cj.transition("3", "(4,2x)*")
    assert cj.Siteswap(t["in_a_row"]).valid
    # Juggling Lab's own generator test: 5 balls, throws to 5, period 3, two at once
    assert cj.generate(balls=5, max_throw=5, period="3", multiplex=2)["count"] == 23


def test_robot_table_is_a_dataframe():
    # 3 balls, hand period 2 beats: 2 throws per cycle, 4 cycles
    t = cj.robot("3", beat=0.25, dwell_ratio=0.3, cycles=4, quadratic_drag=0.0078)
    assert len(t) == 8
    for c in ("release_time_s", "launch_vy_m_s", "catch_x_m", "timing_margin_s",
              "speed_margin_m_s", "direction_margin_deg"):
        assert c in t.columns
    assert t.attrs["units"]["catch_time_s"] == "s"
    # the vanilla timing margin is the hand window, min(D, V) = 2 b min(r, 1 - r)
    assert abs(t["timing_margin_s"] - 0.15).max() < 1e-12
    # each row's catch time is its release plus its flight
    assert abs(t["release_time_s"] + t["flight_time_s"] - t["catch_time_s"]).max() < 1e-12
    assert sorted(t["ball"].unique()) == [0, 1, 2]
    with pytest.raises(cj.ParameterError, match="reach"):
        cj.robot("3", beat=0.25, reach=-1)


def test_export_and_import_round_trip(tmp_path):
    jml = cj.export("531", beat=0.25, format="jml")
    assert jml.startswith('<?xml version="1.0"?>\n<!DOCTYPE jml SYSTEM "file://jml.dtd">')
    out = tmp_path / "p.jif"
    assert cj.export("<3p|3p>", beat=0.3, format="jif", output=out) == str(out)
    jif = json.loads(out.read_text())
    assert [l["type"] for l in jif["limbs"]] == ["right hand", "left hand"] * 2
    back = cj.import_pattern(out)
    assert back["format"] == "jif" and back["jugglers"] == 2 and back["balls"] == 6
    # the passing period: 2 beats of 0.3 s, and 4 throws in it
    assert abs(back["period_s"] - 0.6) < 1e-12 and len(back["throws"]) == 4
    p = tmp_path / "p.jml"
    p.write_text(jml)
    assert len(cj.import_pattern(p)["throws"]) == 6
    p.write_text(jml.replace('<catch path="2"/>', "", 1))
    with pytest.raises(cj.CascadeError, match="uccessive"):
        cj.import_pattern(p)
    with pytest.raises(cj.CascadeError, match="0.001 s"):
        cj.export("3", beat=0.25, dwell=0, format="jml")
