"""
The fields of the ``mooring_events`` messages, ROS-free (buoy_mooring_ros/interface/fields.py).

docs/interface.md, "Published topics": one DiagnosticArray per event time among the
events of one update, in the order found, one DiagnosticStatus (level OK) per event,
its numbers in ``repr``.  The node's and the bag's renderings of these fields are
test/test_renderings.py's; the node's messages against its detector test/test_ros_events.py's.
"""
import pytest

from buoy_mooring_ros.interface import fields
from buoy_mooring_ros.model.events import Event

pytestmark = pytest.mark.simulation

FOUND = [Event(2.0, 'a1', 1, 'slack_start', 0.0),
         Event(1.9 + 1e-12, 'a2', 0, 'snap', 1234.5 + 1 / 3),
         Event(2.0, 'a2', 2, 'slack_end', 3.25)]
"""One update's events: two at the tick's time, a snap at an earlier peak between them."""


def test_one_message_per_event_time_in_the_order_found():
    messages = fields.events(FOUND, lambda t: fields.header(t, 'world'))
    assert [fields.header(t, 'world') for t in (2.0, 1.9 + 1e-12)] == [
        message['header'] for message in messages]
    assert [[status['name'] for status in message['status']] for message in messages] == [
        ['a1/1', 'a2/2'], ['a2/0']]


def test_a_status_names_its_event_and_gives_its_numbers_back_to_the_bit():
    status = fields.event_status(FOUND[1])
    assert (status['level'], status['name'], status['message'], status['hardware_id']) == (
        fields.OK, 'a2/0', 'snap', 'a2')
    values = {pair['key']: pair['value'] for pair in status['values']}
    assert [pair['key'] for pair in status['values']] == ['line', 'segment', 'kind', 't',
                                                          'tension']
    assert values['line'] == 'a2' and values['segment'] == '0' and values['kind'] == 'snap'
    assert float(values['t']) == FOUND[1].t and float(values['tension']) == FOUND[1].tension
