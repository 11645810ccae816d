"""
World-frame outputs of a state (buoy_mooring_ros.model.outputs).

The snapshot converts the paper's buoy-frame coordinates to the world frame; these
checks hold to round-off (1e-12 relative) for any state, here a tilted, moving buoy on
offset attachments.
"""
from pathlib import Path

import numpy as np

import pytest

from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.model import outputs
from buoy_mooring_ros.model import rotation
from buoy_mooring_ros.model.assembly import MooringModel

pytestmark = pytest.mark.model

PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'paper_11_three_lines_in_waves.yaml'


def tilted_snapshot() -> tuple:
    """Return (model, state, snapshot) of §11 with a tilted, turning buoy."""
    overrides = {'line.a1.attachment': [0.5, 0.1, -0.3], 'line.a2.attachment': [-0.2, 0.4, 0.1],
                 'buoy.orientation': [0.1, -0.2, 0.05, float(np.sqrt(1 - 0.0525))]}
    model = MooringModel(parameter_files.load_system(PARAMS, overrides))
    y = model.initial_state()
    rng = np.random.default_rng(3)
    y[model.n_q:] += rng.normal(0.0, 0.1, model.n_u)
    return model, y, outputs.snapshot(model, 1.0, y)


def test_nodes_start_at_the_attachments_and_end_at_the_end_points():
    """P_0 = G + C p and P_{n+1} is the end point, world frame."""
    model, y, snap = tilted_snapshot()
    c = rotation.matrix_from_quaternion(snap.orientation)
    for line in model.config.lines:
        nodes = snap.lines[line.name].nodes
        np.testing.assert_allclose(nodes[0], snap.position + c @ line.attachment, atol=1e-12)
        np.testing.assert_allclose(nodes[-1], line.end_point, atol=1e-12)
        assert nodes.shape == (line.masses + 2, 3)
        assert snap.lines[line.name].tensions.shape == (line.masses + 1,)


def test_line_moments_and_the_mooring_wrench_add_up():
    """Each line's moment is (P_0 - G) x F; the mooring wrench is their sum."""
    _, _, snap = tilted_snapshot()
    forces = np.array([line.fairlead_force for line in snap.lines.values()])
    moments = np.array([np.cross(line.nodes[0] - snap.position, line.fairlead_force)
                        for line in snap.lines.values()])
    np.testing.assert_allclose([line.moment for line in snap.lines.values()], moments,
                               atol=1e-12 * np.abs(moments).max())
    np.testing.assert_allclose(snap.mooring_force, forces.sum(0), rtol=1e-12)
    np.testing.assert_allclose(snap.mooring_moment, moments.sum(0),
                               atol=1e-12 * np.abs(moments).max())


def test_twist_in_both_frames_and_the_contract_layout():
    """Velocities: world = C body; the JSON snapshot has the contract's keys and order."""
    model, y, snap = tilted_snapshot()
    c = rotation.matrix_from_quaternion(snap.orientation)
    np.testing.assert_allclose(snap.velocity, c @ snap.velocity_body, atol=1e-12)
    np.testing.assert_allclose(snap.angular_velocity, c @ snap.angular_velocity_body,
                               atol=1e-12)
    document = snap.to_dict()
    assert list(document) == ['t', 'buoy', 'lines']
    assert list(document['buoy']) == ['position', 'orientation', 'velocity',
                                      'angular_velocity']
    assert list(document['lines']) == [line.name for line in model.config.lines]
    assert snap.is_finite()
