"""Python values to the expression language of problem files (clf/expression.h).

to_expression(value) accepts
  * str: used as written (a decimal such as 0.1 means the real number 1/10);
  * int, fractions.Fraction: exact ("3", "(1/3)");
  * float: the exact value of the double, as a decimal with every digit (0.1 becomes
    0.1000000000000000055511151231257827021181583404541015625);
  * sympy expressions (when sympy is installed): symbols, integers, rationals (kept exact as
    p/q), floats (exact as above), pi, E, +, *, integer powers, square roots (x**(1/2),
    x**(-1/2)), sin cos tan exp log sqrt Abs atan tanh Min Max.
Anything else raises bounds_check.UsageError naming the part that cannot be written.
"""

from decimal import Decimal
from fractions import Fraction
import math

from .errors import UsageError

_FUNCTIONS = {
    "sin": "sin", "cos": "cos", "tan": "tan", "exp": "exp", "log": "log", "sqrt": "sqrt",
    "Abs": "abs", "atan": "atan", "tanh": "tanh",
}


def _exact_float(x):
    if not math.isfinite(x):
        raise UsageError(f"cannot write the non-finite number {x!r} as an expression")
    text = format(Decimal(x), "f")
    return text if not text.startswith("-") else "(" + text + ")"


def _rational(p, q):
    if q == 1:
        return str(p) if p >= 0 else f"({p})"
    return f"({p}/{q})"


def to_expression(value):
    """The expression-language text of `value` (see the module comment)."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        raise UsageError(f"cannot write the boolean {value!r} as an expression")
    if isinstance(value, int):
        return _rational(value, 1)
    if isinstance(value, Fraction):
        return _rational(value.numerator, value.denominator)
    if isinstance(value, float):
        return _exact_float(value)
    try:
        import numpy as np
        if isinstance(value, np.integer):
            return _rational(int(value), 1)
        if isinstance(value, np.floating):
            return _exact_float(float(value))
    except ImportError:
        pass
    try:
        import sympy
    except ImportError:
        sympy = None
    if sympy is not None and isinstance(value, sympy.Basic):
        return _sympy(sympy, value)
    raise UsageError(f"cannot write {value!r} (type {type(value).__name__}) as an expression")


def _sympy(sp, e):
    if e.is_Symbol:
        return e.name
    if e.is_Integer:
        return _rational(int(e), 1)
    if e.is_Rational:
        return _rational(int(e.p), int(e.q))
    if e.is_Float:
        r = sp.Rational(e)  # the exact binary value of the float
        p, q = int(r.p), int(r.q)
        k = q.bit_length() - 1
        if q != 1 << k:
            raise UsageError(f"cannot write the float {e} exactly")
        digits = str(abs(p) * 5 ** k)
        if k > 0:
            digits = digits.rjust(k + 1, "0")
            digits = digits[:-k] + "." + digits[-k:]
        return digits if p >= 0 else "(-" + digits + ")"
    if e is sp.pi:
        return "pi"
    if e is sp.E:
        return "exp(1)"
    if e.is_Add:
        return "(" + " + ".join(_sympy(sp, a) for a in e.args) + ")"
    if e.is_Mul:
        return "(" + "*".join(_sympy(sp, a) for a in e.args) + ")"
    if e.is_Pow:
        base, ex = e.args
        if ex.is_Integer:
            return f"({_sympy(sp, base)})^({int(ex)})"
        if ex == sp.Rational(1, 2):
            return f"sqrt({_sympy(sp, base)})"
        if ex == sp.Rational(-1, 2):
            return f"(1/sqrt({_sympy(sp, base)}))"
        if ex.is_Rational and ex.q == 2:
            return f"(sqrt({_sympy(sp, base)})^({int(ex.p)}))"
        if base is sp.E:
            return f"exp({_sympy(sp, ex)})"
        raise UsageError(f"cannot write the power {e} (only integer and half-integer exponents)")
    if isinstance(e, (sp.Min, sp.Max)):
        name = "min" if isinstance(e, sp.Min) else "max"
        return f"{name}(" + ", ".join(_sympy(sp, a) for a in e.args) + ")"
    if e.is_Function and type(e).__name__ in _FUNCTIONS and len(e.args) == 1:
        return f"{_FUNCTIONS[type(e).__name__]}({_sympy(sp, e.args[0])})"
    raise UsageError(f"cannot write the sympy expression {e} (of type {type(e).__name__}) in the "
                     "expression language (see clf/expression.h)")


def quadratic_form(P, names):
    """The text of x^T P x for a symmetric matrix P (floats exact, Fractions exact) over `names`."""
    n = len(names)
    rows = [list(row) for row in P]
    if len(rows) != n or any(len(r) != n for r in rows):
        raise UsageError(f"quadratic_form: expected a {n}x{n} matrix for {n} names")
    def exact(v):
        if isinstance(v, (int, Fraction)):
            return Fraction(v)
        try:
            return Fraction(float(v)) if float(v) == v else v
        except (TypeError, ValueError):
            return v

    rows = [[exact(v) for v in row] for row in rows]
    terms = []
    for i in range(n):
        for j in range(i, n):
            c = rows[i][j] if i == j else rows[i][j] + rows[j][i]
            if c == 0:
                continue
            mono = f"{names[i]}^2" if i == j else f"{names[i]}*{names[j]}"
            terms.append(f"{to_expression(c)}*{mono}")
    return " + ".join(terms) if terms else "0"
