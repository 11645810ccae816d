"""Docstrings of the package, bench/, test/ and setup.py (ament_pep257, as in ros2/examples)."""
from pathlib import Path

from ament_pep257.main import main
import pytest

pytestmark = pytest.mark.packaging

REPO = Path(__file__).resolve().parents[1]
CHECKED = ['buoy_mooring_ros', 'bench', 'test', 'setup.py']


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257(monkeypatch):
    monkeypatch.chdir(REPO)
    paths = [name for name in CHECKED if (REPO / name).exists()]
    rc = main(argv=paths)
    assert rc == 0, 'Found code style errors / warnings'
