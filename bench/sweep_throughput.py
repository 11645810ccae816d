"""
Throughput of ``buoy-mooring-sim sweep`` on a local Dask cluster against the serial loop.

``--runs`` runs (default 16: seeds 1..16) of ``--duration`` simulated seconds (default 60)
of config/spectral_sea.yaml, made twice:

* serially in this process, one :func:`sweep_runs.execute` after the other, after one
  warm-up (the kernels loaded), as a shell loop over ``buoy-mooring-sim run`` would make
  them without its start-ups;
* on a :class:`distributed.LocalCluster` of ``--workers`` single-threaded worker
  processes with the sweep's warm-up plugin, as ``sweep`` sends them.

Printed: the machine's load average before and after (the numbers mean little on a busy
machine); the serial wall time; the cluster's start-up (workers and warm-up) and the
sweep's wall time from the first submission to the last result; the throughput ratio
(serial wall / sweep wall, without the start-up, and with it); the per-run overhead,
(workers x sweep wall - sum of the runs' own wall times) / runs, the worker time spent
outside the runs (scheduling, transfer, collection, the idle tail), also as a share of
the mean serial run, and of it the mean gap between two runs of a worker (dispatch and
collection of results, from the runs' start and end times in the workers) and the idle
tail at the end of the sweep; its decomposition: the workers' busy share, sum of run wall times /
(workers x sweep wall), and the slowdown of a run in the sweep against the serial one
(mean run wall times; 1 when the workers have a free core each, 2 when they share one),
throughput ratio = workers x busy share / slowdown; and whether the two loops gave the
same rows (bit for bit).

Run from the repository root: ``python bench/sweep_throughput.py`` (``--help``).
"""
import argparse
import logging
import math
import os
from pathlib import Path
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from distributed import as_completed  # noqa: E402
from distributed import Client  # noqa: E402
from distributed import LocalCluster  # noqa: E402

from buoy_mooring_ros.offline import sweep  # noqa: E402
from buoy_mooring_ros.offline import sweep_runs  # noqa: E402

PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'spectral_sea.yaml'


def same(a: dict, b: dict) -> bool:
    """Return whether two result rows agree bit for bit but their wall time (NaN = NaN)."""
    keys = set(a) - {'wall_time'}
    return keys == set(b) - {'wall_time'} and all(
        a[k] == b[k] or (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k]))
        for k in keys)


def serial(specs) -> tuple:
    """Return (wall time (s), rows) of the runs one after the other in this process."""
    sweep_runs.warm_up(dict(specs[0].params))
    start = time.perf_counter()
    rows = [sweep_runs.execute(spec) for spec in specs]
    return time.perf_counter() - start, rows


def timed(spec) -> tuple:
    """Make one run in a worker; return (worker, start, end (s, time.time), its row)."""
    from distributed import get_worker

    start = time.time()
    row = sweep_runs.execute(spec)
    return get_worker().address, start, time.time(), row


def gaps(spans, first: float, last: float) -> tuple:
    """
    Return (mean idle time between two runs of a worker, mean idle tail of a worker) (s).

    ``spans``: (worker, start, end) of every run; ``first``, ``last``: the first
    submission and the last result (time.time).  The gaps are dispatch and collection;
    the tail is the end of the sweep, where a worker has no run left to take.
    """
    by_worker = {}
    for worker, start, end in sorted(spans, key=lambda s: s[1]):
        by_worker.setdefault(worker, []).append((start, end))
    between, tails = [], []
    for runs in by_worker.values():
        between += [b[0] - a[1] for a, b in zip(runs, runs[1:])]
        between.append(runs[0][0] - first)
        tails.append(last - runs[-1][1])
    return sum(between) / len(between), sum(tails) / len(tails)


def parallel(specs, workers: int) -> tuple:
    """Return (start-up, sweep wall, rows, gap, tail) of the runs on a local cluster (s)."""
    start = time.perf_counter()
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        client.register_plugin(sweep.WarmUp(dict(specs[0].params)), name=sweep.PLUGIN)
        ready, first = time.perf_counter(), time.time()
        futures = {client.submit(timed, spec, pure=False): index
                   for index, spec in enumerate(specs)}
        rows, spans = [None] * len(specs), []
        for future in as_completed(futures):
            worker, begin, finish, rows[futures[future]] = future.result()
            spans.append((worker, begin, finish))
        end, last = time.perf_counter(), time.time()
    return (ready - start, end - ready, rows) + gaps(spans, first, last)


def main() -> int:
    """Run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--runs', type=int, default=16, help='runs (seeds 1..N)')
    parser.add_argument('--duration', type=float, default=60.0, help='simulated s per run')
    parser.add_argument('--workers', type=int, default=2, help='worker processes')
    args = parser.parse_args()
    print(f'load average before: {os.getloadavg()}, cores: {os.cpu_count()}')
    specs = sweep_runs.plan(PARAMS, {}, [], args.runs, args.duration, 0.1)
    serial_wall, serial_rows = serial(specs)
    print(f'serial: {args.runs} runs of {args.duration:g} s in {serial_wall:.1f} s '
          f'({serial_wall / args.runs:.2f} s per run)')
    startup, sweep_wall, rows, gap, tail = parallel(specs, args.workers)
    busy = sum(row['wall_time'] for row in rows)
    overhead = (args.workers * sweep_wall - busy) / args.runs
    print(f'sweep on {args.workers} workers: start-up {startup:.1f} s, runs {sweep_wall:.1f} s '
          f'(sum of run wall times {busy:.1f} s)')
    print(f'throughput ratio: {serial_wall / sweep_wall:.2f}x without the start-up, '
          f'{serial_wall / (startup + sweep_wall):.2f}x with it')
    print(f'per-run overhead: {overhead:.2f} s = {100 * overhead / (serial_wall / args.runs):.1f}'
          f' % of a serial run')
    print(f'of which: {gap * 1000:.0f} ms between two runs of a worker (dispatch and '
          f'collection, {100 * gap / (serial_wall / args.runs):.2f} % of a serial run), '
          f'{tail:.2f} s idle tail per worker')
    busy_share = busy / (args.workers * sweep_wall)
    slowdown = (busy / args.runs) / (serial_wall / args.runs)
    print(f'busy share of the workers: {100 * busy_share:.1f} %; slowdown of a run in the '
          f'sweep: {slowdown:.2f}x; with free cores (slowdown 1) the ratio would be '
          f'{args.workers * busy_share:.2f}x')
    print(f'rows identical: {all(same(a, b) for a, b in zip(rows, serial_rows))}; '
          f'failed runs: {sum(row["status"] != "ok" for row in rows)}')
    print(f'load average after: {os.getloadavg()}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
