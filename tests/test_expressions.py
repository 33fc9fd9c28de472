import math

import numpy as np
import pytest

from hybridsim.errors import ExpressionError
from hybridsim.tape.expressions import Context, parse


def test_arithmetic_and_functions():
    e = parse("-(k/m)*x + 2**3 - sin(pi/2) + max(x, 1) + limit(x, -1, 0.5)", known={"k", "m", "x", "pi"})
    env = {"k": 4.0, "m": 2.0, "x": 0.75, "pi": math.pi}
    assert e(env) == pytest.approx(-1.5 + 8 - 1 + 1 + 0.5)
    # vectorised
    v = e({**env, "x": np.array([0.75, -3.0])})
    assert v[1] == pytest.approx(6.0 + 8 - 1 + 1 - 1)


def test_unknown_name_names_file_line_and_close_match():
    with pytest.raises(ExpressionError) as ei:
        parse("-omgea*x", known={"omega", "x"}, file="p.yaml", place="line 7")
    msg = str(ei.value)
    assert "p.yaml, line 7" in msg and "omgea" in msg and "did you mean 'omega'" in msg


@pytest.mark.parametrize("text", ["__import__('os')", "x.real", "(lambda: 1)()", "[1, 2]", "x if x else 1",
                                  "open('f')", "'abc'"])
def test_nothing_but_the_whitelist(text):
    with pytest.raises(ExpressionError):
        parse(text, known={"x"})


def test_deadband_relay_switch_comparison_table():
    tables = {"f": ([0.0, 1.0, 2.0], [0.0, 10.0, 0.0])}
    assert parse("deadband(x, 0.2)", known={"x"})({"x": 0.5}) == pytest.approx(0.3)
    assert parse("deadband(x, 0.2)", known={"x"})({"x": -0.1}) == 0.0
    r = parse("relay(x, 0.1, 0.05, 2)", known={"x"})
    assert [float(r({"x": v})) for v in (0.2, 0.05, -0.2)] == [2.0, 0.0, -2.0]
    assert parse("switch(x, 1, 2)", known={"x"})({"x": -1}) == 2.0
    assert parse("x > 0.5", known={"x"})({"x": 0.6}) == 1.0
    assert parse("table(f, x)", known={"x"}, tables=tables)({"x": 1.5}) == pytest.approx(5.0)
    with pytest.raises(ExpressionError, match="unknown function table 'g'"):
        parse("table(g, x)", known={"x"}, tables=tables)


def test_relay_hysteresis_memory_in_a_context():
    # three-level relay, d = 0.1, h = 0.05: once on, it stays on down to d - h = 0.05
    r = parse("relay(x, 0.1, 0.05)", known={"x"})
    ctx = Context(phase="decide")
    out = [float(r({"x": v}, ctx)) for v in (0.2, 0.07, 0.04, 0.07)]
    assert out == [1.0, 1.0, 0.0, 0.0]
