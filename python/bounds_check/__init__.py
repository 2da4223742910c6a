"""bounds_check: certified sample-and-hold stabilization bounds from Python (docs/python.md).

A thin layer over the C++ libraries of bounds-check: every computation is the C++ one, and every
result's to_json() is the document `bounds-check ... --json` writes (the same reports/ writers).

    import bounds_check as bc
    p = bc.Problem(state=["x1", "x2"], input=["u"], input_box=[(-1, 1)],
                   dynamics=["x2", "-x1 + u"], clf="x1^2 + x1*x2 + 2*x2^2",
                   defaults={"S": 1, "s": "0.4"})
    r = bc.certify(p, method="obc")
    r.verdict, r.quantities["wbar"], r.to_json()
"""

import json as _json
import os as _os

from . import _core
from .errors import Error, InputError, InternalError, UsageError
from .expressions import quadratic_form, to_expression

__all__ = [
    "Problem", "certify", "eval", "verify", "simulate", "builtin_problems", "load",
    "CertifyResult", "EvalResult", "VerifyResult", "SimulateResult", "Quantity",
    "Error", "UsageError", "InputError", "InternalError", "to_expression", "quadratic_form",
]

__version__ = _core.version()

_rounding = _core.rounding_self_test()
if _rounding:
    raise InternalError(f"the rounding self-test failed ({_rounding}); this build cannot certify anything")


def builtin_problems():
    """The built-in problem names (endi, ni, e1 ... e5)."""
    return list(_core.builtin_problem_names())


def _yaml_list(items):
    return "[" + ", ".join(items) + "]"


def _quote(text):
    """A YAML single-quoted scalar (one line)."""
    if "\n" in text or "\r" in text:
        raise UsageError("an expression must be one line of text")
    return "'" + text.replace("'", "''") + "'"


class Problem:
    """A system, its input box and a CLF: the problem files of the CLI, from Python.

    Problem(state=[...], input=[...], input_box=[(lo, hi), ...], dynamics=[...], clf=...,
            parameters={...}, defaults={...}, name=..., description=..., min_over=None, let=None)

    Expressions and numbers may be strings in the expression language (clf/expression.h), ints,
    Fractions, floats (taken exactly) or sympy expressions (converted exactly, see
    bounds_check.expressions). clf is an expression L(x); with min_over=(name, lo, hi) it is
    L(x) = min over that parameter of the expression (let: extra named expressions). The problem
    is validated exactly as a problem file (same messages); defects raise InputError whose
    .field names the argument and whose .line/.column are counted inside its text.

    Problem.builtin(name), Problem.from_file(path) and Problem.from_yaml(text) give the CLI's
    --problem NAME, --problem FILE.yaml and a file's text.
    """

    def __init__(self, state, input, input_box, dynamics, clf, parameters=None, defaults=None,
                 name="python", description=None, min_over=None, let=None):
        lines, fields = [], []

        def add(line, field=None, offset=0):
            lines.append(line)
            fields.append((field, offset))

        add(f"name: {_quote(str(name))}")
        if description is not None:
            add(f"description: {_quote(str(description))}")
        state, input = list(state), list(input)
        add("state: " + _yaml_list(_quote(str(s)) for s in state), "state")
        add("input: " + _yaml_list(_quote(str(u)) for u in input), "input")
        add("input_box:", "input_box")
        for k, ends in enumerate(input_box):
            ends = list(ends)
            text = _yaml_list(_quote(to_expression(e)) for e in ends)
            add(f"  - {text}", f"input_box[{k}]", 4)
        if parameters:
            add("parameters:", "parameters")
            for pname, value in parameters.items():
                prefix = f"  {pname}: "
                add(prefix + _quote(to_expression(value)), f"parameters[{pname!r}]", len(prefix) + 1)
        dynamics = list(dynamics)
        add("dynamics:", "dynamics")
        for k, e in enumerate(dynamics):
            add("  - " + _quote(to_expression(e)), f"dynamics[{k}]", 5)
        add("clf:", "clf")
        if min_over is not None:
            lam, lo, hi = min_over
            add(f"  min_over: {{name: {_quote(str(lam))}, range: "
                f"[{_quote(to_expression(lo))}, {_quote(to_expression(hi))}]}}", "min_over")
            if let:
                add("  let:", "let")
                for lname, value in let.items():
                    prefix = f"    {lname}: "
                    add(prefix + _quote(to_expression(value)), f"let[{lname!r}]", len(prefix) + 1)
        add("  expression: " + _quote(to_expression(clf)), "clf", len("  expression: ") + 1)
        if defaults:
            add("defaults:", "defaults")
            for key, value in defaults.items():
                prefix = f"  {key}: "
                add(prefix + _quote(to_expression(value)), f"defaults[{key!r}]", len(prefix) + 1)
        self.yaml = "\n".join(lines) + "\n"
        source = "<bounds_check.Problem>"
        try:
            self._handle = _core.load_text(self.yaml, source)
        except InputError as e:
            if 0 < e.line <= len(fields) and fields[e.line - 1][0] is not None:
                field, offset = fields[e.line - 1]
                column = e.column - offset if e.column > offset else 0
                raise InputError(f"{field}" + (f":{column}" if column else "") + ": " + e.message,
                                 file=source, line=1 if column else 0, column=column,
                                 field=field, message=e.message) from None
            raise

    @classmethod
    def _wrap(cls, handle, yaml=None):
        p = cls.__new__(cls)
        p._handle = handle
        p.yaml = yaml
        return p

    @classmethod
    def builtin(cls, name):
        """A built-in problem (endi, ni, e1 ... e5), as --problem NAME."""
        if name not in builtin_problems():
            raise UsageError(f"unknown built-in problem '{name}' (built-ins: {', '.join(builtin_problems())})")
        return cls._wrap(_core.load(name))

    @classmethod
    def from_file(cls, path):
        """A problem file (YAML), as --problem FILE.yaml."""
        path = _os.fspath(path)
        return cls._wrap(_core.load(path if ("/" in path or path.endswith((".yaml", ".yml")))
                                    else "./" + path))

    @classmethod
    def from_yaml(cls, text, path="<string>"):
        """A problem from the text of a problem file; `path` names it in messages and locates
        the files it refers to (piecewise_affine meshes, relative to its folder)."""
        return cls._wrap(_core.load_text(text, path), text)

    name = property(lambda self: self._handle.name)
    description = property(lambda self: self._handle.description)
    n = property(lambda self: self._handle.n, doc="state dimension")
    m = property(lambda self: self._handle.m, doc="input dimension")
    input_box = property(lambda self: self._handle.input_box, doc="U as [(lo, hi), ...]")
    defaults = property(lambda self: self._handle.defaults, doc="S, s, delta, r, alpha")
    control_affine = property(lambda self: self._handle.control_affine)
    capabilities = property(lambda self: self._handle.capabilities,
                            doc="the optional capabilities of the problem (found by type, not by name), "
                                "e.g. ['exact_flow', 'control_affine'] for endi")

    def L(self, x):
        """L(x) in double arithmetic (a value, not an enclosure: see eval(box=...))."""
        return self._handle.L(x)

    def f(self, x, u):
        """f(x, u) in double arithmetic, as a numpy array."""
        return self._handle.f(x, u)

    def exact_flow(self, x, u, q, t):
        """x(t) from x(0) = x under constant u and disturbance q (x' = f(x, u) + q), in closed
        form (docs/theory.md 6.4); UsageError for a problem without the exact_flow capability."""
        return self._handle.exact_flow(x, u, q, t)

    def __repr__(self):
        return f"<bounds_check.Problem {self.name!r}: n = {self.n}, m = {self.m}>"


def load(name_or_path):
    """The CLI's --problem argument: a built-in name or a problem file."""
    return Problem._wrap(_core.load(_os.fspath(name_or_path)))


def _problem(problem):
    if isinstance(problem, Problem):
        return problem
    if isinstance(problem, (str, _os.PathLike)):
        return load(problem)
    raise UsageError(f"expected a bounds_check.Problem or a problem name/path, got {type(problem).__name__}")


def _call_line(fn, **kwargs):
    args = ", ".join(f"{k}={v!r}" for k, v in kwargs.items() if v is not None)
    return f"python: bounds_check.{fn}({args})"


def _pair(d):
    if d is None:
        return None
    lo, hi = d.get("lo"), d.get("hi")
    return (float("nan") if lo is None else lo, float("nan") if hi is None else hi)


class _Result:
    """A result document of the CLI (the `document` dict) with attributes for its parts."""

    def __init__(self, text, problem=None):
        self._text = text
        self.document = _json.loads(text)
        self._problem = problem

    def to_json(self):
        """The document as the CLI writes it with --json (indented by 2)."""
        return self._text

    def write_json(self, path):
        with open(path, "w") as f:
            f.write(self._text)

    def write_report(self, html_path):
        """The HTML report and its Markdown summary (FILE.md), as --report FILE.html."""
        _core.write_report(self._text, _os.fspath(html_path),
                           self._problem._handle if self._problem is not None else None)

    def __getitem__(self, key):
        return self.document[key]


class Quantity:
    """One certified quantity: the enclosure (lo, hi) and the side the certificate uses."""

    def __init__(self, name, d):
        self.name = name
        self.lo = float("nan") if d.get("lo") is None else d["lo"]
        self.hi = float("nan") if d.get("hi") is None else d["hi"]
        self.rigorous_side = d.get("rigorous_side")
        self.rigorous = d.get("rigorous")
        self.boxes = d.get("boxes")
        self.stop = d.get("stop")
        self.witness = d.get("witness")
        # True when the enclosure is finite (certified on its rigorous side).
        self.ok = bool(d.get("ok", False))
        # True for a quantity no certificate of the run uses (docs/theory.md 2.3.2).
        self.informational = bool(d.get("informational", False))
        self.raw = d

    def __iter__(self):
        return iter((self.lo, self.hi))

    def __getitem__(self, i):
        return (self.lo, self.hi)[i]

    def __len__(self):
        return 2

    def __repr__(self):
        return f"Quantity({self.name}: [{self.lo!r}, {self.hi!r}], {self.rigorous_side})"


class CertifyResult(_Result):
    """The main job: verdict, reason, quantities {name: Quantity (lo, hi)}, bounds (Table 1 per
    method: {"paper": {key: (lo, hi)}, "provable": {...}, "rows": [...], "status"}), certified
    (ebar, qbar, delta lower ends when CERTIFIED), counterexample (REFUTED: x as a numpy array,
    norm, min_dini as (lo, hi), why_in_annulus), find_S (with find_S=True), construction (asked),
    chosen (the construction deciding the verdict) and certificates (one dict per construction run:
    construction, verdict, reason, region, delta, ebar, qbar, ... as in the JSON)."""

    def __init__(self, text, problem=None):
        super().__init__(text, problem)
        import numpy as np
        d = self.document
        self.verdict = d.get("verdict")
        self.reason = d.get("reason", "")
        self.method = d.get("method")
        self.quantities = {k: Quantity(k, v) for k, v in d.get("quantities", {}).items()
                           if isinstance(v, dict) and "lo" in v}
        self.bounds = {}
        for method, table in d.get("bounds", {}).items():
            entry = dict(table)
            for side in ("paper", "provable"):
                if isinstance(table.get(side), dict):
                    entry[side] = {k: _pair(v) for k, v in table[side].items() if isinstance(v, dict)}
            self.bounds[method] = entry
        self.certified = d.get("certified")
        self.construction = d.get("construction")
        self.chosen = d.get("chosen")
        self.certificates = list(d.get("certificates", []))
        self.find_S = d.get("find_S")
        ce = d.get("counterexample")
        self.counterexample = None
        if ce:
            self.counterexample = dict(ce)
            self.counterexample["x"] = np.asarray(ce["x"], dtype=float)
            if isinstance(ce.get("min_dini"), dict):
                self.counterexample["min_dini"] = _pair(ce["min_dini"])

    def __repr__(self):
        return f"<CertifyResult {self.method}: {self.verdict}{' (' + self.reason + ')' if self.reason else ''}>"


class EvalResult(_Result):
    """eval at a point (L, lambda_minimizers, w, u as numpy, active_gradients as an array) or over
    a box (L as (lo, hi), rigorous)."""

    def __init__(self, text, problem=None):
        super().__init__(text, problem)
        import numpy as np
        d = self.document
        if "box" in d:
            self.box = np.asarray([[np.nan if v is None else v for v in b] for b in d["box"]], dtype=float)
            self.L = _pair(d["L"])
            self.rigorous = d["rigorous"]
        else:
            nan = float("nan")
            self.x = np.asarray(d["x"], dtype=float)
            self.L = nan if d["L"] is None else d["L"]
            self.lambda_minimizers = np.asarray(d["lambda_minimizers"], dtype=float)
            self.lambda_degenerate = d["lambda_degenerate"]
            self.w = nan if d["w"] is None else d["w"]
            self.u = np.asarray([nan if v is None else v for v in d["u"]], dtype=float)
            self.u_minimization = d["u_minimization"]
            self.active_gradients = np.asarray(d["active_gradients"], dtype=float).reshape(-1, len(d["x"]))


class VerifyResult(_Result):
    """verify: checks (list of dicts, witness as numpy), summary, exit_code (the CLI's: 1 when a
    provable row whose hypotheses hold has a violation), notes (what the CLI prints on stderr)."""

    def __init__(self, text, exit_code, notes, problem=None):
        super().__init__(text, problem)
        import numpy as np
        self.exit_code = exit_code
        self.notes = list(notes)
        self.summary = self.document.get("summary")
        self.constants = self.document.get("constants")
        self.checks = []
        for c in self.document.get("checks", []):
            c = dict(c)
            if isinstance(c.get("witness"), list):
                c["witness"] = np.asarray([np.nan if v is None else v for v in c["witness"]], dtype=float)
            self.checks.append(c)


class SimulateResult(_Result):
    """simulate: M, D, t, mean_norm, std_norm (numpy), trajectories (list of arrays of shape
    (steps + 1, n): x(k delta) per run), x0 and x_final (arrays of shape (runs, n))."""

    def __init__(self, text, trajectories, problem=None):
        super().__init__(text, problem)
        import numpy as np
        d = self.document
        self.M, self.D = d.get("M"), d.get("D")
        curves = d.get("curves", {})
        self.t = np.asarray(curves.get("t", []), dtype=float)
        self.mean_norm = np.asarray(curves.get("mean_norm", []), dtype=float)
        self.std_norm = np.asarray(curves.get("std_norm", []), dtype=float)
        self.trajectories = list(trajectories)
        runs = d.get("runs", [])
        self.x0 = np.asarray([r["x0"] for r in runs], dtype=float)
        self.x_final = np.asarray([[np.nan if v is None else v for v in r["x_final"]] for r in runs], dtype=float)


def certify(problem, method="obc", S=None, s=None, ehat=None, qhat=None, delta=None, r=None,
            alpha=None, margin=None, tol=1e-3, budget_seconds=8.0, parallel=True, find_S=False,
            find_S_budget_seconds=240.0, construction="paper"):
    """The main job (`bounds-check --method M --problem P ...`), defaults as there.

    Radii and parameters: float/int (that exact double), str (the decimal's enclosure, as on the
    command line: "0.1" is 1/10), Fraction or sympy Rational (enclosure of the quotient).
    Releases the GIL; Ctrl-C raises KeyboardInterrupt; budget_seconds bounds one certification.
    """
    p = _problem(problem)
    line = _call_line("certify", problem=p.name, method=method, S=S, s=s, ehat=ehat, qhat=qhat,
                      delta=delta, r=r, alpha=alpha, margin=margin, tol=tol,
                      budget_seconds=budget_seconds, find_S=find_S or None,
                      construction=None if construction == "paper" else construction)
    text = _core.certify(p._handle, method, S, s, ehat, qhat, delta, r, alpha, margin, float(tol),
                         float(budget_seconds), bool(parallel), bool(find_S),
                         float(find_S_budget_seconds), line, str(construction))
    return CertifyResult(text, p)


def eval(problem, x=None, box=None):  # noqa: A001 (the CLI's command name)
    """`bounds-check eval`: at a state x (L, lambda minimisers, w, u) or the rigorous enclosure
    of L over box = [(lo, hi), ...] (ends as in certify)."""
    p = _problem(problem)
    if (x is None) == (box is None):
        raise UsageError(f"eval --problem {p.name}: give exactly one of --x and --box")
    if x is not None:
        return EvalResult(_core.eval_point(p._handle, x), p)
    return EvalResult(_core.eval_box(p._handle, [tuple(b) for b in box]), p)


def verify(problem, method="obc", samples=1000, delta=0.0, r=0.0, alpha=0.0, ebar=0.0, qbar=0.0,
           chi=-1.0, S=0.0, s=0.0, seed=1, solver="structured", constants="auto", budget_seconds=10.0):
    """`bounds-check verify`: the decay lemmas on sampled states (0 = the problem's default)."""
    p = _problem(problem)
    line = _call_line("verify", problem=p.name, method=method, samples=samples, seed=seed,
                      constants=constants)
    text, code, notes = _core.verify(p._handle, method, int(samples), float(delta), float(r), float(alpha),
                                     float(ebar), float(qbar), float(chi), float(S), float(s), int(seed),
                                     solver, constants, float(budget_seconds), line)
    return VerifyResult(text, code, notes, p)


def simulate(problem, method="obc", delta=0.25, ebar=0.0, qbar=0.0, T=20.0, runs=20, seed=1, S=0.0,
             r=0.1, alpha=0.1, solver="structured", noise="ball", integrator="auto", threads=2,
             initial_states=None):
    """`bounds-check simulate`: sample-and-hold runs under measurement error and disturbance;
    initial_states (array (runs, n)) replaces the random states of norm S."""
    p = _problem(problem)
    line = _call_line("simulate", problem=p.name, method=method, delta=delta, ebar=ebar, qbar=qbar,
                      T=T, runs=runs, seed=seed)
    text, trajectories = _core.simulate(p._handle, method, float(delta), float(ebar), float(qbar), float(T),
                                        int(runs), int(seed), float(S), float(r), float(alpha), solver, noise,
                                        integrator, int(threads), initial_states, line)
    return SimulateResult(text, trajectories, p)
