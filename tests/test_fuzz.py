"""Property-based tests of the input: generated case tables (wrong types, out-of-range
values, missing and unknown fields and sections) and malformed TOML. Each must validate
or fail with a one-line CaseError naming a field, and the CLI must exit 0 or 2 with one
line on stderr and no traceback."""

import dataclasses
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sphflume import case as C
from sphflume import cli

BASE = {"flume": {"slope": 4e-4, "length": 1.0}, "fluid": {"nu": 1e-4},
        "numerics": {"dx": 0.0125}, "run": {"t_end": 1.0}, "output": {"average_window": 0.5}}
FIELDS = [(sec, f.name) for sec, cls in C.SECTIONS.items() for f in dataclasses.fields(cls)]

values = st.one_of(
    st.none(), st.booleans(), st.integers(-10 ** 12, 10 ** 12),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.sampled_from(["auto", "plug", "buffer", "developed", "skillen", "1e-3", ""]),
    st.lists(st.floats(-2, 2), max_size=3),
    st.lists(st.lists(st.floats(-1, 5, allow_nan=False), min_size=2, max_size=2), max_size=4),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)


@st.composite
def cases(draw):
    data = {k: dict(v) for k, v in BASE.items()}
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["set", "set", "set", "drop", "unknown", "section"]))
        if op == "set":
            sec, name = draw(st.sampled_from(FIELDS))
            if isinstance(data.setdefault(sec, {}), dict):
                data[sec][name] = draw(values)
        elif op == "drop":
            sec = draw(st.sampled_from(sorted(data)))
            if isinstance(data[sec], dict) and data[sec]:
                data[sec].pop(draw(st.sampled_from(sorted(data[sec]))))
        elif op == "unknown":
            sec = draw(st.sampled_from(sorted(C.SECTIONS)))
            if isinstance(data.setdefault(sec, {}), dict):
                data[sec][draw(st.text(min_size=1, max_size=8))] = draw(values)
        else:
            data[draw(st.text(min_size=1, max_size=8))] = draw(st.one_of(values, st.just({})))
    return data


def _one_line_naming_a_field(e):
    msg = str(e)
    assert "\n" not in msg
    assert e.key and e.key in msg


found = {"valid": 0, "errors": {}}


@settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases())
def test_generated_cases_validate_or_name_the_field(data):
    try:
        c = C.from_dict(data)
    except C.CaseError as e:
        _one_line_naming_a_field(e)
        found["errors"][e.key] = found["errors"].get(e.key, 0) + 1
        return
    found["valid"] += 1
    # a valid case is sane: the derived values are finite and positive where they must be
    assert math.isfinite(c.flume.length) and c.flume.length > 0
    assert 0 < c.numerics.dx <= c.flow.depth / 8 + 1e-12
    assert c.output.interval <= c.run.t_end


toml_text = st.one_of(
    st.text(max_size=80),
    st.builds(lambda a, b: f"[{a}]\n{b} = ", st.text(max_size=6), st.text(max_size=6)),
    st.sampled_from(["[flow\ndepth = 0.1", "[flow]\ndepth = ", "[flow]\ndepth = 'x'",
                     "[[flow]]\ndepth = 1", "flow = 3", "\x00\x01", "[numerics]\ndx = 1e400"]),
)


@settings(max_examples=150, deadline=None)
@given(toml_text)
def test_malformed_files_exit_2_in_one_line(tmp_path_factory, text):
    p = tmp_path_factory.mktemp("t") / "case.toml"
    p.write_text(text, errors="surrogateescape")
    _check_cli(["check", str(p)])


cli_args = st.lists(st.one_of(
    st.sampled_from(["--set", "--out", "--quiet", "--force", "--bogus", "-x", "=", "a=b",
                     "flow.depth=0.2", "flow.depth", "numerics.dt=auto", "numerics.dt=-1",
                     "numerics.dx=0.5", "flow.depth=abc", "run.t_end=0", "nosuch.key=1",
                     "cases/laminar-d010.toml", "cases/none.toml"]),
    st.text(max_size=10)), max_size=6)


@settings(max_examples=150, deadline=None)
@given(cli_args)
def test_cli_arguments_exit_0_or_2_in_one_line(args):
    _check_cli(["check", *args])


def _check_cli(argv, capsys=None):
    import contextlib
    import io
    err = io.StringIO()
    out = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            code = cli.main(argv)
        except SystemExit as e:
            code = e.code
    msg = err.getvalue()
    assert code in (0, 2), (argv, code, msg)
    assert "Traceback" not in msg
    if code == 2:
        lines = [ln for ln in msg.splitlines() if not ln.startswith("sphflume: warning")]
        assert len(lines) == 1, (argv, msg)
