"""Problems from Python values and sympy expressions: the same problem as the YAML text,
rationals kept exact."""

from fractions import Fraction

import numpy as np
import pytest

import bounds_check as bc
from bounds_check.expressions import quadratic_form, to_expression
from conftest import strip_run_facts


def test_numbers_are_written_exactly():
    assert to_expression(3) == "3"
    assert to_expression(-2) == "(-2)"
    assert to_expression(Fraction(1, 3)) == "(1/3)"
    assert to_expression(0.5) == "0.5"
    # The double nearest 0.1, every digit: its enclosure is that double alone.
    assert to_expression(0.1) == "0.1000000000000000055511151231257827021181583404541015625"
    assert to_expression(np.float64(0.25)) == "0.25"


def test_values_problem_equals_the_problem_file(examples_dir):
    # examples/pendulum.yaml written as Python values.
    p = bc.Problem(name="pendulum", state=["x1", "x2"], input=["u"], input_box=[(-1, 1)],
                   parameters={"a": "0.5"}, dynamics=["x2", "-a*sin(x1) + u"],
                   clf="x1^2 + x1*x2 + x2^2", defaults={"S": "1.0", "s": "0.4", "delta": "0.1"})
    f = bc.Problem.from_file(f"{examples_dir}/pendulum.yaml")
    assert (p.n, p.m, p.input_box, p.defaults) == (f.n, f.m, f.input_box, f.defaults)
    a = bc.certify(p, budget_seconds=60.0)
    b = bc.certify(f, budget_seconds=60.0)
    da, db = strip_run_facts(a.document), strip_run_facts(b.document)
    da.pop("problem"), db.pop("problem")  # the description names the source
    assert da == db


def test_sympy_problem_equals_the_string_problem():
    sympy = pytest.importorskip("sympy")
    x1, x2, u = sympy.symbols("x1 x2 u")
    third = sympy.Rational(1, 3)
    s = bc.Problem(state=[x1, x2], input=[u], input_box=[(-1, 1)],
                   dynamics=[x2, -sympy.sin(x1) + u - third * x2],
                   clf=x1 ** 2 + x1 * x2 + 2 * x2 ** 2, defaults={"S": 1, "s": sympy.Rational(2, 5)})
    t = bc.Problem(state=["x1", "x2"], input=["u"], input_box=[("-1", "1")],
                   dynamics=["x2", "-sin(x1) + u - x2/3"], clf="x1^2 + x1*x2 + 2*x2^2",
                   defaults={"S": "1", "s": "0.4"})
    # sympy orders the terms its own way (u - x2/3 - sin(x1)), so the interval evaluations may
    # differ in the last bits: the same problem, the same verdict, overlapping tight enclosures.
    for x in ([0.3, -0.2], [-0.9, 0.4], [0.01, 0.7]):
        assert s.L(x) == t.L(x)
        np.testing.assert_allclose(s.f(x, [0.5]), t.f(x, [0.5]), rtol=1e-15, atol=1e-15)
    a = bc.certify(s, budget_seconds=60.0)
    b = bc.certify(t, budget_seconds=60.0)
    assert a.verdict == b.verdict
    assert a.quantities.keys() == b.quantities.keys()
    for key, qa in a.quantities.items():
        if key == "A2":  # a lower bound from inputs chosen per box, not an enclosure
            assert qa.lo > 0 and b.quantities[key].lo > 0
            continue
        qb = b.quantities[key]
        assert (qa.ok, qa.informational) == (qb.ok, qb.informational), key
        if not qa.ok:  # e.g. Sstar, not enclosed for the cross term x1 x2 (informational)
            assert qa.informational, key
            continue
        assert max(qa.lo, qb.lo) <= min(qa.hi, qb.hi), key
        # Both are searches to the relative tolerance 1e-3 (certify's tol): within it of each other.
        assert abs(qa.lo - qb.lo) <= 2e-3 * abs(qa.lo) + 1e-12 and abs(qa.hi - qb.hi) <= 2e-3 * abs(qa.hi) + 1e-12, key


def test_sympy_rationals_stay_exact():
    sympy = pytest.importorskip("sympy")
    x, u = sympy.symbols("x u")
    exact = bc.Problem(state=[x], input=[u], input_box=[(-1, 1)], dynamics=[u],
                       clf=sympy.Rational(1, 10) * x ** 2)
    decimal = bc.Problem(state=["x"], input=["u"], input_box=[(-1, 1)], dynamics=["u"], clf="0.1*x^2")
    rounded = bc.Problem(state=["x"], input=["u"], input_box=[(-1, 1)], dynamics=["u"], clf=0.1 * x ** 2)
    box = [("1", "1")]
    L_exact = bc.eval(exact, box=box).L
    L_decimal = bc.eval(decimal, box=box).L
    # 1/10 * 1 is enclosed, not rounded: lo < 1/10 < hi with the enclosure of the real number.
    assert L_exact[0] < L_exact[1] and Fraction(L_exact[0]) < Fraction(1, 10) < Fraction(L_exact[1])
    assert L_exact == L_decimal
    # A sympy Float is the binary number it holds, so its L at 1 is that double, exactly.
    L_rounded = bc.eval(rounded, box=box).L
    assert L_rounded == (0.1, 0.1)


def test_sympy_functions_and_powers():
    sympy = pytest.importorskip("sympy")
    x, y = sympy.symbols("x y")
    text = to_expression(sympy.Abs(x) + sympy.sqrt(x ** 2 + 1) + sympy.exp(-y) + sympy.Max(x, y) + sympy.pi * x)
    for token in ("abs(x)", "sqrt(", "exp(", "max(", "pi"):
        assert token in text


def test_quadratic_form_is_exact():
    P = [[2.5, 0.1], [0.1, 1.0]]
    text = quadratic_form(P, ["a", "b"])
    # Entries as exact rationals; the off-diagonal pair summed exactly (2 * the double 0.1).
    assert "(5/2)*a^2" in text and "1*b^2" in text
    assert to_expression(Fraction(0.1) * 2) in text
    p = bc.Problem(state=["a", "b"], input=["u"], input_box=[(-1, 1)], dynamics=["b", "u"], clf=text)
    x = np.array([0.3, -0.7])
    assert p.L(x) == pytest.approx(x @ np.array(P) @ x, rel=1e-15)
