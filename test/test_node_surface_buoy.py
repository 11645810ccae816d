"""
A surface buoy in the node (issue 27): config/surface_buoy.yaml as users start it.

The installed node, started on the shipped file in calm water (its waves taken out, its
current kept), publishes the buoy afloat where the static solve puts it (the offline
command's ``equilibrium``), and draws it as its hull, a cylinder of its diameter and
height (docs/interface.md, "Surface buoys", "markers"); on slack chains too, whose rest
in the current the solve finds by the dynamics.
"""
from pathlib import Path
import re
import time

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


def test_the_node_starts_slack_chains_in_the_current_at_rest(tmp_path):
    """
    The calm file on 160 m chains, 4 masses a line: the node starts where the solve does.

    Those chains have no rest state that Newton's method reaches in the current; the
    static solve takes the one the dynamics come to (docs/model.md, "A slack chain in a
    current"; offline in test_surface_buoy.py), where the buoy has drifted 24 m
    downstream.  The node starts from the same solve, and its buoy stays there: its first
    pose and one 3 s later are the offline solve's within 1e-3 m (Newton's residual there
    is 3e-8 N; offline, G moves about 1e-6 m over 60 s), and its start-up log says how
    long the dynamics took to get there (measured: 500 s in the node, 450 s offline in
    the test's environment: its OPENBLAS_CORETYPE, which the node's clean environment
    drops, picks another BLAS kernel whose rounding the dynamics near rest amplify; the
    two rests agree within the 1e-3 m).
    """
    from geometry_msgs.msg import PoseStamped

    path = calm(tmp_path)
    text = path.read_text().replace('length: 140.0', 'length: 160.0')
    path.write_text(text.replace('masses: 20', 'masses: 4'))
    model = MooringModel(parameter_files.load_system(path, ros_rules=True))
    solution = simulation.static_solution(model)
    rest = outputs.snapshot(model, 0.0, solution.state).position
    assert rest[0] > 10.0 and solution.relaxed > 0.0, (rest, solution.relaxed)
    with running_node(path) as process, ros_context() as probe:
        first = wait_for_message(probe, PoseStamped, '/buoy/pose', process=process)
        time.sleep(3.0)
        later = wait_for_message(probe, PoseStamped, '/buoy/pose', process=process)
        for pose in (first, later):
            position = pose.pose.position
            np.testing.assert_allclose([position.x, position.y, position.z], rest, atol=1e-3)
        assert re.search(r'initial state equilibrium \(the rest state in the current was '
                         r'reached by \d+ s of the dynamics', process.output()), process.output()
        assert process.stop() == 0, process.output()
