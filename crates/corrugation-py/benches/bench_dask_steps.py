"""The steps of a Dask screen (issue 21), timed one by one: in process (the native
call and the Python rows), then the whole Dask call, the plan, the tasks with the
gather, the merge, and one batch on the client. Not a test: prints figures.

Usage: python bench_dask_steps.py NETDIR  (a generate-network folder).
"""
import os
import sys
import time
from pathlib import Path

import corrugation as c
from corrugation import _core, _screen
from dask.distributed import Client, LocalCluster


def main():
    net_dir = Path(sys.argv[1])
    net, strat = str(net_dir / "network.csv"), str(net_dir / "strategies.toml")

    def ld():
        return "load %.2f" % os.getloadavg()[0]

    t = time.perf_counter()
    local = c.screen(net, strat)
    print(f"in process total {time.perf_counter() - t:.2f} s ({ld()})")
    t = time.perf_counter()
    text = _core.screen_network_local(net, strat)
    print(f"  native screen_network_local {time.perf_counter() - t:.2f} s, "
          f"text {len(text) / 1e6:.1f} MB")
    t = time.perf_counter()
    _screen._result(text, 1, False)
    print(f"  _result (Python rows) {time.perf_counter() - t:.2f} s")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cl, Client(cl) as client:
        t = time.perf_counter()
        d = c.screen(net, strat, client=client)
        print(f"dask total {time.perf_counter() - t:.2f} s, {d.batches} batches, identical "
              f"{d.results_csv == local.results_csv and d.summary == local.summary} ({ld()})")
        t = time.perf_counter()
        plan = _core.screen_plan(net, None, 2.5, 0, 16, None)
        rows = [plan.rows(i) for i in range(len(plan))]
        print(f"  plan {time.perf_counter() - t:.2f} s, {len(plan)} batches, "
              f"{sum(map(len, rows)) / 1e6:.1f} MB rows")
        opts = dict(network_csv=net, threads=1)
        t = time.perf_counter()
        fut = [client.submit(_screen.screen_batch_task, r, strategies=strat,
                             client_version=_core.__version__, options=opts, pure=False)
               for r in rows]
        parts = client.gather(fut)
        print(f"  tasks+gather {time.perf_counter() - t:.2f} s, results "
              f"{sum(map(len, parts)) / 1e6:.1f} MB")
        t = time.perf_counter()
        plan.assemble(parts)
        print(f"  assemble {time.perf_counter() - t:.2f} s")
        t = time.perf_counter()
        _core.screen_batch(rows[0], strat, network_csv=net, threads=1)
        print(f"  one batch on the client, 1 thread: {time.perf_counter() - t:.2f} s ({ld()})")


if __name__ == "__main__":
    main()
