"""
The bad-parameter-file corpus (test/bad_parameter_files/): each file is refused by name.

Every file of the corpus is a complete parameter file (three §11 lines of four masses)
with one thing wrong, and says in its header what the refusal must name::

    # expect: line.a1.end_point        (the parameter; <file> for the file's own path)
    # reason: above the still water level   (words of the reason)
    # stage: startup                   (optional: refused at start-up, not by the schema)

The motion files that some of them name (``motion_*.csv``, buoy.prescribed.file) sit
beside them; the corpus is the ``*.yaml`` files.

Each file goes through ``parameter_files.load_system`` with ROS 2's rules (as the offline command
reads it, fast); a sample, one file per category and every start-up one, goes through
the real ``buoy-mooring-sim`` process, which must exit with status 2 and one line on
stderr, ``<parameter>: <reason>``, without a traceback, within a few seconds.

The node reads the files with the same reader and the same validation
(``motion_files.system_from_params``): every file goes through what the node does before
it publishes (its file check, its reading of the files and the validation, the start
state), in this process; a sample of five kinds (empty file, misspelt node name, a list
that rcl refuses, a value out of the water column, a bad motion file) through the
installed node process, which must exit with status 2 and print the
offline command's line.
"""
from pathlib import Path
import re
import subprocess

import pytest

from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.simulation import Simulation
from buoy_mooring_ros.testing import clean_env
from buoy_mooring_ros.testing import installed_executable
from buoy_mooring_ros.testing import offline_command

pytestmark = [pytest.mark.node, pytest.mark.usefixtures('compiled_model')]

CORPUS = Path(__file__).resolve().parent / 'bad_parameter_files'
FILES = sorted(CORPUS.glob('*.yaml'))
CATEGORIES = ('water_column', 'waves', 'masses', 'lines', 'loads', 'values', 'file', 'shape')
"""File name prefixes: what the corpus covers (issue 11, "Bad parameter files")."""
HANG_LIMIT = 120.0
"""s: a refusal takes ~2-4 s here (interpreter, imports, numba's cache; a start-up static
solve); a run still going after this hangs (as 100000 masses did, for minutes).  A
liveness bound, not a speed assertion: it leaves room for a loaded 2-core machine."""


def header(path: Path) -> dict:
    """Return the ``# key: value`` lines at the top of a corpus file (expect, reason, ...)."""
    text = path.read_bytes().decode('utf-8', errors='replace')
    return dict(re.findall(r'^# (expect|reason|stage): (.*)$', text, re.M))


def expected_parameter(path: Path) -> str:
    """Return the name that the message of ``path`` must start with."""
    expect = header(path)['expect']
    return str(path) if expect == '<file>' else expect


def category(path: Path) -> str:
    """Return the category of a corpus file (the prefix of its name)."""
    return next(c for c in CATEGORIES if path.stem.startswith(c + '_'))


def sample() -> list:
    """Return the files run as processes: the first of each category, every start-up one."""
    chosen = {}
    for path in FILES:
        chosen.setdefault(category(path), path)
    startup = [p for p in FILES if header(p).get('stage') == 'startup']
    return sorted(set(chosen.values()) | set(startup))


def test_the_corpus_covers_the_kinds_of_bad_file():
    assert len(FILES) >= 40, f'{len(FILES)} files in {CORPUS}'
    counts = {c: sum(category(p) == c for p in FILES) for c in CATEGORIES}
    assert all(n >= 3 for n in counts.values()), counts
    for path in FILES:
        fields = header(path)
        assert {'expect', 'reason'} <= set(fields), f'{path.name}: header {fields}'
    names = {p.stem for p in FILES}
    for case in ('file_empty', 'file_misspelt_node_name', 'file_unclosed_bracket'):
        assert case in names, f'{case} is missing from the corpus'


@pytest.mark.parametrize('path', FILES, ids=[p.stem for p in FILES])
def test_each_file_is_refused_naming_its_parameter(path):
    fields = header(path)
    if fields.get('stage') == 'startup':
        parameter_files.load_system(path, ros_rules=True)   # valid for the schema; refused later
        return
    with pytest.raises(schema.ConfigError) as error:
        parameter_files.load_system(path, ros_rules=True)
    message = str(error.value)
    assert error.value.parameter == expected_parameter(path), message
    assert message.startswith(expected_parameter(path) + ': '), message
    assert fields['reason'] in error.value.reason, message
    assert '\n' not in message, message


@pytest.mark.parametrize('path', sample(), ids=[p.stem for p in sample()])
def test_the_offline_command_refuses_with_one_line(path):
    done = subprocess.run(offline_command() + ['run', str(path), '--duration', '0.1', '--quiet'],
                          capture_output=True, text=True, timeout=HANG_LIMIT)
    assert done.returncode == 2, f'{path.name}: status {done.returncode}\n{done.stderr}'
    assert done.stdout == ''
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and 'Traceback' not in done.stderr, done.stderr
    assert lines[0].startswith(expected_parameter(path) + ': '), lines[0]
    if header(path).get('stage') != 'startup':
        assert header(path)['reason'] in lines[0], lines[0]


# --------------------------------------------------------------------- the node
NODE_SAMPLE = ('file_empty', 'file_misspelt_node_name', 'values_integer_and_double_in_one_list',
               'water_column_anchor_above_surface', 'file_motion_times_go_back')
"""Files run through the node process: one of each way the node refuses a file (its file
check: no section for the node, rcl's rules; the schema's validation; the motion file,
read by the node from the file's directory)."""


def node_start_up(path: Path) -> None:
    """
    Do with ``path`` what the node does before it publishes, in this process.

    ``main``'s check of the ``--params-file`` files, then (``MooringNode``) the reading
    of the node's sections, the validation and the start state.  Raises ConfigError.
    """
    from buoy_mooring_ros.ros import node
    from buoy_mooring_ros.ros import parameters

    node._check_parameter_files([str(path)])
    Simulation(motion_files.system_from_params(parameters.from_files([str(path)],
                                                                     node.NODE_NAME)))


@pytest.mark.parametrize('path', FILES, ids=[p.stem for p in FILES])
def test_the_node_refuses_each_file_naming_its_parameter(path):
    with pytest.raises(schema.ConfigError) as error:
        node_start_up(path)
    message = str(error.value)
    assert message.startswith(expected_parameter(path) + ': '), message
    if header(path).get('stage') != 'startup':
        assert header(path)['reason'] in error.value.reason, message
    assert '\n' not in message, message


@pytest.mark.parametrize('name', NODE_SAMPLE)
def test_the_node_process_exits_2_with_the_offline_line(name):
    from buoy_mooring_ros.ros.node import EXIT_BAD_PARAMETERS

    path = CORPUS / f'{name}.yaml'
    done = subprocess.run([str(installed_executable('mooring_node')), '--ros-args',
                           '--params-file', str(path)], env=clean_env(),
                          stdin=subprocess.DEVNULL, capture_output=True, text=True,
                          timeout=HANG_LIMIT)
    output = (done.stdout + done.stderr).strip()
    assert done.returncode == EXIT_BAD_PARAMETERS == 2, f'{name}: {done.returncode}\n{output}'
    lines = output.splitlines()
    assert len(lines) == 1 and 'Traceback' not in output, output
    with pytest.raises(schema.ConfigError) as offline:
        parameter_files.load_system(path, ros_rules=True)
    assert lines[0].endswith(f'[buoy_mooring]: {offline.value}'), lines[0]
