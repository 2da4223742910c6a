"""Bad input raises the documented exceptions (bounds_check.errors) with the CLI's messages."""

import os

import numpy as np
import pytest

import bounds_check as bc
from conftest import run_cli

GOOD = dict(state=["x1", "x2"], input=["u"], input_box=[(-1, 1)], dynamics=["x2", "-x1 + u"],
            clf="x1^2 + x1*x2 + x2^2")


def test_hierarchy():
    assert issubclass(bc.InputError, bc.Error) and issubclass(bc.InputError, ValueError)
    assert issubclass(bc.UsageError, bc.Error) and issubclass(bc.UsageError, ValueError)
    assert issubclass(bc.InternalError, bc.Error) and issubclass(bc.InternalError, RuntimeError)


def test_bad_problem_file_raises_input_error_with_the_cli_message(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("state: [x1]\ninput: [u]\ninput_box: [[-1, 1]]\ndynamics: [x1 +* u]\n"
                    "clf: {expression: x1^2}\n")
    code, _, err = run_cli("--problem", str(path), "--quiet")
    assert code == 65
    with pytest.raises(bc.InputError) as info:
        bc.Problem.from_file(str(path))
    e = info.value
    assert err.strip() == "bounds-check: " + str(e)
    assert e.file == str(path) and e.line == 4 and e.column > 0
    assert str(e).startswith(f"{path}:4:{e.column}: ")
    assert e.message and e.message in str(e)


def test_bad_yaml_text_names_the_given_path():
    with pytest.raises(bc.InputError) as info:
        bc.Problem.from_yaml("state: [x1\n", "mine.yaml")
    assert info.value.file == "mine.yaml" and info.value.line >= 1


def test_bad_expression_in_python_values_names_the_argument_and_column():
    args = dict(GOOD, dynamics=["x2", "-x1 + v"])
    with pytest.raises(bc.InputError) as info:
        bc.Problem(**args)
    e = info.value
    assert e.field == "dynamics[1]"
    assert e.column == 7  # the 'v' in "-x1 + v"
    assert str(e).startswith("dynamics[1]:7: ") and "'v'" in str(e)


def test_wrong_number_of_dynamics_is_an_input_error():
    with pytest.raises(bc.InputError):
        bc.Problem(**dict(GOOD, dynamics=["x2"]))


def test_clf_that_is_not_positive_definite_is_rejected():
    with pytest.raises(bc.InputError) as info:
        bc.Problem(**dict(GOOD, clf="x1^2"))
    assert "positive" in str(info.value)


def test_unknown_builtin_and_missing_file():
    with pytest.raises(bc.UsageError):
        bc.Problem.builtin("nope")
    code, _, err = run_cli("--problem", "/nonexistent/p.yaml", "--quiet")
    with pytest.raises(bc.InputError) as info:
        bc.load("/nonexistent/p.yaml")
    assert err.strip() == "bounds-check: " + str(info.value) and code == 65


def test_usage_errors_carry_the_cli_message():
    code, _, err = run_cli("--problem", "e1", "--S", "-1", "--quiet")
    assert code == 64
    with pytest.raises(bc.UsageError) as info:
        bc.certify("e1", S=-1)
    assert str(info.value) in err
    with pytest.raises(bc.UsageError):
        bc.certify("e1", method="nope")
    with pytest.raises(bc.UsageError):
        bc.certify("e1", S="abc")
    with pytest.raises(bc.UsageError):
        bc.certify("e1", S="0.3", s="0.5")


def test_eval_dimension_and_arguments():
    with pytest.raises(bc.UsageError, match="dimension 5"):
        bc.eval("endi", x=np.zeros(3))
    with pytest.raises(bc.UsageError, match="exactly one"):
        bc.eval("endi")
    with pytest.raises(bc.UsageError, match="lower end above upper end"):
        bc.eval("e1", box=[(1, 0)])
    with pytest.raises(bc.UsageError, match="not finite"):
        bc.eval("e1", x=[float("nan")])


def test_verify_and_simulate_options():
    with pytest.raises(bc.UsageError, match="samples"):
        bc.verify("e1", samples=2)
    with pytest.raises(bc.UsageError, match="constants"):
        bc.verify("e3", constants="nope")
    with pytest.raises(bc.UsageError, match="delta"):
        bc.simulate("e1", delta=0)
    with pytest.raises(bc.UsageError, match="noise"):
        bc.simulate("e1", noise="nope")


def test_sympy_expression_outside_the_language_is_a_usage_error():
    sympy = pytest.importorskip("sympy")
    x1, x2, u = sympy.symbols("x1 x2 u")
    with pytest.raises(bc.UsageError, match="power"):
        bc.Problem(**dict(GOOD, clf=x1 ** sympy.Rational(1, 3) + x2 ** 2))
