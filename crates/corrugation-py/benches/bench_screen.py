"""Measurements of issue 16 §4 (not a test: prints figures for the report).

1. A 1,000-site synthetic network (``generate-network --sites 1000 --seed 7``,
   default 2 % physical sites) screened by the CLI and through Dask (LocalCluster,
   2 worker processes): are the results identical (results.csv text, and the rows)?
2. Physically based sites (``PHYSICAL_SITES``, default 20) on distinct curves
   (each its own configuration, hence its own batch; with ``PHYSICAL_GENERATED=1``
   ``generate-network --physical-fraction 1`` instead, whose sites share three
   curves, so three tasks), baseline only, Dask LocalCluster with 2 worker processes against 1 (one thread
   each, so one core per worker), alternated ``PHYSICAL_REPS`` times (default 2):
   wall time, each worker's CPU time, speed-up of the medians.
3. Analytic throughput of the CLI's ``screen`` on a large analytic network
   (site-strategies per second, wall time of the whole command incl. reading the
   site files and writing the outputs).
4. Issue 21: 100,000 analytic sites x 4 strategies in process (rayon, every
   core) against Dask LocalCluster (2 workers, 1 thread each, default batches):
   identical results, throughput ratio (the whole call: planning on the client,
   tasks, merge). The cluster is started before the clock; the two are run
   alternately ``DASK_REPS`` times (default 3) and the medians compared; CPU
   time of the client and of each worker beside the wall time.

Usage: python bench_screen.py [WORKDIR]  (CORRUGATION_BIN: the release binary).
The machine's load average is printed beside every timing.
"""

import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import corrugation as c

ROOT = Path(__file__).resolve().parents[3]
BIN = os.environ.get("CORRUGATION_BIN", str(ROOT / "target" / "release" / "corrugation"))


def load():
    return "load average %.2f %.2f %.2f" % os.getloadavg()


def median(xs):
    return statistics.median(xs)


def cpu_self():
    """CPU time (user + system, s) of this process so far."""
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def timed_dask(client, net, strat):
    """A Dask screen: wall time, CPU seconds of each worker process and (last) of
    this client process, and the result."""
    before = client.run(cpu_self)
    cpu0, t = cpu_self(), time.perf_counter()
    r = c.screen(net, strat, client=client)
    wall = time.perf_counter() - t
    client_cpu = cpu_self() - cpu0
    after = client.run(cpu_self)
    return wall, [after[w] - before[w] for w in sorted(after)] + [client_cpu], r


def run(*args):
    t = time.perf_counter()
    subprocess.run([BIN, *map(str, args)], check=True, capture_output=True)
    return time.perf_counter() - t


def physical_network(path, n):
    """n physical sites on distinct curves (radius 240 + 20 k m, cant 50 mm): each
    its own configuration, hence its own task."""
    lines = ["site_id,radius_m,cant_mm,length_m,wheelset_passes_per_year,mean_kmh,sd_kmh,"
             "track_type,vehicle_type,site_file"]
    for k in range(n):
        lines.append(f"P{k:02d},{240 + 20 * k},50,200,300000,55,4,appendix_b,appendix_b,")
    path.write_text("\n".join(lines) + "\n")


def main():
    from dask.distributed import Client, LocalCluster

    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/corrugation-bench-screen")
    work.mkdir(parents=True, exist_ok=True)
    what = set(sys.argv[2].split(",")) if len(sys.argv) > 2 else {"1", "2", "3", "4"}

    if "1" in what:
        print("== 1. 1,000-site network: CLI against Dask (2 workers)")
        run("generate-network", "--sites", 1000, "--seed", 7, "--out", work / "net1000")
        net, strat = work / "net1000" / "network.csv", work / "net1000" / "strategies.toml"
        cli_out = work / "cli1000"
        if cli_out.exists():
            subprocess.run(["rm", "-rf", str(cli_out)], check=True)
        print(f"   {load()}")
        t = run("screen", net, "--strategies", strat, "--out", cli_out, "--quiet")
        print(f"   CLI: {t:.1f} s   ({load()})")
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=":0") as cl, Client(cl) as client:
            t = time.perf_counter()
            r = c.screen(net, strat, client=client)
            t = time.perf_counter() - t
        cli_text = (cli_out / "results.csv").read_text()
        print(f"   Dask 2 workers: {t:.1f} s, {r.batches} batches   ({load()})")
        print(f"   rows {len(r.rows)}, errors {len(r.errors)}, physical rows "
              f"{sum(x['model'] == 'physical' for x in r.rows)}; results.csv identical: "
              f"{r.results_csv == cli_text}; errors.csv identical: "
              f"{r.errors_csv == (cli_out / 'errors.csv').read_text()}")

    if "2" in what:
        n = int(os.environ.get("PHYSICAL_SITES", "20"))
        reps = int(os.environ.get("PHYSICAL_REPS", "2"))
        print(f"== 2. {n} physical sites, Dask 1 worker against 2, alternated")
        if os.environ.get("PHYSICAL_GENERATED"):
            net_dir = work / f"physical{n}"
            if not (net_dir / "network.csv").is_file():
                run("generate-network", "--sites", n, "--seed", 5, "--physical-fraction", 1,
                    "--out", net_dir)
            net = net_dir / "network.csv"
        else:
            net = work / f"physical-distinct{n}.csv"
            physical_network(net, n)
        with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                          dashboard_address=":0") as c1, Client(c1) as one, \
                LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                             dashboard_address=":0") as c2, Client(c2) as two:
            times, results = {1: [], 2: []}, set()
            for _ in range(reps):
                for workers, client in ((1, one), (2, two)):
                    wall, cpu, r = timed_dask(client, net, None)
                    times[workers].append(wall)
                    results.add(r.results_csv)
                    print(f"   {workers} worker(s): {wall:.1f} s, {r.batches} batches, "
                          f"{r.physical_nodes_computed} nodes, worker CPU "
                          f"{' + '.join(f'{x:.1f}' for x in cpu[:-1])} s, client "
                          f"{cpu[-1]:.1f} s   ({load()})")
        m1, m2 = median(times[1]), median(times[2])
        print(f"   speed-up 2 vs 1 (medians of {reps}): {m1 / m2:.2f}; identical results: "
              f"{len(results) == 1}")

    if "3" in what:
        sites = int(os.environ.get("ANALYTIC_SITES", "20000"))
        print(f"== 3. CLI screen of {sites} analytic sites x 4 strategies")
        run("generate-network", "--sites", sites, "--seed", 1, "--physical-fraction", 0,
            "--out", work / "analytic")
        out = work / "analytic-out"
        subprocess.run(["rm", "-rf", str(out)], check=True)
        print(f"   {load()}")
        net = work / "analytic" / "network.csv"
        strat = work / "analytic" / "strategies.toml"
        t = run("screen", net, "--strategies", strat, "--out", out, "--quiet")
        print(f"   CLI (fresh, writes {sites} site files): {t:.2f} s, "
              f"{sites * 4 / t:.0f} site-strategies/s   ({load()})")
        t = time.perf_counter()
        c.screen(net, strat)
        t = time.perf_counter() - t
        print(f"   Python in process, no store: {t:.2f} s, {sites * 4 / t:.0f} "
              f"site-strategies/s   ({load()})")

    if "4" in what:
        sites = int(os.environ.get("DASK_SITES", "100000"))
        print(f"== 4. {sites} analytic sites x 4 strategies: in process against Dask 2x1")
        net_dir = work / f"analytic{sites}"
        if not (net_dir / "network.csv").is_file():
            run("generate-network", "--sites", sites, "--seed", 1, "--physical-fraction", 0,
                "--out", net_dir)
        net, strat = net_dir / "network.csv", net_dir / "strategies.toml"
        c.screen(net, strat)  # warm the page cache: both runs read the same files
        reps = int(os.environ.get("DASK_REPS", "3"))
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=":0") as cl, Client(cl) as client:
            # Alternated, so that a change in the machine's load hits both alike.
            t_local, t_dask, same = [], [], True
            for _ in range(reps):
                cpu0, t = cpu_self(), time.perf_counter()
                local = c.screen(net, strat)
                t_local.append(time.perf_counter() - t)
                print(f"   in process: {t_local[-1]:.2f} s, CPU {cpu_self() - cpu0:.1f} s, "
                      f"{sites * 4 / t_local[-1]:.0f} site-strategies/s   ({load()})")
                wall, cpu, dist = timed_dask(client, net, strat)
                t_dask.append(wall)
                print(f"   Dask 2x1: {wall:.2f} s, CPU client {cpu[-1]:.1f} s + workers "
                      f"{' + '.join(f'{x:.1f}' for x in cpu[:-1])} s, "
                      f"{sites * 4 / wall:.0f} site-strategies/s, {dist.batches} batches   "
                      f"({load()})")
                same = same and dist.results_csv == local.results_csv \
                    and dist.errors_csv == local.errors_csv and dist.summary == local.summary
        ratio = median(t_local) / median(t_dask)
        print(f"   Dask / in-process throughput (medians of {reps}): {ratio:.2f}; "
              f"identical results (results.csv, errors.csv, results.json): {same}")


if __name__ == "__main__":
    main()
