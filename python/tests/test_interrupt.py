"""A long certification stops on Ctrl-C (SIGINT) with KeyboardInterrupt, promptly, and the
module works afterwards; the GIL is released while it runs."""

import os
import signal
import threading
import time

import pytest

import bounds_check as bc

# A chain of three integrators with its LQR quadratic CLF (Q = I, R = 1): the wbar search runs
# for tens of seconds before its 4 M box budget (docs/python.md; measured 26-40 s on 2 cores).
CHAIN3 = dict(
    state=["x1", "x2", "x3"], input=["u"], input_box=[(-1, 1)], dynamics=["x2", "x3", "u"],
    clf="2.41421356*x1^2 + 2*2.41421356*x1*x2 + 2*x1*x3 + 4.82842712*x2^2 + 2*2.41421356*x2*x3 "
        "+ 2.41421356*x3^2",
    defaults={"S": "0.05", "s": "0.02", "delta": "0.01"})


def test_sigint_interrupts_a_long_certification():
    p = bc.Problem(**CHAIN3)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            bc.certify(p, budget_seconds=600.0)
    finally:
        timer.cancel()
    elapsed = time.monotonic() - t0
    assert elapsed < 1.0 + 5.0, elapsed
    # Still usable.
    assert bc.certify("e1", budget_seconds=60.0).verdict == "CERTIFIED"


def test_gil_is_released_during_a_certification():
    p = bc.Problem(**CHAIN3)
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    t = threading.Thread(target=tick)
    t.start()
    t0 = time.monotonic()
    try:
        bc.certify(p, budget_seconds=1.5)
    finally:
        stop.set()
        t.join()
    # The Python thread kept running while C++ worked (it would stall with the GIL held).
    during = [x for x in ticks if t0 + 0.2 < x < t0 + 1.2]
    assert len(during) >= 20, len(during)


def test_budget_is_honoured():
    p = bc.Problem(**CHAIN3)
    t0 = time.monotonic()
    r = bc.certify(p, budget_seconds=2.0)
    assert time.monotonic() - t0 < 2.0 + 6.0
    # The searches need tens of seconds: the budget stops them and nothing is certified.
    assert r.verdict == "INCONCLUSIVE" and "time-limit" in r.reason, (r.verdict, r.reason)


def _interrupted_within(seconds, call):
    """Sends SIGINT after 1 s; asserts that `call` raises KeyboardInterrupt within `seconds` more."""
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
    elapsed = time.monotonic() - t0
    assert elapsed < 1.0 + seconds, elapsed


def test_sigint_interrupts_a_long_simulation():
    # 4,000 DiA runs on ENDI at delta = 0.5 take minutes (about 50 ms a run); the poll runs between
    # runs on the calling thread, the other worker finishes its run and is joined.
    _interrupted_within(5.0, lambda: bc.simulate("endi", method="dia", delta=0.5, runs=4000, T=20.0))
    assert bc.simulate("e1", runs=2, T=1.0).to_json()


def test_sigint_interrupts_long_lemma_checks():
    # 300,000 sampled states of the OBC lemma rows on ENDI take minutes; the poll runs per state.
    _interrupted_within(5.0, lambda: bc.verify("endi", samples=300000, constants="sampled"))
