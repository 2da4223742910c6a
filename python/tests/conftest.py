"""Shared fixtures of the bounds_check tests (run by ctest test PythonModule, or by hand:
PYTHONPATH=build/python FBV_BOUNDS_CHECK=build/bin/bounds-check python3 -m pytest python/tests)."""

import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("FBV_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY_DIR = os.environ.get("FBV_BINARY_DIR", os.path.join(SOURCE_DIR, "build"))
CLI = os.environ.get("FBV_BOUNDS_CHECK", os.path.join(BINARY_DIR, "bin", "bounds-check"))

# Keys whose values are facts about the run, not results: wall times and the provenance block.
TIMING_KEYS = {"provenance", "seconds", "seconds_per_run", "wall_seconds", "certify_seconds"}


def strip_run_facts(doc):
    """The document without provenance and timing fields (compared between CLI and module)."""
    if isinstance(doc, dict):
        return {k: strip_run_facts(v) for k, v in doc.items() if k not in TIMING_KEYS}
    if isinstance(doc, list):
        return [strip_run_facts(v) for v in doc]
    return doc


def run_cli(*args, expect=None):
    """Runs bounds-check; returns (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600)
    if expect is not None:
        assert p.returncode == expect, (p.returncode, p.stderr)
    return p.returncode, p.stdout, p.stderr


def cli_json(tmp_path, *args, expect=None):
    """Runs bounds-check with --json FILE; returns (exit code, the document)."""
    path = os.path.join(str(tmp_path), "cli.json")
    code, _, _ = run_cli(*args, "--json", path, "--quiet", expect=expect)
    with open(path) as f:
        return code, json.load(f)


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def examples_dir():
    return os.path.join(SOURCE_DIR, "examples")
