"""
The node's input checks without a node (buoy_mooring_ros.ros.inputs).

Messages are built here and handed to :class:`InputChecks` and to the callbacks that
:func:`checked` makes; :class:`Rejections` runs on a fake clock.  The reasons are those
of docs/interface.md, "Subscribed topics".
"""
import math
import re
import threading

import numpy as np
import pytest

from buoy_mooring_ros.interface import limits
from buoy_mooring_ros.ros import inputs
from buoy_mooring_ros.ros.inputs import InputChecks
from buoy_mooring_ros.ros.inputs import InputError
from buoy_mooring_ros.ros.inputs import Rejections

pytestmark = pytest.mark.node


LIMITS = limits.LoadLimits(force=2e4, torque=1e4)


def checks():
    return InputChecks('world', 'buoy', depth=30.0, gravity=9.81, theory='stokes2',
                       limits=LIMITS)


def waves_message(rows):
    from std_msgs.msg import Float64MultiArray
    from std_msgs.msg import MultiArrayDimension

    rows = np.asarray(rows, dtype=float).reshape(-1, 4)
    message = Float64MultiArray(data=[float(v) for v in rows.ravel()])
    message.layout.dim = [MultiArrayDimension(label='component', size=len(rows),
                                              stride=rows.size),
                          MultiArrayDimension(label='field', size=4, stride=4)]
    return message


def stamped(kind, frame, values, field):
    message = kind()
    message.header.frame_id = frame
    target = getattr(message, field)
    target.x, target.y, target.z = (float(v) for v in values)
    return message


def test_good_messages_become_plain_values():
    from geometry_msgs.msg import PointStamped
    from geometry_msgs.msg import Vector3Stamped
    from geometry_msgs.msg import WrenchStamped

    check = checks()
    np.testing.assert_array_equal(check.waves(waves_message([1.0, 6.0, 0.0, 0.5])),
                                  [[1.0, 6.0, 0.0, 0.5]])
    np.testing.assert_array_equal(
        check.current(stamped(Vector3Stamped, 'world', (0.1, 0.2, 0.0), 'vector')),
        [0.1, 0.2, 0.0])
    wrench = WrenchStamped()
    wrench.header.frame_id = 'buoy'
    wrench.wrench.force.z = -3000.0
    force, torque, frame = check.wrench(wrench)
    assert force.tolist() == [0.0, 0.0, -3000.0] and torque.tolist() == [0.0] * 3
    assert frame == 'buoy'
    point = stamped(PointStamped, 'world', (3.0, 0.0, 0.0), 'point')
    position, stamp = check.end_point(point)
    assert position.tolist() == [3.0, 0.0, 0.0] and stamp is None
    point.header.stamp.sec = 5
    assert check.end_point(point)[1] == 5.0


@pytest.mark.parametrize('kind, values, frame, reason', [
    ('current', (math.nan, 0.0, 0.0), 'world', 'vector must be finite'),
    ('current', (0.5, 0.0, 0.0), 'buoy', 'unknown frame_id "buoy"'),
    ('end_point', (math.inf, 0.0, 0.0), 'world', 'point must be finite'),
    ('end_point', (1.0, 0.0, 0.0), 'map', 'unknown frame_id "map"'),
    ('end_point', (1.0, 0.0, -2.0), 'world', 'point: below the seabed (z = -2 m)'),
    # config's validators, as for the parameter file (the reported crashes of issue 11)
    ('end_point', (1.0, 0.0, 31.0), 'world', 'point: above the still water level'),
    ('end_point', (1e300, 0.0, 0.0), 'world', 'point: 1e+300 m from the origin'),
    ('current', (0.0, 1e6, 0.0), 'world', 'vector: speed 1e+06 m/s is above any current'),
])
def test_bad_messages_are_refused_naming_the_problem(kind, values, frame, reason):
    from geometry_msgs.msg import PointStamped
    from geometry_msgs.msg import Vector3Stamped

    message = (stamped(Vector3Stamped, frame, values, 'vector') if kind == 'current'
               else stamped(PointStamped, frame, values, 'point'))
    with pytest.raises(InputError, match=re.escape(reason)):
        getattr(checks(), kind)(message)


def test_a_sea_state_is_checked_as_the_model_builds_it():
    with pytest.raises(InputError, match=r'period must be > 0'):
        checks().waves(waves_message([1.0, 0.0, 0.0, 0.0]))
    check = checks()
    check.set_theory('airy')
    assert check.waves(waves_message([[1.0, 6.0, 0.0, 0.0]] * 2)).shape == (2, 4)


def test_a_rejection_is_counted_always_and_logged_once_per_kind_and_two_seconds():
    now, warnings = [0.0], []
    rejections = Rejections(warnings.append, lambda topic: f'/{topic}', lambda: now[0])
    assert rejections.reject('current', InputError('vector must be finite (got [nan])'))
    assert not rejections.reject('current', InputError('vector must be finite (got [inf])'))
    assert rejections.reject('current', InputError('unknown frame_id "buoy"'))
    assert rejections.reject('waves', InputError('vector must be finite (got [nan])'))
    now[0] = inputs.WARNING_THROTTLE
    assert rejections.reject('current', InputError('vector must be finite (got [1])'))
    assert rejections.count == 5
    assert warnings[0] == ('rejected a message on /current: vector must be finite (got [nan]); '
                           'the simulation goes on with the last good input')
    assert len(warnings) == 4


def test_rejections_from_many_threads_are_all_counted():
    rejections = Rejections(lambda text: None)

    def reject():
        for _ in range(500):
            rejections.reject('waves', InputError('bad'))
    threads = [threading.Thread(target=reject) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert rejections.count == 2000


def test_a_checked_callback_hands_good_values_on_and_counts_bad_ones():
    from geometry_msgs.msg import Vector3Stamped

    accepted, rejections = [], Rejections(lambda text: None)
    callback = inputs.checked(checks().current, rejections, 'current', accepted.append)
    callback(stamped(Vector3Stamped, 'world', (0.1, 0.0, 0.0), 'vector'))
    callback(stamped(Vector3Stamped, 'map', (0.1, 0.0, 0.0), 'vector'))
    assert [value.tolist() for value in accepted] == [[0.1, 0.0, 0.0]]
    assert rejections.count == 1


@pytest.mark.parametrize('rows, reason', [
    ([1e300, 6.0, 0.0, 0.0], 'waves[0]: height 1e+300 m is beyond the breaking limit'),
    ([0.3, 1e9, 0.0, 0.0], 'waves[0]: period 1e+09 s is outside'),
])
def test_sea_states_beyond_the_limits_of_the_depth_are_refused(rows, reason):
    """The wave of issue 11's crash (OverflowError in the node) is refused, and cached."""
    check = checks()
    for _ in range(2):      # the second time from the cache of check results
        with pytest.raises(InputError, match=re.escape(reason)):
            check.waves(waves_message(rows))


@pytest.mark.parametrize('force, torque, reason', [
    ((0.0, 1e9, 0.0), (0.0, 0.0, 0.0), 'wrench.force: magnitude 1e+09 N is above 2e+04 N'),
    ((1e15, 0.0, 0.0), (0.0, 0.0, 0.0), 'wrench.force: magnitude 1e+15 N'),
    ((0.0, 0.0, 0.0), (0.0, 0.0, 1e9), 'wrench.torque: magnitude 1e+09 N m is above'),
])
def test_wrenches_beyond_the_load_limits_are_refused(force, torque, reason):
    from geometry_msgs.msg import WrenchStamped

    message = WrenchStamped()
    message.header.frame_id = 'buoy'
    message.wrench.force.x, message.wrench.force.y, message.wrench.force.z = force
    message.wrench.torque.x, message.wrench.torque.y, message.wrench.torque.z = torque
    with pytest.raises(InputError, match=re.escape(reason)):
        checks().wrench(message)
