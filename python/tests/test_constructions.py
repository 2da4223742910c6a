"""certify(construction=...): the certificates of the constructions run, as the CLI's JSON."""


import pytest

import bounds_check as bc
from conftest import cli_json, strip_run_facts


def test_paper_construction_entry_matches_the_result_and_the_cli(tmp_path):
    code, cli = cli_json(tmp_path, "--method", "obc", "--problem", "e1", "--construction", "paper",
                         "--max-boxes", "100000")
    r = bc.certify("e1", method="obc", construction="paper", budget_seconds=60.0)
    assert r.construction == "paper" and r.chosen == "paper"
    assert len(r.certificates) == 1
    c = r.certificates[0]
    assert c["construction"] == "paper"
    assert c["verdict"] == r.verdict == cli["verdict"] == "CERTIFIED"
    assert c["delta"]["hi"] == r.certified["delta"]
    assert strip_run_facts(cli["certificates"][0])["verdict"] == c["verdict"]
    assert code == 0


def test_paper_is_the_default_and_best_runs_every_construction():
    assert bc.certify("e1", method="obc", budget_seconds=60.0).construction == "paper"
    r = bc.certify("e1", method="obc", budget_seconds=60.0, construction="best")
    assert r.construction == "best"
    assert len(r.certificates) == 3
    assert r.certificates[0]["construction"] == "paper"
    assert r.chosen in [c["construction"] for c in r.certificates]


def test_an_unknown_construction_is_a_usage_error_naming_the_registered_ones():
    with pytest.raises(bc.UsageError, match="paper"):
        bc.certify("e1", construction="ballistic")
