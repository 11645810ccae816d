"""
A surface buoy in the node (issue 27): config/surface_buoy.yaml as users start it.

The installed node, started on the shipped file in calm water (its waves taken out, its
current kept), publishes the buoy afloat where the static solve puts it (the offline
command's ``equilibrium``), and draws it as its hull, a cylinder of its diameter and
height (docs/interface.md, "Surface buoys", "markers").
"""
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros import simulation
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import equilibrium
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model.assembly import MooringModel
from buoy_mooring_ros.testing import ros_context
from buoy_mooring_ros.testing import running_node
from buoy_mooring_ros.testing import wait_for_message

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

FILE = Path(__file__).resolve().parents[1] / 'config' / 'surface_buoy.yaml'


def calm(tmp_path: Path) -> Path:
    """Return config/surface_buoy.yaml without its waves (the lines up to ``current``)."""
    text = FILE.read_text()
    path = tmp_path / 'surface_buoy_calm.yaml'
    path.write_text(text[:text.index('    waves:')] + text[text.index('    current:'):])
    return path


def test_the_node_floats_the_discus_where_the_static_solve_does(tmp_path):
    from geometry_msgs.msg import PoseStamped
    from visualization_msgs.msg import Marker
    from visualization_msgs.msg import MarkerArray

    path = calm(tmp_path)
    model = MooringModel(parameter_files.load_system(path, ros_rules=True))
    state = simulation.static_state(model)
    rest = outputs.snapshot(model, 0.0, state).position
    afloat = equilibrium.afloat(model, state)
    assert 0.0 < afloat['submerged_fraction'] < 1.0
    with running_node(path) as process, ros_context() as probe:
        pose = wait_for_message(probe, PoseStamped, '/buoy/pose', process=process)
        position = pose.pose.position
        # At rest in the current, the node's state is the solve's (it starts from it) but
        # for the drift of the dynamics from a residual of ~1e-7 N: far below 1 mm.
        np.testing.assert_allclose([position.x, position.y, position.z], rest, atol=1e-3)
        markers = wait_for_message(probe, MarkerArray, '/markers', process=process)
        (hull,) = [marker for marker in markers.markers if marker.ns == 'buoy']
        assert hull.type == Marker.CYLINDER
        assert [hull.scale.x, hull.scale.y, hull.scale.z] == [3.0, 3.0, 2.0]
        # its centre 0.4 m above G along the (nearly upright) axis
        assert hull.pose.position.z - position.z == pytest.approx(0.4, abs=0.01)
        assert process.stop() == 0, process.output()
