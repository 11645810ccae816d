"""
Lines in heaps, started by the node at rest (docs/model.md, "Slack lines and heaps").

config/seabed_friction.yaml as users would push it: 20 masses a line, calm water, no
current, 3 kN towards two of its anchors, so that a2 and a3 hang plumb from the buoy
into heaps on the seabed.  The static solve of this case failed before the plumb heap
and the kink-aware Newton steps of the static solve (the node then refused to start:
``initial_state`` could not be built); the installed node now starts from it and keeps
it.
"""
from pathlib import Path
import time

import numpy as np
import pytest

from buoy_mooring_ros import simulation
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import wait_for_message

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

FILE = Path(__file__).resolve().parents[1] / 'config' / 'seabed_friction.yaml'


def heaps(tmp_path: Path) -> Path:
    """Return the file with 20 masses a line, no waves or current, pushed 3 kN to -x."""
    text = FILE.read_text().replace('masses: 15', 'masses: 20')
    still = ('    current: [0.0, 0.0, 0.0]\n'
             '    external:\n'
             '      force: [-3000.0, 0.0, 0.0]\n')
    path = tmp_path / 'seabed_friction_heaps.yaml'
    path.write_text(text[:text.index('    waves:')] + still)
    return path


def test_the_node_starts_and_holds_heaps_at_rest(tmp_path):
    """
    The node's first pose and line nodes are the static solve's, and stay so.

    Tolerance: the node starts from the static state, whose residual is below 1e-9 of
    the 3e3 N force scale (3e-6 N); on the heaps' weakest direction, 33 N/m (a hanging
    mass off the plumb, the test of test_settle_touchdown), that moves a mass by 1e-7 m,
    far below the 1e-3 m asserted here over 3 s of paced run (as the surface buoy's
    node test).  a2's hanging nodes lie plumb below its fairlead within the same 1e-3 m.
    """
    from geometry_msgs.msg import PoseArray
    from geometry_msgs.msg import PoseStamped

    path = heaps(tmp_path)
    model = MooringModel(parameter_files.load_system(path, ros_rules=True))
    rest = outputs.snapshot(model, 0.0, simulation.static_state(model))
    with running_node(path) as process, ros_context() as probe:
        first = wait_for_message(probe, PoseStamped, '/buoy/pose', process=process)
        nodes = wait_for_message(probe, PoseArray, '/lines/a2/nodes', process=process)
        time.sleep(3.0)
        later = wait_for_message(probe, PoseStamped, '/buoy/pose', process=process)
        for pose in (first, later):
            position = pose.pose.position
            np.testing.assert_allclose([position.x, position.y, position.z], rest.position,
                                       atol=1e-3)
        published = np.array([[p.position.x, p.position.y, p.position.z] for p in nodes.poses])
        np.testing.assert_allclose(published, rest.lines['a2'].nodes, atol=1e-3)
        hanging = published[1:][published[1:, 2] > 0.0]
        assert len(hanging) >= 3, published
        np.testing.assert_allclose(hanging[:, :2], np.broadcast_to(published[0, :2], (
            len(hanging), 2)), atol=1e-3)
        assert process.stop() == 0, process.output()
