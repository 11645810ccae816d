"""
Prescribed buoy motion from a file: ``buoy.prescribed.file``.

Read by interface/motion_files.py, followed by model/prescribed.py.

Checks: the angles are roll, pitch and yaw about the world axes; the splines reproduce an
analytic motion (a surge sine and a yaw sine sampled at 10 Hz) within the cubic spline's
error bound; their angular velocity is the world frame's; before the file's first time
and after its last the pose holds; the reader takes any column order, whitespace and
comments; a relative path is relative to the parameter file that sets it (to the
working directory for an override), in the node too; a run follows the file within the
planner's bound, starts at the file's first pose, holds after its end and plays the file
again after a reset; the offline command and the node run a file end to end.  The bad
files are in the corpus (test/bad_parameter_files/file_motion_*.yaml): each is refused
with one line naming the parameter and the file, by both front ends.

The cases run §10.1 (config/paper_10_1_catenary.yaml: one line, here of four masses),
its buoy prescribed.
"""
import math
from pathlib import Path
import subprocess

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from buoy_mooring_ros import simulation
from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import prescribed
from buoy_mooring_ros.offline import series
from buoy_mooring_ros.testing import offline_command
from buoy_mooring_ros.testing import write_params

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

REPO = Path(__file__).resolve().parents[1]
PAPER_10_1 = REPO / 'config' / 'paper_10_1_catenary.yaml'
CORPUS = REPO / 'test' / 'bad_parameter_files'
PRESCRIBED = {'buoy.motion': 'prescribed', 'line.a1.masses': 4}
HANG_LIMIT = 120.0
"""s: a liveness bound for the processes started here (test_bad_parameter_files.py's)."""

H = 0.1
"""s: the sample period of the analytic motion's file (10 Hz)."""
SURGE, YAW, PERIOD = 0.5, 0.3, 10.0
"""The analytic motion: x = 0.5 sin(2 pi t / 10) m about §10.1's G, yaw = 0.3 sin(...) rad."""
OMEGA = 2.0 * math.pi / PERIOD
G0 = np.array([0.0, 0.0, 13.0])
"""m: §10.1's G (buoy.position), where the analytic motion starts."""


def analytic(t: float) -> tuple:
    """Return G (3,) m and the yaw (rad) of the analytic motion at ``t`` (s)."""
    return G0 + [SURGE * math.sin(OMEGA * t), 0.0, 0.0], YAW * math.sin(OMEGA * t)


def write_motion(path: Path, times, positions, angles, header: str = 't,x,y,z,roll,pitch,yaw'
                 ) -> Path:
    """Write a motion file of ``times`` (n,) s, ``positions`` (n, 3) m, ``angles`` (n, 3) rad."""
    rows = [header] + [','.join(repr(float(v)) for v in (t, *p, *a))
                       for t, p, a in zip(times, positions, angles)]
    path.write_text('\n'.join(rows) + '\n')
    return path


def sine_motion(duration: float) -> tuple:
    """Return (times, positions, angles) of the analytic motion at 10 Hz over ``duration``."""
    times = np.arange(round(duration / H) + 1) * H
    positions = np.array([analytic(t)[0] for t in times])
    angles = np.array([[0.0, 0.0, analytic(t)[1]] for t in times])
    return times, positions, angles


def yaw_error(c: np.ndarray, yaw: float) -> float:
    """Return the angle (rad) between the orientation ``c`` (3, 3) and a yaw of ``yaw``."""
    turn = Rotation.from_matrix(c) * Rotation.from_euler('z', yaw).inv()
    return float(np.linalg.norm(turn.as_rotvec()))


def planner_bound(amplitude: float) -> float:
    """
    Return the tracking error bound of the buoy's planner on a sine of ``amplitude``.

    The planner arrives on each sample's pose and twist one sample period T_s after it,
    when the motion has moved on: dx <= a_max T_s^2 (test_prescribed.py,
    test_free_motion_fed_back_gives_the_free_tensions), a_max = amplitude OMEGA^2 here,
    T_s the period at which the simulation samples the file (0.02 s).
    """
    return amplitude * OMEGA ** 2 * simulation.MOTION_SAMPLE_PERIOD ** 2


def spline_bound(amplitude: float, derivative: int = 0) -> float:
    """
    Return Hall and Meyer's bound of a cubic spline's error on a sine of ``amplitude``.

    For f with a bounded fourth derivative, sampled every h: |s - f| <= 5/384 h^4
    max|f''''| and |s' - f'| <= 1/24 h^3 max|f''''| (C. A. Hall, W. W. Meyer, J. Approx.
    Theory 16, 1976, the clamped spline).  The splines here fix their ends otherwise
    (not-a-knot; the rotation spline's end rates are its end intervals' mean rates), whose
    error decays by 2 - sqrt(3) = 0.27 a knot into the interior: the bound is used 1 s =
    10 knots from the ends, where that decay is 2e-6.
    """
    fourth = amplitude * OMEGA ** 4
    return 5.0 / 384.0 * H ** 4 * fourth if derivative == 0 else H ** 3 / 24.0 * fourth


def test_the_angles_are_roll_pitch_yaw_about_the_world_axes():
    """
    C = Rz(yaw) Ry(pitch) Rx(roll): scipy's 'xyz' (extrinsic), its 'ZYX' (intrinsic).

    The matrices written out; rounding of products of sines and cosines: 1e-14.
    """
    roll, pitch, yaw = 0.3, -0.2, 1.1
    (cr, sr), (cp, sp), (cy, sy) = [(math.cos(a), math.sin(a)) for a in (roll, pitch, yaw)]
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    expected = rz @ ry @ rx
    for c in (Rotation.from_euler('xyz', [roll, pitch, yaw]).as_matrix(),
              Rotation.from_euler('ZYX', [yaw, pitch, roll]).as_matrix(),
              prescribed.SampledMotion([0.0, 1.0], [G0, G0], [[roll, pitch, yaw]] * 2)
              .sample(0.5).rotation):
        np.testing.assert_allclose(c, expected, atol=1e-14)


def test_the_splines_reproduce_an_analytic_motion():
    """
    Surge and yaw sines at 10 Hz: position, velocity, yaw and its rate within the bounds.

    :func:`spline_bound` (Hall and Meyer), 1 s from the ends.  The yaw turns about a fixed
    axis, where the rotation spline is a cubic spline of the angle (its rotation vectors
    are all along z, the terms of its rate equations that couple axes vanish).
    """
    motion = prescribed.SampledMotion(*sine_motion(20.0))
    errors = []
    for t in np.linspace(1.0, 19.0, 901):
        sample, (position, yaw) = motion.sample(t), analytic(t)
        errors.append([np.abs(sample.position - position).max(),
                       np.abs(sample.velocity - [SURGE * OMEGA * math.cos(OMEGA * t), 0, 0]).max(),
                       yaw_error(sample.rotation, yaw),
                       np.abs(sample.angular_velocity
                              - [0.0, 0.0, YAW * OMEGA * math.cos(OMEGA * t)]).max()])
    worst = np.max(errors, axis=0)
    bounds = [spline_bound(SURGE), spline_bound(SURGE, 1), spline_bound(YAW), spline_bound(YAW, 1)]
    assert np.all(worst <= bounds), (worst, bounds)


def test_the_angular_velocity_is_in_the_world_frame():
    """
    [omega]x = dC/dt C^T (world frame), on a motion turning about all three axes.

    RotationSpline's rate is in the buoy frame (scipy's documentation does not say); the
    sample turns it into the world frame.  A central difference of the sample's C with
    step 1e-5 s: truncation (1e-5)^2 |C'''| / 6 < 1e-10, rounding 1e-16 / 1e-5 = 1e-11;
    tolerance 1e-8.  The buoy-frame rate C^T omega differs by more than 0.01 rad/s there.
    """
    times = np.arange(101) * H
    angles = np.array([[0.2 * math.sin(0.9 * t), 0.3 * math.sin(0.7 * t), math.sin(0.5 * t)]
                       for t in times])
    motion = prescribed.SampledMotion(times, np.zeros((101, 3)), angles)
    step = 1e-5
    for t in (2.05, 4.71, 7.33):
        sample = motion.sample(t)
        rate = (motion.sample(t + step).rotation - motion.sample(t - step).rotation) / (2 * step)
        w = rate @ sample.rotation.T
        np.testing.assert_allclose(sample.angular_velocity, [w[2, 1], w[0, 2], w[1, 0]],
                                   atol=1e-8)
        body = sample.rotation.T @ sample.angular_velocity
        assert np.abs(body - sample.angular_velocity).max() > 0.01


def test_the_pose_holds_before_the_first_and_after_the_last_time():
    """Before t_0 the first pose at rest, after t_n the last one: exactly the file's."""
    times = [0.5, 1.0, 1.5]
    positions = [[0.0, 0.0, 13.0], [0.2, 0.1, 13.0], [0.5, 0.1, 12.9]]
    angles = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.2], [0.1, -0.1, 0.3]]
    motion = prescribed.SampledMotion(times, positions, angles)
    for t, row in ((0.0, 0), (0.4999, 0), (1.5001, 2), (100.0, 2)):
        sample = motion.sample(t)
        np.testing.assert_array_equal(sample.position, positions[row])
        np.testing.assert_allclose(sample.rotation,
                                   Rotation.from_euler('xyz', angles[row]).as_matrix(),
                                   atol=1e-15)
        np.testing.assert_array_equal(sample.velocity, np.zeros(3))
        np.testing.assert_array_equal(sample.angular_velocity, np.zeros(3))


def test_the_reader_takes_any_column_order_whitespace_and_comments(tmp_path):
    """Columns by their header's names, spaces around them, ``#`` lines and blank lines."""
    path = tmp_path / 'motion.csv'
    path.write_text('# from a vessel log\n\n  yaw , t,x, pitch ,y,roll, z  \n'
                    '0.3, 0.0, 1.0, 0.2, 2.0, 0.1, 13.0\n  # a comment\n'
                    '0.6, 0.5 , 1.5, 0.4, 2.5, 0.2, 12.0\n\n')
    table = motion_files.read_motion(path)
    np.testing.assert_array_equal(table.times, [0.0, 0.5])
    np.testing.assert_array_equal(table.positions, [[1.0, 2.0, 13.0], [1.5, 2.5, 12.0]])
    np.testing.assert_array_equal(table.angles, [[0.1, 0.2, 0.3], [0.2, 0.4, 0.6]])


def test_a_relative_path_is_relative_to_the_parameter_file(tmp_path, monkeypatch):
    """
    The file's own directory for a parameter file's path; the working one for an override.

    Two motion files of the same name: one beside the parameter file, one in the working
    directory; each reading finds the one that the rule names.
    """
    files = tmp_path / 'files'
    files.mkdir()
    beside = write_motion(files / 'motion.csv', [0.0, 1.0], [G0, G0 + 0.1], np.zeros((2, 3)))
    here = write_motion(tmp_path / 'motion.csv', [0.0, 2.0], [G0, G0 - 0.1], np.zeros((2, 3)))
    params = write_params(files, PAPER_10_1, {'buoy.prescribed.file': 'motion.csv'})
    monkeypatch.chdir(tmp_path)
    system = parameter_files.load_system(params)
    assert Path(system.prescribed.file).resolve() == beside.resolve()
    np.testing.assert_array_equal(system.prescribed.table.times, [0.0, 1.0])
    override = parameter_files.load_system(params, {'buoy.prescribed.file': 'motion.csv'})
    assert Path(override.prescribed.file).resolve() == here.resolve()
    np.testing.assert_array_equal(override.prescribed.table.times, [0.0, 2.0])


def test_the_node_keeps_its_reading_of_a_files_path():
    """
    A file's path as rcl gives it (as written) leaves the node the reader's, resolved.

    ``parameters.merged``: a given value that is the file's own (relative to the file)
    leaves the reader's value; another (``-p``) replaces it, relative to the working
    directory.
    """
    from buoy_mooring_ros.ros import parameters

    name = 'buoy.prescribed.file'
    files = ['setups/params.yaml']
    read = {name: 'setups/motion.csv', 'water.depth': 25.0}
    assert parameters.merged(read, {name: 'motion.csv'}, files) == read
    assert parameters.merged(read, {name: 'runs/other.csv'}, files)[name] == 'runs/other.csv'
    assert parameters.merged({}, {name: 'other.csv'}, files) == {name: 'other.csv'}


def test_a_run_follows_the_file(tmp_path):
    """
    The buoy of a run follows the analytic motion of its file within the planner's bound.

    The pose every 0.1 s of 1-10 s against the analytic motion: G within
    :func:`planner_bound` + :func:`spline_bound` (8e-5 m), the yaw likewise (5e-5 rad);
    y, z and the other angles stay (rounding: 1e-12).
    """
    path = write_motion(tmp_path / 'sine.csv', *sine_motion(10.0))
    sim = simulation.Simulation(parameter_files.load_system(
        PAPER_10_1, {**PRESCRIBED, 'buoy.prescribed.file': str(path)}))
    surge_bound = planner_bound(SURGE) + spline_bound(SURGE)
    yaw_bound = planner_bound(YAW) + spline_bound(YAW)
    for t in np.arange(1.0, 10.0 + 1e-9, 0.1):
        snap = sim.advance(t)
        position, yaw = analytic(t)
        assert abs(snap.position[0] - position[0]) <= surge_bound, (t, snap.position)
        np.testing.assert_allclose(snap.position[1:], position[1:], atol=1e-12)
        c = Rotation.from_quat(snap.orientation).as_matrix()
        assert yaw_error(c, yaw) <= yaw_bound, (t, snap.orientation)
        np.testing.assert_allclose(snap.orientation[:2], 0.0, atol=1e-12)


def test_a_run_starts_at_the_first_pose_holds_after_the_end_and_replays_after_a_reset(
        tmp_path):
    """
    Started prescribed, the buoy starts at the file's first pose, not at buoy.position.

    A file from t = 0.5 to 1.5 s, G and yaw moving at constant rates from a first pose
    away from buoy.position.  The buoy holds the first pose until 0.5 s and the last after
    1.5 s; ``reset`` starts the file again (its t from the reset).  The planner follows a
    target at constant velocity without lag and arrives on one at rest (trajectory.py),
    and the spline through samples on a line is that line (not-a-knot splines are exact
    on cubics, the rotation spline on a constant rate about a fixed axis): rounding,
    1e-9, two sample periods after the velocity steps at 0.5 and 1.5 s.  Started free,
    the same file leaves the buoy at buoy.position.
    """
    times = 0.5 + np.arange(11) * H
    first, first_angles = np.array([0.3, -0.2, 12.6]), np.array([0.05, -0.04, 0.3])
    positions = first + np.outer(times - 0.5, [0.5, 0.0, 0.0])
    angles = first_angles + np.outer(times - 0.5, [0.0, 0.0, 0.2])
    path = write_motion(tmp_path / 'ramp.csv', times, positions, angles)
    overrides = {**PRESCRIBED, 'buoy.prescribed.file': str(path)}
    sim = simulation.Simulation(parameter_files.load_system(PAPER_10_1, overrides))

    def pose_error(snap, t_file):
        """Return the distance (m) and angle (rad) from the file's pose at ``t_file``."""
        share = min(max(t_file - 0.5, 0.0), 1.0)
        turn = (Rotation.from_quat(snap.orientation)
                * Rotation.from_euler('xyz', first_angles + [0.0, 0.0, 0.2 * share]).inv())
        return (np.abs(snap.position - first - [0.5 * share, 0.0, 0.0]).max(),
                np.linalg.norm(turn.as_rotvec()))

    start = sim.snapshot()
    assert max(pose_error(start, 0.0)) <= 1e-12
    for t, t_file in ((0.4, 0.4), (1.0, 1.0), (1.4, 1.4), (2.0, 2.0), (3.0, 3.0)):
        assert max(pose_error(sim.advance(t), t_file)) <= 1e-9, t
    sim.reset()
    for t, t_file in ((3.4, 0.4), (4.0, 1.0), (5.0, 2.0)):
        assert max(pose_error(sim.advance(t), t_file)) <= 1e-9, t
    free = simulation.Simulation(parameter_files.load_system(
        PAPER_10_1, {**overrides, 'buoy.motion': 'free'}))
    np.testing.assert_array_equal(free.snapshot().position, G0)


def test_the_offline_command_runs_a_file_and_refuses_a_bad_one(tmp_path):
    """
    ``buoy-mooring-sim run`` with a motion file: exit 0, the CSV's G follows the file.

    The parameter file sets the motion file by a path relative to its own directory and
    the command runs elsewhere.  G against the analytic motion from 1 s on, as in
    :func:`test_a_run_follows_the_file`.  A corpus file whose motion's times go back: exit
    2, one line naming the parameter, the file and the line.
    """
    setup = tmp_path / 'setup'
    setup.mkdir()
    write_motion(setup / 'sine.csv', *sine_motion(3.0))
    params = write_params(setup, PAPER_10_1, {'buoy.motion': 'prescribed', 'line.a1.masses': 4,
                                              'buoy.prescribed.file': 'sine.csv'})
    done = subprocess.run(offline_command() + ['run', str(params.relative_to(tmp_path)),
                                               '--duration', '3', '--csv', 'run.csv',
                                               '--quiet'], cwd=tmp_path, capture_output=True,
                          text=True, timeout=HANG_LIMIT)
    assert done.returncode == 0, done.stderr
    names, rows = series.read_csv(tmp_path / 'run.csv')
    t, x = rows[:, names.index('t')], rows[:, names.index('buoy.position.0')]
    later = t >= 1.0
    expected = np.array([analytic(time)[0][0] for time in t[later]])
    assert later.sum() >= 20
    assert np.abs(x[later] - expected).max() <= planner_bound(SURGE) + spline_bound(SURGE)
    bad = CORPUS / 'file_motion_times_go_back.yaml'
    done = subprocess.run(offline_command() + ['run', str(bad), '--duration', '0.1', '--quiet'],
                          cwd=tmp_path, capture_output=True, text=True, timeout=HANG_LIMIT)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith('buoy.prescribed.file: '), done.stderr
    assert 'motion_times_go_back.csv line 5: ' in lines[0], lines[0]


def test_the_node_starts_at_the_pose_of_a_file_beside_its_parameter_file(
        tmp_path, mooring_node, ros_probe):
    """
    The node reads a motion file named relative to its parameter file, from elsewhere.

    A file holding one pose away from buoy.position: the first buoy/pose is that pose
    (the start pose, held on the planner at rest: rounding, 1e-9).
    """
    from geometry_msgs.msg import PoseStamped

    from buoy_mooring_ros.testing import wait_for_message

    setup = tmp_path / 'setup'
    setup.mkdir()
    pose, angles = np.array([0.4, -0.3, 12.7]), np.array([0.0, 0.0, 0.25])
    write_motion(setup / 'hold.csv', [0.0, 1.0], [pose, pose], [angles, angles])
    params = write_params(setup, PAPER_10_1, {**PRESCRIBED, 'buoy.prescribed.file': 'hold.csv'})
    node = mooring_node(params, '-p', 'real_time_factor:=0.0')
    message = wait_for_message(ros_probe, PoseStamped, 'buoy/pose', process=node)
    p, q = message.pose.position, message.pose.orientation
    np.testing.assert_allclose([p.x, p.y, p.z], pose, atol=1e-9)
    turn = Rotation.from_quat([q.x, q.y, q.z, q.w]) * Rotation.from_euler('xyz', angles).inv()
    assert np.linalg.norm(turn.as_rotvec()) <= 1e-9
    assert node.stop() == 0
