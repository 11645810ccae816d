"""
The offline command ``buoy-mooring-sim``, run as a subprocess on the paper's cases.

What a user relies on (docs/interface.md, "The offline command"): the JSON snapshot
and CSV layout (names, order, world frame, SI), the §10.1 equilibrium against Irvine's
elastic catenary, the PNG figure, the one-line messages with exit status 2, ``compare``,
and a run interrupted with SIGINT that still writes what it computed.  The runs are kept
short (fractions of a second of simulated time, few masses through ``--set``).
"""
import csv
import io
import json
import math
import os
from pathlib import Path
import signal
import struct
import subprocess
import sys
import time

import numpy as np
import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import catenary
from buoy_mooring_ros.offline import plots
from buoy_mooring_ros.offline import progress
from buoy_mooring_ros.testing import offline_command
from buoy_mooring_ros.testing import venv_executable

pytestmark = [pytest.mark.simulation, pytest.mark.usefixtures('compiled_model')]

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / 'config'
SCRIPT = venv_executable('buoy-mooring-sim')
TIMEOUT = 120.0
PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'
BUOY_KEYS = ('position', 'orientation', 'velocity', 'angular_velocity')


def sim(*args, cwd=None) -> subprocess.CompletedProcess:
    """Run buoy-mooring-sim with ``args`` and return the finished process (text output)."""
    return subprocess.run(offline_command() + [str(a) for a in args], capture_output=True,
                          text=True, timeout=TIMEOUT, cwd=cwd)


def expected_columns(lines: dict) -> list:
    """Return the CSV columns of the contract for ``lines``: name -> number of masses."""
    names = ['t'] + [f'buoy.{key}.{i}' for key in BUOY_KEYS
                     for i in range(4 if key == 'orientation' else 3)]
    for line, masses in lines.items():
        names += [f'lines.{line}.nodes.{k}.{j}' for k in range(masses + 2) for j in range(3)]
        names += [f'lines.{line}.tensions.{k}' for k in range(masses + 1)]
    return names + ['sea.elevation']


def read_csv(path: Path) -> tuple:
    """Return (header, values (rows, columns)) of a CSV file."""
    with open(path, newline='') as stream:
        rows = list(csv.reader(stream))
    return rows[0], np.array(rows[1:], dtype=float)


def png_size(path: Path) -> tuple:
    """Return (width, height) in pixels from the IHDR chunk of a PNG file."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, f'{path} is not a PNG file: starts with {data[:8]!r}'
    assert data[12:16] == b'IHDR'
    return struct.unpack('>II', data[16:24])


def check_close(quantity: str, computed, expected, rtol: float) -> None:
    """Assert computed == expected within rtol, printing quantity, expected and computed."""
    computed, expected = np.asarray(computed, float), np.asarray(expected, float)
    error = np.max(np.abs(computed - expected) / np.abs(expected))
    assert error <= rtol, (f'{quantity}: expected {expected}, computed {computed}, '
                           f'largest relative error {error:.3g} > {rtol:g}')


def test_installed_console_script_prints_help():
    if not SCRIPT.exists():
        pytest.skip(f'{SCRIPT} is not installed (run `make test`)')
    done = subprocess.run([str(SCRIPT), '--help'], capture_output=True, text=True,
                          timeout=TIMEOUT)
    assert done.returncode == 0, done.stderr
    for word in ('equilibrium', 'run', 'compare'):
        assert word in done.stdout


@pytest.mark.parametrize('masses', [10, 20])
def test_equilibrium_of_10_1_matches_irvine_tensions_at_segment_midpoints(masses):
    done = sim('equilibrium', CONFIG / 'paper_10_1_catenary.yaml',
               '--set', f'line.a1.masses={masses}')
    assert done.returncode == 0, done.stderr
    snapshot = json.loads(done.stdout)
    assert list(snapshot) == ['t', 'buoy', 'lines', 'mooring', 'afloat', 'solve']
    # Newton's method converges from the catenaries: no dynamics, a residual within the
    # solve's tolerance of 1e-6 of its force scale (the net buoyancy, 9.2 kN: 9e-3 N)
    assert snapshot['solve']['relaxed'] == 0.0
    assert 0.0 <= snapshot['solve']['residual'] <= 9e-3
    assert list(snapshot['buoy']) == list(BUOY_KEYS)
    nodes = np.array(snapshot['lines']['a1']['nodes'])
    tensions = np.array(snapshot['lines']['a1']['tensions'])
    assert nodes.shape == (masses + 2, 3) and tensions.shape == (masses + 1,)
    # World frame: P_0 at G (attachment at the centre), P_{n+1} at the anchor O.
    np.testing.assert_allclose(nodes[0], snapshot['buoy']['position'], atol=1e-9)
    np.testing.assert_allclose(nodes[-1], [0.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(snapshot['buoy']['velocity'], 0.0, atol=1e-12)
    # §10.1: H = 1000 N (10.6), V = |(M0 - rho_f V0) g| (10.7); w and EA of the line.
    rho, g, length = 1025.0, 9.81, 13.0
    volume = 4.0 / 3.0 * math.pi
    v_top = abs((3351.032 - rho * volume) * g)
    w = catenary.submerged_weight_per_length(50.0, 0.035, rho, g)
    ea = 1.0e7 * math.pi * 0.035**2 / 4.0
    segment = length / (masses + 1)
    s_mid = length - (np.arange(masses + 1) + 0.5) * segment   # from the anchor; 0: buoy
    check_close('segment tensions (N), index 0 at the buoy', tensions,
                catenary.tension(s_mid, 1000.0, v_top, length, w), 1e-4)
    a, b = catenary.span(1000.0, v_top, length, ea, w)
    check_close('buoy position (x, z) (m)', np.array(snapshot['buoy']['position'])[[0, 2]],
                [a, b], 1e-3)
    # The mooring wrench balances the buoy at rest: the 1000 N sideways pull and the net
    # buoyancy V (10.7), to the static solve's tolerance (1e-6 of the largest load); its
    # moment about G is zero (the line is attached at G).
    np.testing.assert_allclose(snapshot['mooring']['force'], [-1000.0, 0.0, -v_top],
                               rtol=0, atol=1e-6 * v_top)
    np.testing.assert_allclose(snapshot['mooring']['moment'], 0.0, atol=1e-9)


def test_run_writes_csv_and_json_of_the_contract(tmp_path):
    csv_path, json_path = tmp_path / 'run.csv', tmp_path / 'run.json'
    done = sim('run', CONFIG / 'paper_10_3_sphere_in_waves.yaml', '--duration', 0.5,
               '--output-step', 0.1, '--set', 'line.a1.masses=3', '--csv', csv_path,
               '--json', json_path)
    assert done.returncode == 0, done.stderr
    assert done.stderr == '', 'no progress bar when stderr is not a terminal'
    header, values = read_csv(csv_path)
    assert header == expected_columns({'a1': 3})
    np.testing.assert_allclose(values[:, 0], [0.0, 0.1, 0.2, 0.3, 0.4, 0.5], atol=1e-12)
    snapshots = json.loads(json_path.read_text())
    assert len(snapshots) == len(values)
    for row, snapshot in zip(values, snapshots):
        flat = [snapshot['t']] + [v for key in BUOY_KEYS for v in snapshot['buoy'][key]]
        line = snapshot['lines']['a1']
        flat += list(np.ravel(line['nodes'])) + line['tensions']
        np.testing.assert_array_equal(row[:-1], flat)   # the CSV adds sea.elevation
    assert json.loads(done.stdout) == snapshots[-1], 'stdout holds the final snapshot'
    column = {name: i for i, name in enumerate(header)}
    # World frame, SI: anchor at O, P_0 at G below the still-water level (z = 25 m),
    # unit quaternion, tension at the buoy near the sphere's net buoyancy in N.
    for j in range(3):
        np.testing.assert_allclose(values[:, column[f'lines.a1.nodes.4.{j}']], 0.0,
                                   atol=1e-12)
        np.testing.assert_allclose(values[:, column[f'lines.a1.nodes.0.{j}']],
                                   values[:, column[f'buoy.position.{j}']], atol=1e-9)
    assert np.all((values[:, column['buoy.position.2']] > 19.0)
                  & (values[:, column['buoy.position.2']] < 24.0))
    quaternion = values[:, [column[f'buoy.orientation.{i}'] for i in range(4)]]
    np.testing.assert_allclose(np.linalg.norm(quaternion, axis=1), 1.0, atol=1e-9)
    net_buoyancy = (1025.0 * 4.0 / 3.0 * math.pi * 0.75**3 - 1611.0) * 9.81
    check_close('tension at the buoy at t = 0 (N)', values[0, column['lines.a1.tensions.0']],
                net_buoyancy, 0.01)


def test_csv_columns_of_three_lines_in_the_order_of_the_file(tmp_path):
    csv_path = tmp_path / 'run.csv'
    masses = (('a1', 2), ('a2', 1), ('a3', 3))
    done = sim('run', CONFIG / 'paper_11_three_lines_in_waves.yaml', '--duration', 0.1,
               '--output-step', 0.05, '--csv', csv_path,
               *[f'--set=line.{name}.masses={n}' for name, n in masses])
    assert done.returncode == 0, done.stderr
    header, values = read_csv(csv_path)
    assert header == expected_columns({'a1': 2, 'a2': 1, 'a3': 3})
    assert values.shape == (3, len(header))
    anchors = {'a1': [12.0, 0.0, 0.0], 'a2': [-6.0, 10.392304845413264, 0.0],
               'a3': [-6.0, -10.392304845413264, 0.0]}
    column = {name: i for i, name in enumerate(header)}
    for name, n in masses:
        end = [column[f'lines.{name}.nodes.{n + 1}.{j}'] for j in range(3)]
        np.testing.assert_allclose(values[:, end], [anchors[name]] * 3, atol=1e-12)


@pytest.mark.parametrize('figure, size', [('auto', (800, 550)), ('overview', (1000, 660))])
def test_plot_is_a_png_of_sensible_size(tmp_path, figure, size):
    path = tmp_path / 'figure.png'
    done = sim('run', CONFIG / 'paper_10_1_catenary.yaml', '--duration', 0.2,
               '--set', 'initial_state=equilibrium', '--set', 'line.a1.masses=5',
               '--plot', path, '--figure', figure)
    assert done.returncode == 0, done.stderr
    assert png_size(path) == size
    assert 10_000 < path.stat().st_size < 300_000


def test_waves_set_on_the_command_line(tmp_path):
    calm = sim('run', CONFIG / 'paper_10_3_sphere_in_waves.yaml', '--duration', 0.5,
               '--set', 'line.a1.masses=2', '--set', 'waves.components=[]')
    wavy = sim('run', CONFIG / 'paper_10_3_sphere_in_waves.yaml', '--duration', 0.5,
               '--set', 'line.a1.masses=2', '--set', 'waves.components=[2.0, 5, 0, 0]')
    assert calm.returncode == 0 and wavy.returncode == 0, calm.stderr + wavy.stderr
    still = json.loads(calm.stdout)['buoy']['velocity']
    moving = json.loads(wavy.stdout)['buoy']['velocity']
    assert np.linalg.norm(still) < 1e-3 < np.linalg.norm(moving)


@pytest.mark.parametrize('args, message', [
    (['equilibrium', 'missing.yaml'],
     'missing.yaml: cannot read parameter file (No such file or directory)'),
    (['equilibrium', 'bad.yaml'], 'line.a1.length: must be > 0 (got -13)'),
    (['equilibrium', 'config/paper_10_1_catenary.yaml', '--set', 'line.a1.colour=red'],
     'line.a1.colour: unknown parameter'),
    (['equilibrium', 'config/paper_10_1_catenary.yaml', '--set', 'line.b7.masses=3'],
     'line.b7.masses: unknown line "b7" (lines: a1)'),
    (['equilibrium', 'config/paper_10_1_catenary.yaml', '--set', 'line.a1.masses=many'],
     "line.a1.masses: must be an integer (got 'many')"),
    (['equilibrium', 'config/paper_10_1_catenary.yaml', '--set', 'water.depth'],
     "--set: expected key=value (got 'water.depth')"),
    (['run', 'config/paper_10_1_catenary.yaml', '--duration', '-1'],
     '--duration: must be a positive number of seconds (got -1)'),
    (['run', 'config/paper_10_1_catenary.yaml'],
     'the following arguments are required: --duration'),
    (['compare', 'missing.csv', 'bad.yaml'],
     'missing.csv: cannot read CSV file (No such file or directory)'),
])
def test_bad_input_exits_2_with_one_line(tmp_path, args, message):
    text = (CONFIG / 'paper_10_1_catenary.yaml').read_text()
    bad = text.replace('length: 13.0', 'length: -13.0')
    (tmp_path / 'bad.yaml').write_text(bad)
    (tmp_path / 'config').symlink_to(CONFIG)
    done = sim(*args, cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr == message + '\n'
    assert done.stdout == ''


def write_table(path: Path, names: list, rows) -> None:
    """Write a CSV with header ``names`` and numeric ``rows``."""
    with open(path, 'w', newline='') as stream:
        writer = csv.writer(stream)
        writer.writerow(names)
        writer.writerows(np.asarray(rows).tolist())


def compare_json(*args) -> tuple:
    """Run ``compare ... --json``; return (exit status, {column: (rms, max_abs)})."""
    done = sim('compare', *args, '--json')
    assert done.returncode in (0, 1), done.stderr
    report = json.loads(done.stdout)
    return done.returncode, {c['name']: (c['rms'], c['max_abs']) for c in report['columns']}


def test_compare_a_file_with_itself_and_with_a_known_offset(tmp_path):
    t = np.linspace(0.0, 1.0, 11)
    run = tmp_path / 'run.csv'
    write_table(run, ['t', 'x', 'lines.a1.tensions.0'], np.column_stack([t, 2 * t, 1e3 + t]))
    status, same = compare_json(run, run)
    assert status == 0 and same == {'x': (0.0, 0.0), 'lines.a1.tensions.0': (0.0, 0.0)}
    # Reference on other times (interpolated, exact for linear columns), x offset by 0.3.
    fine = np.linspace(0.0, 1.0, 41)
    reference = tmp_path / 'reference.csv'
    offset = np.where(np.arange(41) % 2, 0.2, 0.4)     # 0.4 at the run's times
    write_table(reference, ['t', 'x', 'y'], np.column_stack([fine, 2 * fine + offset, fine]))
    status, shifted = compare_json(run, reference)
    assert list(shifted) == ['x']
    np.testing.assert_allclose(shifted['x'], (0.4, 0.4), rtol=1e-12)
    sine = np.sin(2 * np.pi * t)
    write_table(reference, ['t', 'x'], np.column_stack([t, 2 * t + sine]))
    status, wave = compare_json(run, reference, '--tolerance', 0.5)
    np.testing.assert_allclose(wave['x'], (np.sqrt(np.mean(sine**2)), np.abs(sine).max()))
    assert status == 1, 'RMS 0.67 exceeds the tolerance 0.5'
    assert compare_json(run, reference, '--tolerance', 1.0)[0] == 0
    table = sim('compare', run, run, '--columns', 'lines.*')
    assert table.returncode == 0
    assert 'lines.a1.tensions.0' in table.stdout and '\nx ' not in table.stdout


def test_interrupted_run_writes_what_it_computed(tmp_path):
    csv_path, json_path = tmp_path / 'run.csv', tmp_path / 'run.json'
    env = dict(os.environ)
    process = subprocess.Popen(
        offline_command() + ['run', str(CONFIG / 'paper_10_3_sphere_in_waves.yaml'),
                             '--duration', '1000', '--output-step', '0.05', '--set',
                             'line.a1.masses=3', '--csv', str(csv_path), '--json',
                             str(json_path)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        deadline = time.monotonic() + TIMEOUT
        while not (csv_path.exists() and csv_path.read_text().count('\n') >= 3):
            assert process.poll() is None, process.communicate()
            assert time.monotonic() < deadline, 'no output row within the timeout'
            time.sleep(0.05)
        process.send_signal(signal.SIGINT)
        stdout, stderr = process.communicate(timeout=TIMEOUT)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, stderr
    assert 'Traceback' not in stderr and stderr.startswith('interrupted')
    header, values = read_csv(csv_path)
    assert header == expected_columns({'a1': 3}) and len(values) >= 2
    np.testing.assert_allclose(np.diff(values[:, 0]), 0.05, atol=1e-12)
    snapshots = json.loads(json_path.read_text())
    assert len(snapshots) == len(values)
    assert json.loads(stdout)['t'] == values[-1, 0]


class FakeTerminal(io.StringIO):
    """A text stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_progress_bar_only_on_a_terminal_and_after_a_second(monkeypatch):
    clock = [0.0]
    monkeypatch.setattr(progress.time, 'perf_counter', lambda: clock[0])
    terminal, pipe = FakeTerminal(), io.StringIO()
    shown, hidden = progress.Progress(100.0, terminal), progress.Progress(100.0, pipe)
    for bar in (shown, hidden):
        clock[0] = 0.5
        bar.update(1.0)
    assert terminal.getvalue() == '' and pipe.getvalue() == ''
    clock[0] = 2.0
    shown.update(25.0)
    hidden.update(25.0)
    shown.close()
    assert pipe.getvalue() == ''
    line = terminal.getvalue()
    for part in ('t 25.0/100.0 s', '25%', 'wall 2.0 s', '12.5 sim-s/s', 'left 6 s'):
        assert part in line, line
    quiet = progress.Progress(100.0, FakeTerminal(), enabled=False)
    clock[0] = 5.0
    quiet.update(50.0)
    assert quiet.stream.getvalue() == ''


def test_no_ros_and_no_matplotlib_without_plot():
    code = ('import sys\n'
            'from buoy_mooring_ros.offline import cli\n'
            f'status = cli.main(["equilibrium", "{CONFIG / "paper_10_3_sphere_in_waves.yaml"}"])\n'
            'loaded = [m for m in ("rclpy", "rclpy.node", "matplotlib") if m in sys.modules]\n'
            'sys.exit(f"{status} {loaded}" if status or loaded else 0)\n')
    # -P: the installed package (its kernels compiled at install), not the source tree
    done = subprocess.run([sys.executable, '-P', '-c', code], capture_output=True,
                          text=True, timeout=TIMEOUT)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)['lines']['a1']['tensions'][0] > 0.0


class StubSeries:
    """The parts of offline.series.Series that plots.choose reads."""

    def __init__(self, speed: float) -> None:
        self.t = np.array([0.0, 1.0])
        self.velocity = np.array([[0.0, 0.0, 0.0], [speed, 0.0, 0.0]])
        self.nodes = {'a1': np.zeros((2, 4, 3))}
        self.parts = {}   # no line parts: see test/test_offline_parting.py


def test_auto_figure_is_chosen_from_the_data():
    def system(path: str, **overrides):
        return parameter_files.load_system(CONFIG / path, overrides)

    waves_one_line = system('paper_10_3_sphere_in_waves.yaml')
    waves_three_lines = system('paper_11_three_lines_in_waves.yaml')
    calm = system('paper_10_1_catenary.yaml')
    flat_sea = system('paper_10_3_sphere_in_waves.yaml',
                      **{'waves.components': [0.0, 5.0, 0.0, 0.0]})
    at_rest, moving = StubSeries(0.0), StubSeries(0.1)
    assert plots.choose(moving, waves_one_line) == 'normalised-tension'
    assert plots.choose(moving, waves_three_lines) == 'tension'
    assert plots.choose(at_rest, calm) == 'profiles'
    assert plots.choose(at_rest, flat_sea) == 'profiles'
    assert plots.choose(moving, calm) == 'overview'


def test_compare_without_time_columns_goes_row_by_row(tmp_path):
    run, reference = tmp_path / 'run.csv', tmp_path / 'reference.csv'
    write_table(run, ['x'], [[1.0], [2.0], [3.0]])
    write_table(reference, ['x'], [[1.0], [2.0], [5.0]])
    status, result = compare_json(run, reference)
    np.testing.assert_allclose(result['x'], (2.0 / np.sqrt(3.0), 2.0))
    write_table(reference, ['x'], [[1.0], [2.0]])
    done = sim('compare', run, reference)
    assert done.returncode == 2
    assert 'the same number of rows' in done.stderr


@pytest.mark.parametrize('command, status, start', [
    ('run', 2, 'initial_state: static solve failed: elastic catenary not solved'),
    ('equilibrium', 1, 'static solve failed: elastic catenary not solved'),
])
def test_a_failed_catenary_start_guess_is_one_line(monkeypatch, capsys, command, status,
                                                   start):
    """
    The static solve's catenary guess can fail (RuntimeError, issue 11: a 1e6 m/s current).

    ``run`` reports it as a bad start-up parameter (2), ``equilibrium`` as a failed model
    (1), in one line without a traceback.  The failure is injected: the limits of the
    configuration now refuse the currents that caused it.
    """
    from buoy_mooring_ros.offline import cli
    from buoy_mooring_ros.model import equilibrium

    def fail(model, *args, **kwargs):
        raise RuntimeError('elastic catenary not solved for a = 1.3e8 m,\nb = 4.8 m')

    monkeypatch.setattr(equilibrium, 'solve', fail)
    args = [command, str(CONFIG / 'paper_10_1_catenary.yaml'), '--set', 'line.a1.masses=2',
            '--set', 'initial_state=equilibrium']
    if command == 'run':
        args += ['--duration', '0.1', '--quiet']
    assert cli.main(args) == status
    captured = capsys.readouterr()
    assert captured.out == ''
    assert captured.err.startswith(start) and captured.err.count('\n') == 1, captured.err


def test_an_unforeseen_error_is_one_line_with_status_1(monkeypatch, capsys):
    from buoy_mooring_ros.offline import cli

    def broken(system):
        raise KeyError('a bug')

    monkeypatch.setattr(cli.assembly, 'MooringModel', broken)
    assert cli.main(['equilibrium', str(CONFIG / 'paper_10_1_catenary.yaml')]) == 1
    err = capsys.readouterr().err
    assert err == "buoy-mooring-sim: internal error (KeyError: 'a bug')\n"


def test_the_file_is_read_with_ros_rules(tmp_path):
    """A list of an integer and doubles is refused offline, as rcl refuses it for the node."""
    text = (CONFIG / 'paper_10_1_catenary.yaml').read_text()
    assert 'position: [0.0, 0.0, 13.0]' in text
    (tmp_path / 'p.yaml').write_text(text.replace('[0.0, 0.0, 13.0]', '[0, 0.0, 13.0]'))
    done = sim('equilibrium', tmp_path / 'p.yaml')
    assert done.returncode == 2
    assert done.stderr.startswith('buoy.position: a list mixing integers and doubles')
