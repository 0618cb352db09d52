"""The GIL is released: Python threads decompose at once with the results of one after the
other; progress, cancel objects and Ctrl-C reach the run."""

from __future__ import annotations

import os
import resource
import signal
import threading
import time

import numpy as np
import pytest

import sealdec


def summary(d):
    return ([(p.vertices.copy(), p.faces.copy(), p.volume) for p in d.parts], d.face_labels.copy())


def assert_same(a, b):
    (parts_a, labels_a), (parts_b, labels_b) = a, b
    assert len(parts_a) == len(parts_b)
    for (va, fa, vol_a), (vb, fb, vol_b) in zip(parts_a, parts_b):
        np.testing.assert_array_equal(va, vb)
        np.testing.assert_array_equal(fa, fb)
        assert vol_a == vol_b
    np.testing.assert_array_equal(labels_a, labels_b)


def test_two_threads_give_the_results_of_one_after_the_other():
    shapes = [sealdec.shape("lbracket", resolution=24), sealdec.shape("tpipe", resolution=20)]
    sequential = [summary(sealdec.decompose(s.vertices, s.faces)) for s in shapes]
    results: list = [None, None]
    spans: list = [None, None]
    both_started = threading.Barrier(2, timeout=60)

    def run(i: int) -> None:
        both_started.wait()
        start = time.monotonic()
        results[i] = summary(sealdec.decompose(shapes[i].vertices, shapes[i].faces))
        spans[i] = (start, time.monotonic())

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    for i in range(2):
        assert_same(results[i], sequential[i])
    # The calls did run at once, so that the comparison above is one of concurrent runs
    # (test_the_gil_is_free_while_the_library_works shows that the GIL is free meanwhile).
    (a0, a1), (b0, b1) = spans
    assert a0 < b1 and b0 < a1


def test_the_gil_is_free_while_the_library_works():
    shape = sealdec.shape("ant", resolution=40)
    ticks = []
    running = threading.Event()
    stop = threading.Event()

    def count() -> None:
        running.set()
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    running.wait()
    try:
        before = len(ticks)
        sealdec.decompose(shape.vertices, shape.faces)
        during = len(ticks) - before
    finally:
        stop.set()
        counter.join()
    # Held for the whole call, the GIL would have let the counter in a few times at most
    # (Python's switch interval is 5 ms; the call takes well over 100 ms).
    assert during > 20


def test_progress_reports_cuts_in_the_calling_thread():
    shape = sealdec.shape("ant", resolution=40)
    seen = []
    caller = threading.get_ident()

    def progress(stage, fraction):
        seen.append((str(stage), fraction, stage.cuts, stage.parts, threading.get_ident()))

    d = sealdec.decompose(shape.vertices, shape.faces, progress=progress)
    assert seen[0][:2] == ("start", 0.0) and seen[-1][:2] == ("done", 1.0)
    assert seen[-1][2:4] == (len(d.cuts), len(d.parts))
    cuts = [s for s in seen if s[0] == "cut"]
    assert cuts and all(s[1] is None for s in cuts)
    assert [s[2] for s in cuts] == sorted(s[2] for s in cuts) and cuts[-1][2] <= len(d.cuts)
    assert all(s[4] == caller for s in seen)


def test_an_exception_in_the_progress_callback_stops_the_run():
    shape = sealdec.shape("ant", resolution=40)

    def progress(stage, fraction):
        if stage == "cut":
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        sealdec.decompose(shape.vertices, shape.faces, progress=progress)


def test_a_cancel_object_that_is_set_stops_the_run():
    shape = sealdec.shape("ant", resolution=64)
    cancel = threading.Event()
    threading.Timer(0.05, cancel.set).start()
    with pytest.raises(sealdec.CancelledError) as caught:
        sealdec.decompose(shape.vertices, shape.faces, cancel=cancel)
    assert (caught.value.code, caught.value.exit_status) == ("Cancelled", 20)
    with pytest.raises(sealdec.InvalidArgumentError, match="is_set"):
        sealdec.decompose(shape.vertices, shape.faces, cancel=True)
    # A cancel object never set changes nothing.
    small = sealdec.shape("dumbbell", resolution=24)
    assert len(sealdec.decompose(small.vertices, small.faces, cancel=threading.Event()).parts) == 3


def cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def test_ctrl_c_raises_keyboard_interrupt_and_stops_the_run():
    shape = sealdec.shape("ant", resolution=64)
    start = cpu_seconds()
    sealdec.decompose(shape.vertices, shape.faces)
    whole = cpu_seconds() - start
    # SIGINT soon after the start, as Ctrl-C would send it: the run stops (TetGen's worker
    # is killed, the cuts are not made) instead of finishing before the exception is raised.
    timer = threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT))
    start = cpu_seconds()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sealdec.decompose(shape.vertices, shape.faces)
    interrupted = cpu_seconds() - start
    timer.join()
    assert interrupted < whole / 2
    # The module is whole afterwards.
    assert len(sealdec.decompose(shape.vertices, shape.faces).parts) >= 2
