# The GIL is released while the core runs: simulations in 2 Python threads give exactly the
# serial results (nothing shared between runs, nothing lost in the hand-over).
import threading

import numpy as np

import wedgeshift as ws
from conftest import SHIFT

PHASE = "powertrain.shift.phases[0].duration_s"
VALUES = [0.08, 0.10, 0.12, 0.09]


def run(v):
    return ws.simulate(SHIFT, set=[f"{PHASE}={v}"])


def test_two_threads_equal_serial():
    serial = [run(v) for v in VALUES]
    results = [None] * len(VALUES)

    def worker(first):
        for i in range(first, len(VALUES), 2):
            results[i] = run(VALUES[i])

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s, p in zip(serial, results):
        assert p is not None and p.ok
        assert p.columns == s.columns
        for c in s.columns:
            assert np.array_equal(p.trajectory[c], s.trajectory[c]), c
        for k, v in s.metrics.items():
            if k != "wall_time_s":
                assert p.metrics[k] == v, k
    assert len({s.metrics["shift.shift_time_s"] for s in serial}) == len(VALUES)


def test_one_scenario_shared_by_threads():
    sc = ws.load(SHIFT)
    out = [None, None]

    def worker(i):
        out[i] = sc.simulate(keep_rows=False).metrics["shift.shift_time_s"]

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out[0] == out[1] == sc.simulate(keep_rows=False).metrics["shift.shift_time_s"]
