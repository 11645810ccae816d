"""
Code style of the package, bench/, test/ and setup.py (ament_flake8, as in ros2/examples).

The configuration is ament_flake8's own plus ``application-import-names`` (setup.cfg).
"""
from pathlib import Path

from ament_flake8.main import main_with_errors
import pytest

pytestmark = pytest.mark.packaging

REPO = Path(__file__).resolve().parents[1]
CHECKED = ['buoy_mooring_ros', 'bench', 'test', 'setup.py']


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8(monkeypatch):
    monkeypatch.chdir(REPO)
    paths = [name for name in CHECKED if (REPO / name).exists()]
    rc, errors = main_with_errors(argv=['--config', str(REPO / 'setup.cfg'), *paths])
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
