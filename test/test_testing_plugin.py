"""
The package's pytest plugin (buoy_mooring_ros.testing) and the README's example test.

The example is cut out of README.md and run by a pytest of its own in a subprocess, in
an empty directory and a clean environment, as a user who copied it would run it: it
finds the plugin through the installed package's entry point, not through this
project's conftest.
"""
import importlib.metadata
from pathlib import Path
import subprocess
import sys

import pytest

from buoy_mooring_ros import testing

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

BEGIN, END = '<!-- plugin example: begin -->\n```python\n', '```\n<!-- plugin example: end -->'
EXAMPLE_TIMEOUT = 240.0     # s: a pytest start, a node start, two static solves


def readme_example(repo: Path) -> str:
    """Return the example test of README.md ("Testing with the node")."""
    text = (repo / 'README.md').read_text()
    return text[text.index(BEGIN) + len(BEGIN):text.index(END)]


def test_the_plugin_is_registered_by_the_installed_package():
    entry_points = importlib.metadata.entry_points(group='pytest11')
    assert {(e.name, e.value) for e in entry_points if e.name.startswith('buoy_mooring_ros')} == {
        ('buoy_mooring_ros.testing', 'buoy_mooring_ros.testing')}


def test_its_fixtures_are_available_here(ros_domain):
    assert ros_domain == testing.ros_domain_id()


def test_a_started_node_gets_a_clean_environment_on_the_process_domain(monkeypatch):
    monkeypatch.setenv(testing.WHEELS_BOOTSTRAP, '1')
    monkeypatch.setenv('LD_LIBRARY_PATH', '/elsewhere/lib')
    monkeypatch.setenv('PYTHONPATH', '/elsewhere/site-packages')
    env = testing.clean_env(EXTRA='1')
    assert testing.WHEELS_BOOTSTRAP not in env
    assert 'LD_LIBRARY_PATH' not in env and 'PYTHONPATH' not in env
    assert env['ROS_DOMAIN_ID'] == str(testing.ros_domain_id())
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert env['EXTRA'] == '1'
    assert testing.ros_domain_id() in testing.DOMAIN_IDS


def test_another_test_process_claims_another_domain():
    mine = testing.ros_domain_id()
    code = 'from buoy_mooring_ros import testing; print(testing.ros_domain_id())'
    other = subprocess.run([sys.executable, '-c', code], env=testing.clean_env(),
                           capture_output=True, text=True, timeout=120, check=True)
    assert int(other.stdout.split()[-1]) != mine


def test_the_readme_example_runs_as_a_user_would_run_it(repo, tmp_path):
    example = readme_example(repo)
    assert 'def test_' in example and 'mooring_node' in example
    (tmp_path / 'test_my_buoy.py').write_text(example)
    result = subprocess.run(
        [sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider', 'test_my_buoy.py'],
        cwd=tmp_path, env=testing.clean_env(), stdin=subprocess.DEVNULL,
        capture_output=True, text=True, timeout=EXAMPLE_TIMEOUT)
    assert result.returncode == 0, f'{result.stdout}\n{result.stderr}'
    assert '1 passed' in result.stdout, result.stdout


def test_wait_quiet_fails_on_a_topic_that_goes_on_and_counts_once_it_stopped():
    """Recorder.wait_quiet: what the node tests use to let messages in flight arrive."""
    from std_msgs.msg import String

    with testing.ros_context() as probe:
        recorder = testing.Recorder(probe, {'/quiet_check': String})
        publisher = probe.create_publisher(String, '/quiet_check', 10)
        timer = probe.create_timer(0.02, lambda: publisher.publish(String(data='tick')))
        recorder.wait_count('/quiet_check', 1, 30.0)        # matched and flowing
        # published every 20 ms by the executor that waits: never quiet for 1 s within 3 s
        # unless this process is held off the CPU for a second
        with pytest.raises(AssertionError, match='/quiet_check not quiet for 1 s'):
            recorder.wait_quiet('/quiet_check', 1.0, 3.0)
        probe.destroy_timer(timer)
        count = recorder.wait_quiet('/quiet_check', 0.2, 10.0)
        recorder.spin(0.3)
        assert len(recorder.messages['/quiet_check']) == count
