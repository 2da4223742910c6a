"""Capabilities of a problem are found by type, not by name: the built-in endi has the exact
flow, a problem file called endi does not."""

import numpy as np
import pytest

import bounds_check as bc

FAKE_ENDI = dict(name="endi", state=["p1", "p2", "p3", "e1", "e2"], input=["u1", "u2"],
                 input_box=[(-1, 1), (-1, 1)], dynamics=["e1", "e2", "-p3", "u1", "u2"],
                 clf="p1^2 + p2^2 + p3^2 + e1^2 + e2^2")


def test_builtin_endi_has_the_exact_flow():
    p = bc.load("endi")
    assert "exact_flow" in p.capabilities and "control_affine" in p.capabilities
    x, u, q, t = np.array([-1.0, 0.5, 0.2, 0.1, 0.1]), np.array([0.5, -1.0]), np.zeros(5), 0.25
    y = p.exact_flow(x, u, q, t)
    # docs/theory.md 6.4: phi_i(t) = a_i + b_i t + u_i t^2 / 2, eta_i(t) = b_i + u_i t.
    assert y[0] == pytest.approx(-1.0 + 0.1 * t + 0.5 * t * t / 2, abs=1e-15)
    assert y[3] == pytest.approx(0.1 + 0.5 * t, abs=1e-15)
    assert y[4] == pytest.approx(0.1 - 1.0 * t, abs=1e-15)


def test_problem_file_named_endi_has_no_exact_flow():
    p = bc.Problem(**FAKE_ENDI)
    assert p.name == "endi"
    assert "exact_flow" not in p.capabilities
    assert "control_affine" in p.capabilities
    with pytest.raises(bc.UsageError):
        p.exact_flow(np.zeros(5), np.zeros(2), np.zeros(5), 0.1)


def test_ni_capabilities():
    assert {"decay_rate_feedback", "finite_step_rate", "gradient_norm"} <= set(bc.load("ni").capabilities)
    assert "hessian" in bc.load("e4").capabilities
