"""
``buoy-mooring-sim sweep``: design studies on Dask (docs/interface.md, "Sweeps").

What a user relies on: a sweep's rows are, run by run, the results of the same runs made
one by one with ``buoy-mooring-sim run`` (bit for bit: the same parameters, start and
output times, whichever worker makes them); a sweep interrupted with Ctrl-C leaves a
consistent table and resumes with the missing runs only, to the table of an uninterrupted
sweep; a failing grid point is recorded with its message while the others finish; the
same command runs on a scheduler and workers started as separate processes, as a user
starts them; bad input is one line, status 2 and nothing written.  The runs are short
(4 s of spectral_sea.yaml with 3 masses per line, a fraction of a second each); Hs 2.5 m
makes one segment go slack and snap, so the snap columns are checked on a real snap.
"""
import contextlib
import math
import os
from pathlib import Path
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

import buoy_mooring_ros
from buoy_mooring_ros.offline import cli
from buoy_mooring_ros.offline import progress
from buoy_mooring_ros.offline import series
from buoy_mooring_ros.offline import sweep_plot
from buoy_mooring_ros.offline import sweep_runs
from buoy_mooring_ros.offline import sweep_table

Client = pytest.importorskip('distributed').Client
pytest.importorskip('pyarrow')

pytestmark = [pytest.mark.simulation, pytest.mark.usefixtures('compiled_model')]

PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'spectral_sea.yaml'
SMALL = ['--set', 'line.a1.masses=3', '--set', 'line.a2.masses=3', '--set',
         'line.a3.masses=3', '--set', 'waves.ramp_time=1.0']
DURATION = 4.0
SWEEP = ['sweep', str(PARAMS), '--grid', 'waves.spectrum.hs=1.0,2.5', '--seeds', '3',
         '--duration', str(DURATION), '--quiet', *SMALL]
"""2 grid points times 3 seeds: 6 runs."""
RUNS = 6
PACKAGE_PATH = str(Path(buoy_mooring_ros.__file__).resolve().parents[1])
"""Where the tested package is imported from: the workers started here import it too."""
TIMEOUT = 120.0


def same(a, b) -> bool:
    """Return whether two cells are equal, NaN equal to NaN."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def without_wall_time(rows) -> list:
    """Return the rows without their wall time (which no two sweeps share)."""
    return [{k: v for k, v in row.items() if k != 'wall_time'} for row in rows]


def assert_same_rows(found, expected) -> None:
    """Assert two lists of rows are equal cell by cell (NaN equal), naming the first miss."""
    assert len(found) == len(expected)
    for row, reference in zip(found, expected):
        assert row.keys() == reference.keys()
        wrong = [(k, row[k], reference[k]) for k in row if not same(row[k], reference[k])]
        assert wrong == [], f'run {row["run_id"]}: (column, found, expected) {wrong[:3]}'


@pytest.fixture(scope='module')
def reference_dir(tmp_path_factory) -> Path:
    """Return DIR of the sweep made uninterrupted on a local cluster of 2 workers."""
    out = tmp_path_factory.mktemp('sweep') / 'reference'
    assert cli.main([*SWEEP, '--workers', '2', '--out', str(out), '--csv-runs', '--plot']) == 0
    return out


@pytest.fixture(scope='module')
def reference(reference_dir) -> list:
    """Return the runs table of the uninterrupted sweep."""
    return sweep_table.read_runs(reference_dir)


def expected_row(row: dict, tmp_path: Path, capsys) -> dict:
    """
    Return the result columns of ``row``'s run made by ``buoy-mooring-sim run``.

    In-process (``cli.main``), with the row's Hs and seed as ``--set``; the statistics
    from the run's CSV (the buoy-end tension column ``lines.<l>.tensions.0``, the buoy's
    position) and its ``--events`` file (the snaps).
    """
    csv_path, events_path = tmp_path / f'{row["run_id"]}.csv', tmp_path / 'events.csv'
    status = cli.main(['run', str(PARAMS), '--duration', str(DURATION), '--quiet', *SMALL,
                       '--set', f'waves.spectrum.hs={row["waves.spectrum.hs"]!r}',
                       '--set', f'waves.spectrum.seed={row["seed"]}',
                       '--csv', str(csv_path), '--events', str(events_path)])
    capsys.readouterr()
    assert status == 0
    names, values = series.read_csv(csv_path)
    column = {name: values[:, i] for i, name in enumerate(names)}
    events = events_path.read_text().splitlines()[1:]
    expected = {}
    for line in ('a1', 'a2', 'a3'):
        tension = column[f'lines.{line}.tensions.0']
        snaps = [float(e.split(',')[4]) for e in events
                 if e.split(',')[1] == line and e.split(',')[3] == 'snap']
        expected.update({f'lines.{line}.tension_max': float(tension.max()),
                         f'lines.{line}.tension_mean': float(tension.mean()),
                         f'lines.{line}.tension_std': float(tension.std()),
                         f'lines.{line}.snaps': len(snaps),
                         f'lines.{line}.snap_max': max(snaps) if snaps else math.nan})
    position = np.stack([column[f'buoy.position.{i}'] for i in range(3)], axis=1)
    expected['buoy.excursion_max'] = float(np.linalg.norm(position - position[0], axis=1).max())
    return expected


def test_a_sweep_on_two_workers_gives_run_by_run_the_results_of_run(reference, reference_dir,
                                                                    tmp_path, capsys):
    assert [row['status'] for row in reference] == ['ok'] * RUNS
    assert [(row['waves.spectrum.hs'], row['seed']) for row in reference] == [
        (hs, seed) for hs in (1.0, 2.5) for seed in (1, 2, 3)]
    assert sum(row['lines.a1.snaps'] + row['lines.a2.snaps'] + row['lines.a3.snaps']
               for row in reference) > 0, 'no snap: the snap columns would go unchecked'
    for row in reference:
        expected = expected_row(row, tmp_path, capsys)
        found = {k: row[k] for k in expected}
        # Bit-identical: the same floats, not close ones (same runs, same arithmetic).
        assert_same_rows([found], [expected])
        # --csv-runs: the worker's CSV of the run is the file of `run --csv`, byte for byte.
        assert (reference_dir / 'csv' / f'{row["run_id"]}.csv').read_bytes() == (
            tmp_path / f'{row["run_id"]}.csv').read_bytes()


def wait_for_rows(out: Path, process: subprocess.Popen) -> list:
    """Return the runs table of a running sweep once it has a row (its file is atomic)."""
    deadline = time.monotonic() + TIMEOUT
    while time.monotonic() < deadline:
        if (out / 'runs.parquet').exists():
            return sweep_table.read_runs(out)
        assert process.poll() is None, process.communicate()
        time.sleep(0.02)
    raise AssertionError('no row in the table within the timeout')


def test_an_interrupted_sweep_resumes_with_the_missing_runs_to_the_same_table(
        reference, tmp_path):
    out = tmp_path / 'interrupted'
    process = subprocess.Popen(
        [sys.executable, '-m', 'buoy_mooring_ros.offline.cli', *SWEEP, '--workers', '1',
         '--out', str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, 'PYTHONPATH': PACKAGE_PATH}, start_new_session=True)
    first = wait_for_rows(out, process)
    os.killpg(process.pid, signal.SIGINT)   # as Ctrl-C: the sweep and its workers
    _, stderr = process.communicate(timeout=TIMEOUT)
    assert process.returncode == cli.EXIT_INTERRUPTED, stderr
    assert 'Traceback' not in stderr, stderr
    kept = sweep_table.read_runs(out)
    assert len(first) <= len(kept) < RUNS, 'the sweep ended before the interrupt'
    by_id = {row['run_id']: row for row in reference}
    assert_same_rows(without_wall_time(kept), without_wall_time(by_id[r['run_id']]
                                                                for r in kept))

    assert cli.main([*SWEEP, '--workers', '2', '--out', str(out)]) == 0
    resumed = sweep_table.read_runs(out)
    assert_same_rows(without_wall_time(resumed), without_wall_time(reference))
    # The runs of the interrupted sweep were not made again: their wall times are kept.
    walls = {row['run_id']: row['wall_time'] for row in resumed}
    assert [walls[row['run_id']] for row in kept] == [row['wall_time'] for row in kept]


def start(command: list) -> subprocess.Popen:
    """Start a dask command line as a user would (module form of ``dask scheduler``...)."""
    return subprocess.Popen([sys.executable, '-m', *command], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True,
                            env={**os.environ, 'PYTHONPATH': PACKAGE_PATH})


@pytest.fixture
def scheduler_and_worker():
    """Yield the address of a dask scheduler with one worker, each its own process."""
    scheduler = start(['distributed.cli.dask_scheduler', '--host', '127.0.0.1', '--port',
                       '0', '--no-dashboard'])
    processes = [scheduler]
    try:
        address = ''
        for line in scheduler.stderr:
            if 'Scheduler at:' in line:
                address = line.split('Scheduler at:')[1].strip()
                break
        assert address, 'the scheduler said no address'
        processes.append(start(['distributed.cli.dask_worker', address, '--nthreads', '1',
                                '--nworkers', '1', '--no-dashboard']))
        yield address
    finally:
        with contextlib.suppress(Exception):   # quicker than a signal to each
            Client(address, timeout=5.0).shutdown()
        for process in reversed(processes):
            try:
                process.wait(timeout=30.0)
            except subprocess.TimeoutExpired:
                process.kill()


def test_a_failing_grid_point_is_recorded_on_a_separately_started_cluster(
        scheduler_and_worker, tmp_path, capsys):
    out = tmp_path / 'cluster'
    # 100 N is below the start tension of line a1 (about 800 N): with on_break hold,
    # ERROR and hold at once (a line that parts there instead: test_parting.py).
    status = cli.main(['sweep', str(PARAMS), '--grid', 'line.a1.breaking_load=0,100,0.0',
                       '--duration', '1', '--scheduler', scheduler_and_worker, '--out',
                       str(out), *SMALL, '--set', 'line.a1.on_break=hold'])
    assert status == cli.EXIT_FAILED
    assert '3 runs in' in capsys.readouterr().err
    rows = sweep_table.read_runs(out)
    assert [row['status'] for row in rows] == ['ok', 'failed', 'ok']
    assert rows[1]['message'].startswith('state out of bounds at t = 0 s: line a1: tension')
    assert 'breaking load 100 N' in rows[1]['message'] and '\n' not in rows[1]['message']
    assert rows[1]['lines.a1.tension_max'] is None and rows[0]['lines.a1.tension_max'] > 0
    summary = sweep_table.read_table(out, sweep_table.SUMMARY)
    assert [(r['runs'], r['failed']) for r in summary] == [(1, 0), (0, 1), (1, 0)]


def free_port() -> int:
    """Return a TCP port of localhost that nothing listens on (bound, then released)."""
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


BAD = {
    'unknown key': (['--grid', 'waves.spectrum.hx=1,2'], 'waves.spectrum.hx: unknown'),
    'refused value': (['--grid', 'waves.spectrum.hs=1,-2'], 'waves.spectrum.hs: must be >= 0'),
    'empty grid': (['--grid', 'waves.spectrum.hs='], '--grid: waves.spectrum.hs: empty value'),
    'no values': (['--grid', 'waves.spectrum.hs'], '--grid: expected KEY=V1,V2,...'),
    'seeds': (['--seeds', '0'], '--seeds: must be at least 1'),
    'unreachable scheduler': (['--scheduler', 'tcp://127.0.0.1:{port}'], '--scheduler: cannot '
                              'reach tcp://127.0.0.1:{port}'),
}


@pytest.mark.parametrize('case', BAD)
def test_bad_input_is_one_line_naming_it_status_2_and_nothing_written(case, tmp_path,
                                                                      monkeypatch, capsys):
    from buoy_mooring_ros.offline import sweep

    monkeypatch.setattr(sweep, 'CONNECT_TIMEOUT', 1.0)   # s: the refusal is immediate
    port = free_port()
    options, message = BAD[case]
    out = tmp_path / 'out'
    status = cli.main(['sweep', str(PARAMS), '--duration', '1', '--out', str(out),
                       *[o.format(port=port) for o in options]])
    lines = capsys.readouterr().err.splitlines()
    assert status == cli.EXIT_USAGE
    assert len(lines) == 1 and lines[0].startswith(message.format(port=port)), lines
    assert not out.exists()


def test_a_directory_of_another_sweep_is_refused(reference, tmp_path, capsys):
    out = tmp_path / 'other'
    out.mkdir()
    sweep_table.write(out, sweep_table.RUNS, list(reference[0]), reference)
    before = (out / 'runs.csv').read_bytes()
    status = cli.main([*SWEEP[:4], '--duration', '1', '--out', str(out)])
    assert status == cli.EXIT_USAGE
    assert capsys.readouterr().err.startswith(f'--out: {out} holds {RUNS} runs that are not')
    assert (out / 'runs.csv').read_bytes() == before


def test_the_figure_has_one_curve_of_the_seeds_maxima_against_hs(reference, reference_dir):
    assert (reference_dir / 'max_tension.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    curves = sweep_plot.curves(reference, ['waves.spectrum.hs'], ['a1', 'a2', 'a3'])
    assert list(curves) == [()]
    assert {hs: len(peaks) for hs, peaks in curves[()].items()} == {1.0: 3, 2.5: 3}
    assert curves[()][1.0][0] == max(reference[0][f'lines.{n}.tension_max']
                                     for n in ('a1', 'a2', 'a3'))


def test_grid_values_split_at_the_commas_outside_brackets_and_quotes():
    assert sweep_runs.parse_grid(['current=[0,0.1,0],[0.1,0,0]', "theory='a,b',airy"]) == [
        ('current', [[0, 0.1, 0], [0.1, 0, 0]]), ('theory', ['a,b', 'airy'])]


def test_the_most_probable_maximum_is_the_mode_of_the_fitted_gumbel():
    from scipy import stats

    maxima = stats.gumbel_r.rvs(loc=1000.0, scale=50.0, size=2000,
                                random_state=np.random.default_rng(7))
    # The ML estimate of the location has the standard deviation 1.053 beta / sqrt(n)
    # (Fisher information of the Gumbel): 1.18 N here; 5 of them is a 1e-6 false alarm.
    assert abs(sweep_table.most_probable_maximum(maxima) - 1000.0) < 5 * 1.053 * 50.0 / math.sqrt(
        2000)
    assert math.isnan(sweep_table.most_probable_maximum(maxima[:2]))


def test_the_progress_line_counts_runs_done_left_and_failed():
    bar = progress.RunsProgress(10, done=4)
    bar.failed = 1
    # 2 runs done in this session in 20 s: 10 s a run, 4 left, 40 s.
    assert bar.line(6, 20.0) == ('runs 6/10 [############........]  60%  failed 1  '
                                 'wall 20.0 s  left 40 s')
