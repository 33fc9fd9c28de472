"""The optimiser's batches on Dask distributed (``optimize --scheduler/--workers``): the same
optimum and J as the local run to the bit, Ctrl-C in the gradient search keeps the best
candidate so far, and a task pool cancels what is left on Ctrl-C.  One 2-worker
LocalCluster serves the whole module (a start costs seconds)."""
from __future__ import annotations

import json
import time

import pytest

import hybridsim as hs
from hybridsim.cli import main
from hybridsim.errors import InputError

from conftest import RUNTAPES

#: One xdist worker runs the whole module: one LocalCluster serves it (not one per worker).
pytestmark = pytest.mark.xdist_group("optimize_dask")

distributed = pytest.importorskip("distributed")

MINIMAX = RUNTAPES / "optimize_minimax.yaml"


@pytest.fixture(scope="module")
def cluster():
    import logging
    from dask.distributed import LocalCluster
    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                     silence_logs=logging.CRITICAL)
    try:
        yield c.scheduler_address
    finally:
        c.close()


def _slow_square(delay: float, x: float) -> float:
    time.sleep(delay)
    return x * x


def test_cluster_optimum_and_J_are_the_local_ones_to_the_bit(cluster, tmp_path):
    local = hs.optimize(MINIMAX, out=tmp_path / "local")
    assert main(["optimize", str(MINIMAX), "--scheduler", cluster, "--out", str(tmp_path / "dask"),
                 "--quiet"]) == 0
    dist = json.loads((tmp_path / "dask" / "optimize_minimax_optimize.json").read_text())
    loc = local.report
    assert dist["engine"] == "dask" and loc["engine"] == "local"
    assert dist["optimum"] == loc["optimum"] and dist["J"] == loc["J"]
    assert dist["J_per_condition"] == loc["J_per_condition"]
    assert dist["grid"]["J"] == loc["grid"]["J"]                      # 49 points, worst of 2 conditions
    assert dist["gradient"]["history"] == loc["gradient"]["history"]  # every accepted step
    assert dist["runs"] == loc["runs"]
    # and the optimum is a minimum: J there is no worse than anywhere on the grid
    assert loc["J"] <= min(loc["grid"]["J"])


def test_ctrl_c_in_the_gradient_search_on_the_cluster_keeps_the_best_so_far(cluster, tmp_path, monkeypatch):
    from hybridsim.optimize.search import GRID_BATCHES
    from hybridsim.sweeps.cluster import TaskPool
    real = TaskPool.run
    calls = []

    # the 7 x 7 grid is scored in batches (a Ctrl-C there is held until a batch is scored);
    # after them come the start's gradient and its line search: then Ctrl-C
    size = -(-49 // GRID_BATCHES)
    grid_calls = -(-49 // size)

    def run(self, fn, shared, items, on_result):
        calls.append(len(items))
        if len(calls) == grid_calls + 2:
            def interrupted(i, r):
                raise KeyboardInterrupt
            return real(self, fn, shared, items, interrupted)
        return real(self, fn, shared, items, on_result)
    monkeypatch.setattr(TaskPool, "run", run)
    res = hs.optimize(MINIMAX, out=tmp_path, scheduler=cluster)
    assert res.interrupted and len(calls) > grid_calls + 2   # the pool served the final evaluations after it
    rep = res.report
    hist = [h["J"] for h in rep["gradient"]["history"]]
    assert rep["gradient"]["stop"].startswith("interrupted")
    # the best candidate so far: the last accepted point, no worse than the grid's best
    assert rep["J"] == hist[-1] <= rep["grid"]["best_J"]
    assert "INTERRUPTED" in res.tape_path.read_text()


def test_a_task_pool_cancels_what_is_left_on_ctrl_c_and_stays_usable(cluster):
    from hybridsim.sweeps.cluster import TaskPool
    with TaskPool(scheduler=cluster) as pool:
        got = []

        def first_then_ctrl_c(i, r):
            got.append((i, r))
            raise KeyboardInterrupt
        t0 = time.perf_counter()
        with pytest.raises(KeyboardInterrupt):
            pool.run(_slow_square, (0.5,), [(float(i),) for i in range(40)], first_then_ctrl_c)
        # 40 tasks of 0.5 s on 2 workers would take 10 s: the rest were cancelled
        assert len(got) == 1 and time.perf_counter() - t0 < 8
        assert pool.map(_slow_square, (0.0,), [(3.0,), (1.0,), (2.0,)]) == [9.0, 1.0, 4.0]


def test_schedules_and_bad_worker_counts_are_refused(tmp_path, capsys):
    with pytest.raises(InputError, match="gain schedules are optimised in this process"):
        hs.optimize(RUNTAPES / "optimize_schedule.yaml", out=tmp_path, workers=2)
    for bad in ("0", "-1", "two", "1e9"):
        with pytest.raises(SystemExit) as e:
            main(["optimize", str(MINIMAX), "--workers", bad])
        assert e.value.code == 2
    assert main(["optimize", str(RUNTAPES / "optimize_schedule.yaml"), "--workers", "2",
                 "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "gain schedules are optimised in this process" in err and "optimize_schedule.yaml" in err
