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
    def ld(): return "load %.2f" % os.getloadavg()[0]
    t = time.perf_counter(); local = c.screen(net, strat); t_local = time.perf_counter() - t
    print(f"in process total {t_local:.2f} s ({ld()})")
    t = time.perf_counter(); text = _core.screen_network_local(net, strat, None, None, 100.0, None, 2.5, None, None, None, False, None); print(f"  native screen_network_local {time.perf_counter()-t:.2f} s, json {len(text)/1e6:.1f} MB")
    t = time.perf_counter(); _screen._result(text, 1, False); print(f"  _result (python rows) {time.perf_counter()-t:.2f} s")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cl, Client(cl) as client:
        t0 = time.perf_counter(); d = c.screen(net, strat, client=client); t_dask = time.perf_counter() - t0
        print(f"dask total {t_dask:.2f} s ratio {t_local/t_dask:.2f} identical {d.results_csv == local.results_csv} ({ld()})")
        t = time.perf_counter(); batches = _core.screen_plan(net, None, 2.5, 0, 8, None); tp = time.perf_counter() - t
        print(f"  plan {tp:.2f} s, {len(batches)} batches, {sum(map(len, batches))/1e6:.1f} MB rows")
        opts = dict(types=None, initial_amplitude_um=None, limit_amplitude_um=100.0, grind_cost_per_m=None, node_step_kmh=2.5, threads=1, cache_dir=None, store_dir=None, network_csv=net, data_root=None)
        t = time.perf_counter()
        fut = client.map(_screen.screen_batch_task, batches, strategies=strat, client_version=_core.__version__, options=opts, pure=False)
        parts = client.gather(fut); tt = time.perf_counter() - t
        print(f"  tasks+gather {tt:.2f} s, results {sum(map(len, parts))/1e6:.1f} MB")
        t = time.perf_counter(); text = _core.screen_assemble(net, list(parts), None, None); print(f"  assemble {time.perf_counter()-t:.2f} s")
        t = time.perf_counter(); one = _core.screen_batch(batches[0], strat, None, None, 100.0, None, 2.5, 1, None, None, net, None); t1 = time.perf_counter()-t
        print(f"  one batch on the client, 1 thread: {t1:.2f} s ({ld()})")

if __name__ == '__main__':
    main()
