"""The module's results are the CLI's JSON (modulo provenance and wall times) on the bundled
problems: the same C++ entry points and the same reports/ writers."""

import json
import os

import numpy as np
import pytest

import bounds_check as bc
from conftest import cli_json, strip_run_facts

# Generous budgets: no search may stop on its clock, so the results do not depend on the load.
BUDGET = "60"


@pytest.mark.parametrize("name", ["e1", "e2", "e3", "e4"])
def test_certify_builtin_matches_cli(tmp_path, name):
    code, cli = cli_json(tmp_path, "--method", "obc", "--problem", name, "--budget-seconds", BUDGET)
    r = bc.certify(name, method="obc", budget_seconds=float(BUDGET))
    assert strip_run_facts(json.loads(r.to_json())) == strip_run_facts(cli)
    assert r.verdict == cli["verdict"]
    assert {"CERTIFIED": 0, "REFUTED": 1, "INCONCLUSIVE": 2}[r.verdict] == code
    # The quantities as (lo, hi) pairs: the document's enclosures.
    for key, q in r.quantities.items():
        lo, hi = q
        assert (lo, hi) == (cli["quantities"][key]["lo"], cli["quantities"][key]["hi"])


def test_certify_e1_values_are_the_theory_values():
    # docs/theory.md section 8, E1 (x' = u, L = x^2, U = [-1, 1], S = 1, s = 0.4):
    # Lhat = Sstar = 1, lhat = 0.09, sstar = 0.15, wbar = 0.15: the certificate's end is on the
    # safe side of the exact value, within twice the relative search tolerance 1e-3 (wbar is
    # searched on the annulus of the certified sstar, so two tolerances add up; the built-in
    # radii are doubles, so "exact" is up to a few ulps).
    r = bc.certify("e1", method="obc", budget_seconds=60.0)
    assert r.verdict == "CERTIFIED"
    for key, exact in {"Lhat": 1.0, "Sstar": 1.0, "lhat": 0.09, "sstar": 0.15, "wbar": 0.15}.items():
        lo, hi = r.quantities[key]
        q = r.quantities[key]
        ulps = 4e-16 * exact
        if q.rigorous_side == "upper":
            assert exact - ulps <= hi <= exact * (1 + 2e-3), (key, lo, hi)
        else:
            assert exact * (1 - 2e-3) <= lo <= exact + ulps, (key, lo, hi)
    assert r.certified["delta"] > 0


@pytest.mark.parametrize("method", ["dia", "infc"])
def test_certify_other_methods_and_decimal_parameters_match_cli(tmp_path, method):
    # Strings are decimals enclosed outward, as on the command line.
    _, cli = cli_json(tmp_path, "--method", method, "--problem", "e2", "--S", "0.9", "--s", "0.3",
                      "--budget-seconds", BUDGET)
    r = bc.certify("e2", method=method, S="0.9", s="0.3", budget_seconds=float(BUDGET))
    assert strip_run_facts(r.document) == strip_run_facts(cli)


def test_certify_problem_file_matches_cli(tmp_path, examples_dir):
    path = os.path.join(examples_dir, "pendulum.yaml")
    _, cli = cli_json(tmp_path, "--problem", path, "--budget-seconds", BUDGET)
    r = bc.certify(bc.Problem.from_file(path), budget_seconds=float(BUDGET))
    assert strip_run_facts(r.document) == strip_run_facts(cli)
    # The same file given as text, and as Python values, is the same problem.
    with open(path) as f:
        text = f.read()
    r_text = bc.certify(bc.Problem.from_yaml(text, path), budget_seconds=float(BUDGET))
    assert strip_run_facts(r_text.document) == strip_run_facts(cli)


def test_endi_refuted_with_the_cli_counterexample(tmp_path):
    code, cli = cli_json(tmp_path, "--problem", "endi", "--budget-seconds", BUDGET, expect=1)
    r = bc.certify("endi", budget_seconds=float(BUDGET))
    assert r.verdict == "REFUTED"
    assert r.counterexample is not None
    np.testing.assert_array_equal(r.counterexample["x"], np.asarray(cli["counterexample"]["x"]))
    lo, hi = r.counterexample["min_dini"]
    assert lo > 0 and (lo, hi) == (cli["counterexample"]["min_dini"]["lo"], cli["counterexample"]["min_dini"]["hi"])
    # On ENDI the Lhat search stops on its share of the wall-clock budget once the counterexample
    # is found, so its enclosure (and what depends on it) differs between two CLI runs as well;
    # the verdict, the reason and the re-checked counterexample do not.
    assert (r.verdict, r.reason) == (cli["verdict"], cli["reason"])
    assert strip_run_facts(r.document["counterexample"]) == strip_run_facts(cli["counterexample"])


@pytest.mark.parametrize("name,x", [("endi", "-1,0.5,0.2,0.1,0.1"), ("e5", "0.3,0.4,-0.5"), ("ni", "0.1,0.2,0.3")])
def test_eval_point_matches_cli(tmp_path, name, x):
    _, cli = cli_json(tmp_path, "eval", "--problem", name, "--x", x)
    r = bc.eval(name, x=np.array([float(v) for v in x.split(",")]))
    assert r.document == cli
    assert r.L == cli["L"] and r.w == cli["w"]
    np.testing.assert_array_equal(r.u, np.asarray(cli["u"]))


def test_eval_box_matches_cli(tmp_path):
    box = "-1.01:-0.99,0.49:0.51,0.19:0.21,0.09:0.11,0.09:0.11"
    _, cli = cli_json(tmp_path, "eval", "--problem", "endi", "--box", box)
    ends = [tuple(c.split(":")) for c in box.split(",")]
    r = bc.eval("endi", box=ends)
    assert r.document == cli
    assert r.rigorous and r.L == (cli["L"]["lo"], cli["L"]["hi"])


def test_verify_matches_cli(tmp_path):
    args = ["verify", "--method", "obc", "--problem", "e1", "--samples", "300", "--seed", "3"]
    code, cli = cli_json(tmp_path, *args)
    r = bc.verify("e1", method="obc", samples=300, seed=3)
    assert strip_run_facts(r.document) == strip_run_facts(cli)
    assert r.exit_code == code == 0
    assert all(isinstance(c["witness"], np.ndarray) for c in r.checks if "witness" in c and c["witness"] is not None
               and not isinstance(c["witness"], list))


def test_simulate_matches_cli_and_gives_trajectories(tmp_path):
    args = ["simulate", "--method", "obc", "--problem", "e1", "--delta", "0.1", "--runs", "4", "--T", "2",
            "--seed", "5", "--ebar", "0.01"]
    _, cli = cli_json(tmp_path, *args)
    r = bc.simulate("e1", method="obc", delta=0.1, runs=4, T=2.0, seed=5, ebar=0.01)
    assert strip_run_facts(r.document) == strip_run_facts(cli)
    assert len(r.trajectories) == 4
    for traj, run in zip(r.trajectories, cli["runs"]):
        assert traj.shape == (21, 1)
        np.testing.assert_array_equal(traj[0], np.asarray(run["x0"]))
        np.testing.assert_array_equal(traj[-1], np.asarray(run["x_final"]))
    np.testing.assert_array_equal(r.mean_norm, np.asarray(cli["curves"]["mean_norm"]))


def test_report_is_written(tmp_path):
    r = bc.certify("e1", budget_seconds=60.0)
    html = tmp_path / "e1.html"
    r.write_report(html)
    text = html.read_text()
    assert "CERTIFIED" in text
    assert (tmp_path / "e1.md").exists()
