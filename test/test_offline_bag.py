"""
rosbag2 of an offline run (``buoy-mooring-sim run --bag``), read back with ``rosbags``.

One short run of §10.3 (a sphere on one line in waves, four masses) per storage writes
the CSV and the bag of the same run; the bag is read back with the ``rosbags`` reader
and must hold the CSV's numbers, on the node's topics, types, QoS and stamps (every
topic the node publishes but ``/diagnostics``).  Without ``--output-step`` the bag has
the node's publish rate and the CSV its own step.  A short
run of §11 (three lines that start slack) writes the events CSV and the bag: its
``/mooring_events`` must hold the CSV's events, as the node's messages.
"""
import csv
from pathlib import Path
import subprocess

import numpy as np
import pytest

pytestmark = [pytest.mark.simulation, pytest.mark.usefixtures('compiled_model')]

rosbags = pytest.importorskip('rosbags', reason='the bag writer needs rosbags (requirements)')

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.offline import series  # noqa: E402
from buoy_mooring_ros.offline.bag import BagError  # noqa: E402
from buoy_mooring_ros.offline.bag import BagWriter  # noqa: E402
from buoy_mooring_ros.testing import installed_executable  # noqa: E402

CONFIG = Path(__file__).resolve().parents[1] / 'config'
CASE = 'paper_10_3_sphere_in_waves.yaml'
MASSES = 4
TIMES = np.arange(0.0, 1.0 + 1e-9, 0.1)   # s: eleven outputs, --duration 1 --output-step 0.1
RUN_TIMEOUT = 300.0   # s: imports and numba's cache; a first compile is done up front


def offline(*args):
    """Run ``buoy-mooring-sim`` (installed); return the CompletedProcess."""
    return subprocess.run([str(installed_executable('buoy-mooring-sim')), *args],
                          capture_output=True, text=True, timeout=RUN_TIMEOUT,
                          stdin=subprocess.DEVNULL)


def run(directory: Path, storage: str):
    """Run the case, writing ``run.csv`` and the bag ``bag``; return (csv, bag) paths."""
    csv_path, bag_path = directory / 'run.csv', directory / 'bag'
    result = offline('run', str(CONFIG / CASE), '--duration', '1', '--output-step', '0.1',
                     '--set', f'line.a1.masses={MASSES}', '--quiet', '--csv', str(csv_path),
                     '--bag', str(bag_path), '--bag-storage', storage)
    assert result.returncode == 0, result.stderr
    return csv_path, bag_path


def read_bag(path: Path):
    """Return ({topic: [(receive time ns, message)]}, {topic: connection}) of a bag."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import get_typestore
    from rosbags.typesys import Stores

    store = get_typestore(Stores.ROS2_JAZZY)
    with AnyReader([path], default_typestore=store) as reader:
        messages = {connection.topic: [] for connection in reader.connections}
        for connection, received, raw in reader.messages():
            messages[connection.topic].append(
                (received, reader.deserialize(raw, connection.msgtype)))
        connections = {connection.topic: connection for connection in reader.connections}
    return messages, connections


@pytest.fixture(scope='module', params=['mcap', 'sqlite3'])
def written(request, tmp_path_factory):
    csv_path, bag_path = run(tmp_path_factory.mktemp(request.param), request.param)
    names, table = series.read_csv(csv_path)
    return request.param, bag_path, {name: table[:, k] for k, name in enumerate(names)}


def test_the_bag_is_a_rosbag2_directory_of_the_storage_asked_for(written):
    import yaml

    storage, path, columns = written
    metadata = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['storage_identifier'] == storage
    suffix = {'mcap': '.mcap', 'sqlite3': '.db3'}[storage]
    assert [Path(name).suffix for name in metadata['relative_file_paths']] == [suffix]
    # Every output: 3 buoy + 4 line topics, /markers, /clock and /tf; once: /markers/fixed
    # and /tf_static. The line stays taut, so no events (checked below).
    assert metadata['message_count'] == len(TIMES) * 10 + 2


def test_topics_types_and_qos_are_the_node_s(written):
    from rosbags.interfaces import QosDurability
    from rosbags.interfaces import QosHistory
    from rosbags.interfaces import QosReliability

    storage, path, columns = written
    messages, connections = read_bag(path)
    assert {topic: c.msgtype for topic, c in connections.items()} == {
        '/buoy/pose': 'geometry_msgs/msg/PoseStamped',
        '/buoy/odom': 'nav_msgs/msg/Odometry',
        '/buoy/mooring_wrench': 'geometry_msgs/msg/WrenchStamped',
        '/lines/a1/nodes': 'geometry_msgs/msg/PoseArray',
        '/lines/a1/tensions': 'std_msgs/msg/Float64MultiArray',
        '/lines/a1/fairlead_force': 'geometry_msgs/msg/WrenchStamped',
        '/lines/a1/length': 'std_msgs/msg/Float64',
        '/markers': 'visualization_msgs/msg/MarkerArray',
        '/markers/fixed': 'visualization_msgs/msg/MarkerArray',
        '/tf': 'tf2_msgs/msg/TFMessage',
        '/tf_static': 'tf2_msgs/msg/TFMessage',
        '/clock': 'rosgraph_msgs/msg/Clock',
        '/mooring_events': 'diagnostic_msgs/msg/DiagnosticArray'}
    assert messages['/mooring_events'] == []
    # The node's (docs/interface.md): latched depth 1 for the fixed things, tf2_ros' 100.
    own = {'/markers/fixed': (1, QosDurability.TRANSIENT_LOCAL),
           '/tf_static': (1, QosDurability.TRANSIENT_LOCAL),
           '/tf': (100, QosDurability.VOLATILE)}
    for topic, connection in connections.items():
        if topic == '/mooring_events':
            continue   # its own QoS: test_the_events_are_those_of_the_events_csv
        (qos,) = connection.ext.offered_qos_profiles
        depth, durability = own.get(topic, (10, QosDurability.VOLATILE))
        assert (qos.history, qos.depth, qos.reliability, qos.durability) == (
            QosHistory.KEEP_LAST, depth, QosReliability.RELIABLE, durability), topic


def test_stamps_are_the_simulated_times_on_every_topic(written):
    storage, path, columns = written
    messages, connections = read_bag(path)
    expected = [round(t * 1e9) for t in columns['t']]
    for topic, received in messages.items():
        if topic == '/mooring_events':
            continue   # one message per event time, none here
        once = topic in ('/markers/fixed', '/tf_static')   # at start-up, as the node
        assert [ns for ns, _ in received] == (expected[:1] if once else expected), topic
        for ns, message in received:
            inner = getattr(message, 'markers', None) or getattr(message, 'transforms', [])
            stamps = [item.header.stamp for item in inner]   # markers, transforms
            stamps.append(message.clock if topic == '/clock' else getattr(
                getattr(message, 'header', None), 'stamp', None))
            for stamp in stamps:
                if stamp is None:
                    continue   # tensions, lengths, arrays: no header, like the node's
                assert stamp.sec * 1_000_000_000 + stamp.nanosec == ns, topic
        if topic != '/clock' and hasattr(received[0][1], 'header'):
            assert {m.header.frame_id for _, m in received} == {'world'}, topic


def test_the_bag_holds_the_numbers_of_the_csv(written):
    storage, path, columns = written
    messages, connections = read_bag(path)
    # Exact: the CSV keeps full precision (repr) and CDR the same float64 values.
    poses = [m.pose for _, m in messages['/buoy/pose']]
    for k, axis in enumerate('xyz'):
        np.testing.assert_array_equal([getattr(p.position, axis) for p in poses],
                                      columns[f'buoy.position.{k}'])
    for k, axis in enumerate('xyzw'):
        np.testing.assert_array_equal([getattr(p.orientation, axis) for p in poses],
                                      columns[f'buoy.orientation.{k}'])
    for j in range(MASSES + 2):
        for k, axis in enumerate('xyz'):
            np.testing.assert_array_equal(
                [getattr(m.poses[j].position, axis) for _, m in messages['/lines/a1/nodes']],
                columns[f'lines.a1.nodes.{j}.{k}'])
    for k in range(MASSES + 1):
        np.testing.assert_array_equal([m.data[k] for _, m in messages['/lines/a1/tensions']],
                                      columns[f'lines.a1.tensions.{k}'])
    assert {m.child_frame_id for _, m in messages['/buoy/odom']} == {'buoy'}
    # The odometry's twist is in buoy-frame components, the CSV's velocity in world ones:
    # a rotation keeps the speed (to rounding, 1e-12 relative).
    body = np.array([[m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.linear.z]
                     for _, m in messages['/buoy/odom']])
    world = np.column_stack([columns[f'buoy.velocity.{k}'] for k in range(3)])
    np.testing.assert_allclose(np.linalg.norm(body, axis=1), np.linalg.norm(world, axis=1),
                               rtol=1e-12, atol=1e-15)


def test_the_markers_lengths_and_tf_hold_the_state(written):
    storage, path, columns = written
    messages, connections = read_bag(path)
    # Exact: the same float64 values; the vertex colours are float32 on the wire.
    for (_, markers), (_, nodes) in zip(messages['/markers'], messages['/lines/a1/nodes']):
        (strip,) = [m for m in markers.markers if m.ns == 'lines/a1']
        assert [(p.x, p.y, p.z) for p in strip.points] == [
            (p.position.x, p.position.y, p.position.z) for p in nodes.poses]
        assert len(strip.colors) == MASSES + 2
    for (_, tf), (_, pose) in zip(messages['/tf'], messages['/buoy/pose']):
        (transform,) = tf.transforms
        assert (transform.header.frame_id, transform.child_frame_id) == ('world', 'buoy')
        assert transform.transform.translation.z == pose.pose.position.z
    (fixed,) = [m for _, m in messages['/markers/fixed']]
    assert [m.text for m in fixed.markers if m.ns == 'anchors'] == ['a1']
    (_, static), = messages['/tf_static']
    assert [t.child_frame_id for t in static.transforms] == ['a1_end_point']
    # No winch moves: the length out is the sum of the unstretched segments (to rounding).
    system = parameter_files.load_system(CONFIG / CASE, {'line.a1.masses': MASSES})
    length = float(system.lines[0].segment_length.sum())
    lengths = [m.data for _, m in messages['/lines/a1/length']]
    assert lengths == pytest.approx([length] * len(TIMES), rel=1e-12)


def test_without_output_step_the_bag_has_the_publish_rate_and_the_csv_its_step(tmp_path):
    csv_path, bag_path = tmp_path / 'run.csv', tmp_path / 'bag'
    result = offline('run', str(CONFIG / CASE), '--duration', '0.2', '--set',
                     f'line.a1.masses={MASSES}', '--set', 'publish_rate=25.0', '--quiet',
                     '--csv', str(csv_path), '--bag', str(bag_path))
    assert result.returncode == 0, result.stderr
    names, table = series.read_csv(csv_path)
    assert table[:, names.index('t')].tolist() == [0.0, 0.1, 0.2]   # the default step
    messages, connections = read_bag(bag_path)
    assert [ns for ns, _ in messages['/clock']] == [0, 40_000_000, 80_000_000, 120_000_000,
                                                    160_000_000, 200_000_000]   # 25 Hz


EVENTS_CASE = 'paper_11_three_lines_in_waves.yaml'
EVENTS_DURATION = 0.55
"""s: §11's segments go taut at 0.02-0.06 s, so with the default snap window (0.5 s) the
windows of 0.02 and 0.04 s close during the run and those of 0.06 s at its end (on
close): both ways a snap is written."""


def test_the_events_are_those_of_the_events_csv(tmp_path):
    from rosbags.interfaces import QosDurability
    from rosbags.interfaces import QosHistory
    from rosbags.interfaces import QosReliability

    events_csv, bag_path = tmp_path / 'events.csv', tmp_path / 'bag'
    result = offline('run', str(CONFIG / EVENTS_CASE), '--duration', str(EVENTS_DURATION),
                     '--output-step', '0.02', '--quiet', '--events', str(events_csv),
                     '--bag', str(bag_path))
    assert result.returncode == 0, result.stderr
    with open(events_csv, newline='') as stream:
        rows = list(csv.DictReader(stream))
    kinds = {row['kind'] for row in rows}
    assert kinds == {'slack_start', 'slack_end', 'snap'}
    messages, connections = read_bag(bag_path)
    (qos,) = connections['/mooring_events'].ext.offered_qos_profiles
    assert (qos.history, qos.depth, qos.reliability, qos.durability) == (
        QosHistory.KEEP_LAST, 10000, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL)
    outputs = [ns for ns, _ in messages['/clock']]
    received, closing = [], []
    for (ns, message), before in zip(messages['/mooring_events'],
                                     [(None, None)] + messages['/mooring_events']):
        stamp = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
        if before[0] == ns:   # one message per event time among one output's events
            assert stamp != before[1].header.stamp.sec * 1_000_000_000 + \
                before[1].header.stamp.nanosec
        assert message.header.frame_id == 'world'
        assert ns in outputs and stamp <= ns   # written at an output; a snap peaks earlier
        for status in message.status:
            values = {value.key: value.value for value in status.values}
            assert stamp == round(float(values['t']) * 1e9)   # one event time a message
            assert (status.level, status.name, status.message, status.hardware_id) == (
                0, f"{values['line']}/{values['segment']}", values['kind'], values['line'])
            received.append(values)
            if ns == outputs[-1] and values['kind'] == 'snap':
                closing.append(values['segment'])
    # The same events in the same order, to the bit: both are written with repr.
    assert received == rows
    assert '10' in closing   # the windows of 0.06 s, closed on close at the last output


def test_an_existing_bag_directory_is_refused_with_one_line(tmp_path):
    result = offline('run', str(CONFIG / CASE), '--duration', '0.1', '--quiet',
                     '--bag', str(tmp_path))
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        f'--bag: {tmp_path} exists already (a bag is written to a new directory)']


def test_the_writer_refuses_an_existing_directory_and_an_unknown_storage(tmp_path):
    system = parameter_files.load_system(CONFIG / CASE)
    with pytest.raises(BagError, match='exists already'):
        BagWriter(tmp_path, system, lambda t: [20.0])
    with pytest.raises(BagError, match='unknown bag storage'):
        BagWriter(tmp_path / 'new', system, lambda t: [20.0], 'rosbag1')
