"""
MoorDyn v2 input files read and written (buoy_mooring_ros/moordyn/, issue 22).

The parser on a hand-written v2 file (every section, comments, vectors, IDs out of order)
against values worked out by hand from the documented mapping (docs/interface.md,
"MoorDyn input files"); each refused feature and each bad input named in one line with
the file, its line number and the field; round trips export -> import of every shipped
file and bench case, and import -> export -> import of the hand-written file; the two
subcommands of buoy-mooring-sim.
"""
import math
from pathlib import Path

import numpy as np
import pytest

from buoy_mooring_ros import moordyn
from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.interface import schema
from buoy_mooring_ros.model.system import SystemConfig
from buoy_mooring_ros.offline import cli

pytestmark = pytest.mark.simulation

REPO = Path(__file__).resolve().parents[1]
SHIPPED = sorted((REPO / 'config').glob('*.yaml')) + sorted((REPO / 'bench' / 'cases').glob(
    '*.yaml'))

RTOL = 1e-12
"""Relative tolerance of a value through a round trip.  Each conversion (EA = E pi d^2 / 4
and back, BA = C^S l and back, Ca = A / (rho V) and back, z -/+ depth) is at most four
floating-point operations (4 x 1.1e-16), and a segment length comes back through the sum
UnstrLen of up to 1000 segments and its division by NumSegs (1000 x 1.1e-16 = 1.1e-13):
1e-12 bounds both, far below any physical difference (the smallest stated conversion,
kBot d l, is exact to the same order)."""

HAND_WRITTEN = """MoorDyn v2 input file for the parser tests
a free buoy on two lines: a chain, and rope over chain with a clump at the joint
---------------------- LINE TYPES ----------------------------------
TypeName  Diam  Mass/m  EA     BA/-zeta  EI   Cd   Ca   CdAx  CaAx
(name)    (m)   (kg/m)  (N)    (N-s/-)   (N-m^2) (-) (-) (-) (-)
# the rope's damping is given as -zeta
rope      0.05  2.0     2.0e7  -0.5      0.0  1.6  1.0  0.05  0.0
chain     0.1   20.0    1.0e8  1000.0    0    1.2  1.0  0.4   0.5   # studless
---------------------- BODIES --------------------------------------
ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG* I* Volume CdA* Ca*
(#) (word) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)
1 Free 0 0 -20 0 0 0 1000 0|0|0.5 100|200|300 2.0 1.5|1.5|2.0 0.6
---------------------- POINTS -------------------------------------
ID Attachment X Y Z Mass Volume CdA Ca
(#) (word/ID) (m) (m) (m) (kg) (m^3) (m^2) (-)
4 Body1 -1.0 0.0 0.0 0 0 0 0
1 Fixed 60 0 -50 0 0 0 0
3 Free 30 0 -40 500 0.1 0.8 0.5    -- a clump
2 Body1 1.0 0.0 0.0 0 0 0 0
5 Fixed -60 0 -50 0 0 0 0
---------------------- LINES --------------------------------------
ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs
(#) (name) (ID) (ID) (m) (-) (-)
2 rope P3 P2 40.0 4 -
1 chain 1 3 30.0 6 p
3 chain Point5 4 70.0 5 -
---------------------- OPTIONS ------------------------------------
0.001 dtM - time step
2 writeLog
50.0 WtrDpth
1025.0 WtrDnsty
9.81 g
1.0e5 kBot
2.0e3 cBot
0.5 FrictionCoefficient
100 FricDamp
1.2 StatDynFricScale
---------------------- OUTPUTS ------------------------------------
FairTen1 FairTen2
END
------------------------- need this line --------------------------
"""


def write(tmp_path: Path, text: str, name: str = 'lines.dat') -> Path:
    """Write ``text`` as the MoorDyn file ``name`` in ``tmp_path``; return its path."""
    path = tmp_path / name
    path.write_text(text)
    return path


def line_of(text: str, start: str) -> int:
    """Return the 1-based number of the first line of ``text`` starting with ``start``."""
    return next(k for k, line in enumerate(text.splitlines(), 1) if line.startswith(start))


def test_hand_written_file_reads_as_the_mapping_says(tmp_path):
    flat, notes = moordyn.read_moordyn(write(tmp_path, HAND_WRITTEN))
    # the body: G = X0 + CG shifted by the depth; attachments relative to G
    assert flat['buoy.motion'] == 'free'
    assert flat['buoy.position'] == [0.0, 0.0, -20.0 + 0.5 + 50.0]
    assert flat['buoy.mass'] == 1000.0 and flat['buoy.volume'] == 2.0
    assert flat['buoy.inertia'] == [100.0, 200.0, 300.0]
    assert flat['buoy.drag_area'] == [1.5, 1.5, 2.0]
    assert flat['buoy.added_mass'] == pytest.approx([0.6 * 1025.0 * 2.0] * 3, rel=RTOL)
    assert flat['buoy.radius'] == pytest.approx((3.0 * 2.0 / (4.0 * math.pi)) ** (1 / 3),
                                                rel=RTOL)
    # chains from the buoy, in the order of the Body points: line 3, then lines 2 + 1
    assert flat['lines'] == ['l3', 'l2']
    assert flat['line.l3.attachment'] == [-1.0, 0.0, -0.5]
    assert flat['line.l3.end_point'] == [-60.0, 0.0, 0.0]
    assert flat['line.l3.length'] == 70.0 and flat['line.l3.masses'] == 4
    assert flat['line.l3.damping'] == pytest.approx(1000.0 / 14.0, rel=RTOL)  # BA / l
    # MoorDyn's structural damping acts on slack segments too
    assert flat['line.l3.slack_damping'] is True and flat['line.l2.slack_damping'] is True
    assert flat['line.l3.youngs_modulus'] == pytest.approx(1.0e8 / (math.pi * 0.01 / 4),
                                                           rel=RTOL)
    assert flat['line.l3.drag_tangential'] == 0.4
    assert flat['line.l3.added_mass_tangential'] == 0.5
    assert flat['line.l2.attachment'] == [1.0, 0.0, -0.5]
    assert flat['line.l2.sections'] == ['s2', 's1']     # from the buoy to the anchor
    assert flat['line.l2.section.s2.segments'] == 4
    assert flat['line.l2.section.s2.damping'] == pytest.approx(0.5 * math.sqrt(2.0e7 * 2.0),
                                                               rel=RTOL)   # zeta sqrt(EA m)
    assert flat['line.l2.section.s1.damping'] == pytest.approx(1000.0 / 5.0, rel=RTOL)
    assert flat['line.l2.bodies'] == ['p3']
    assert flat['line.l2.body.p3.arclength'] == 40.0
    assert flat['line.l2.body.p3.mass'] == 500.0
    assert flat['line.l2.body.p3.added_mass'] == pytest.approx(0.5 * 1025.0 * 0.1, rel=RTOL)
    # options: kBot and cBot on d l of the first line's segment at its anchor (0.1 x 14)
    assert flat['water.depth'] == 50.0 and flat['water.gravity'] == 9.81
    assert flat['seabed.stiffness'] == pytest.approx(1.0e5 * 1.4, rel=RTOL)
    assert flat['seabed.damping'] == pytest.approx(2.0e3 * 1.4, rel=RTOL)
    assert flat['seabed.friction.transverse'] == flat['seabed.friction.axial'] == 0.5
    assert flat['seabed.friction.damping'] == 100.0
    assert flat['seabed.friction.static_scale'] == 1.2
    joined = '\n'.join(notes)
    for expected in ('dtM, writeLog', 'OUTPUTS not used', 'POINTS IDs are not 1, 2',
                     'LINES IDs are not 1, 2', 'BA = -0.5 is -zeta', 'kBot and cBot'):
        assert expected in joined
    parameters.from_params(flat)


def replaced(old: str, new: str) -> str:
    """Return the hand-written file with its line starting ``old`` replaced by ``new``."""
    lines = HAND_WRITTEN.splitlines()
    index = line_of(HAND_WRITTEN, old) - 1
    lines[index] = new
    return '\n'.join(lines) + '\n'


def inserted(after: str, *new: str) -> str:
    """Return the hand-written file with the lines ``new`` after the one starting ``after``."""
    lines = HAND_WRITTEN.splitlines()
    index = line_of(HAND_WRITTEN, after)
    return '\n'.join(lines[:index] + list(new) + lines[index:]) + '\n'


RODS = ('---------------------- RODS ------------------', 'ID RodType Attachment Xa Ya Za Xb Yb '
        'Zb NumSegs RodOutputs', '(#) (name) (word/ID) (m) (m) (m) (m) (m) (m) (-) (-)',
        '1 rod Body1 0 0 -1 0 0 1 2 -')

REFUSED = {
    'rods': (inserted('1 Free', *RODS), '1 rod Body1', 'RODS: rods are not in the model'),
    'several bodies': (inserted('1 Free', '2 Free 0 0 -30 0 0 0 10 0 1 0.1 0 0'), '2 Free',
                       'several bodies'),
    'nonlinear EA': (replaced('chain ', 'chain 0.1 20.0 ea_table.txt 1000 0 1.2 1 0.4 0.5'),
                     'chain ', 'LINE TYPES EA: nonlinear EA table'),
    'VIV': (replaced('chain ', 'chain 0.1 20.0 1.0e8 1000 0 1.2 1 0.4 0.5 0.8'), 'chain ',
            'LINE TYPES Cl: VIV'),
    'bending': (replaced('chain ', 'chain 0.1 20.0 1.0e8 1000 5.0e3 1.2 1 0.4 0.5'), 'chain ',
                'LINE TYPES EI: bending stiffness'),
    'line between two free points': (
        inserted('5 Fixed', '6 Free 0 10 -30 0 0 0 0', '7 Free 0 20 -30 0 0 0 0').replace(
            '3 chain Point5 4 70.0 5 -', '3 chain Point5 4 70.0 5 -\n4 chain 6 7 10.0 2 -'),
        '6 Free', 'a free point on 1 lines'),
    'rotated body': (replaced('1 Free', '1 Free 0 0 -20 10 0 0 1000 0 100 2.0 1.5 0.6'),
                     '1 Free', 'BODIES r0 p0 y0'),
}


@pytest.mark.parametrize('feature', sorted(REFUSED))
def test_refused_feature_names_itself_the_file_and_its_line(tmp_path, feature):
    text, start, expected = REFUSED[feature]
    path = write(tmp_path, text)
    with pytest.raises(schema.ConfigError) as caught:
        moordyn.read_moordyn(path)
    message = str(caught.value)
    assert '\n' not in message
    assert message.startswith(f'{path}: line {line_of(text, start)}: '), message
    assert expected in message, message


def test_ignore_bending_drops_ei_with_a_note(tmp_path):
    text = REFUSED['bending'][0]
    flat, notes = moordyn.read_moordyn(write(tmp_path, text), ignore_bending=True)
    assert any('EI = 5000 N m^2 dropped' in note for note in notes)
    assert flat['line.l3.length'] == 70.0


FAILURE_HEAD = ('---------------------- FAILURE ----------------------',
                'FailureID  Point  Line(s)  FailTime  FailTen', '()  ()  (,)  (s or 0)  (N or 0)')


def with_failures(*rows: str) -> str:
    """Return the hand-written file with a FAILURE section of ``rows`` before OPTIONS."""
    return inserted('3 chain', *FAILURE_HEAD, *rows)


def test_failures_part_our_lines_at_the_segment_of_their_point(tmp_path):
    """
    MoorDyn-F's FAILURE rows: the line freed at a point parts at its segment there.

    Line 2 (rope, 4 segments) at the buoy's point 2 is segment 0 of our l2, and line 3
    (5 segments) at its anchor, point 5, is l3's last segment, 4.  FailTime becomes
    failure.time, FailTen the breaking load of the line (or of its section, below), with
    a note; and the parameters are the model's.
    """
    text = with_failures('1 2 2 30.0 0', '2 P5 3 0 2.0e5')
    flat, notes = moordyn.read_moordyn(write(tmp_path, text))
    assert flat['line.l2.failure.segment'] == 0 and flat['line.l2.failure.time'] == 30.0
    assert flat['line.l3.failure.segment'] == 4 and flat['line.l3.breaking_load'] == 2.0e5
    assert 'line.l3.failure.time' not in flat
    joined = '\n'.join(notes)
    assert 'FailTen 200000 N of line 3 at point 5 is line.l3.breaking_load' in joined
    system = parameters.from_params(flat)
    assert system.lines[1].failure.time == 30.0 and system.lines[0].rated.all()


def test_a_failure_of_a_section_sets_that_sections_breaking_load(tmp_path):
    """Line 1 (6 segments, after line 2's 4 in l2) at the clump's point 3: segment 4."""
    text = with_failures('1 3 1 0 5.0e4', '2 5 3 0 0')
    flat, notes = moordyn.read_moordyn(write(tmp_path, text))
    assert flat['line.l2.failure.segment'] == 4
    assert flat['line.l2.section.s1.breaking_load'] == 5.0e4
    assert 'line.l2.section.s2.breaking_load' not in flat
    assert any('FAILURE 2 has neither a time nor a tension: the line never parts' in note
               for note in notes)


FAILURES_REFUSED = {
    'several lines': ('1 3 1,2 0 5e4', 'FAILURE Line(s): 1,2: several lines freed together'),
    'not at that point': ('1 5 2 10 0', 'FAILURE Point: line 2 is not attached to point 5'),
    'a rod end': ('1 R1a 2 10 0', 'FAILURE Point: R1a: rods are not in the model'),
    'no such line': ('1 3 7 10 0', 'FAILURE Line(s): line 7 is not in LINES'),
}


@pytest.mark.parametrize('case', sorted(FAILURES_REFUSED) + ['twice'])
def test_bad_failures_are_one_line_naming_the_row(tmp_path, case):
    rows = (['1 2 2 30 0', '2 3 1 0 5e4'] if case == 'twice'
            else [FAILURES_REFUSED[case][0]])
    expected = ('FAILURE Line(s): line 1: a second failure of our line l2' if case == 'twice'
                else FAILURES_REFUSED[case][1])
    text = with_failures(*rows)
    path = write(tmp_path, text)
    with pytest.raises(schema.ConfigError) as caught:
        moordyn.read_moordyn(path)
    assert str(caught.value).startswith(f'{path}: line {line_of(text, rows[-1])}: {expected}'), \
        str(caught.value)


BAD = {
    'not a MoorDyn file': ('buoy_mooring:\n  ros__parameters: {lines: [a]}\n', None,
                           'not a MoorDyn input file: no LINES section'),
    'missing point': (replaced('1 chain', '1 chain 1 P9 30.0 6 p'), '1 chain',
                      'LINES AttachB: point 9 is not in POINTS'),
    'undefined type': (replaced('1 chain', '1 wire 1 3 30.0 6 p'), '1 wire',
                       "LINES LineType: type 'wire' is not defined in LINE TYPES"),
    'number that does not parse': (replaced('rope ', 'rope 0.05 2.0x 2.0e7 -0.5 0 1.6 1 0.05 0'),
                                   'rope ', "LINE TYPES Mass/m: '2.0x' is not a number"),
    'missing column': (replaced('2 rope', '2 rope P3 P2 40.0'), '2 rope',
                       'LINES NumSegs: missing'),
}


@pytest.mark.parametrize('case', sorted(BAD))
def test_bad_input_is_one_line_naming_file_line_and_field(tmp_path, case):
    text, start, expected = BAD[case]
    path = write(tmp_path, text)
    with pytest.raises(schema.ConfigError) as caught:
        moordyn.read_moordyn(path)
    message = str(caught.value)
    where = f'line {line_of(text, start)}: ' if start else ''
    assert message == f'{path}: {where}{expected}' or message.startswith(
        f'{path}: {where}{expected}'), message


def same_system(first: SystemConfig, second: SystemConfig) -> None:
    """Assert the physics of two systems agree within :data:`RTOL` (breaking loads aside)."""
    def close(a, b, what, atol=0.0):
        assert np.shape(a) == np.shape(b), what
        assert np.allclose(a, b, rtol=RTOL, atol=atol), (what, a, b)

    depth = first.water.depth
    for key in ('density', 'depth', 'gravity'):
        close(getattr(first.water, key), getattr(second.water, key), key)
    close(first.seabed_stiffness, second.seabed_stiffness, 'seabed.stiffness')
    close(first.seabed_damping, second.seabed_damping, 'seabed.damping')
    close(first.seabed_friction.coefficients, second.seabed_friction.coefficients, 'friction')
    one, two = first.buoy, second.buoy
    for key in ('mass', 'volume', 'inertia', 'added_mass', 'orientation'):
        close(getattr(one, key), getattr(two, key), f'buoy.{key}')
    close(one.position, two.position, 'buoy.position', atol=RTOL * depth)   # z + depth - depth
    close(one.drag_coefficient * one.drag_area, two.drag_coefficient * two.drag_area, 'CdA')
    close(one.rotational_drag_coefficient * one.surface_area * one.radius**3,
          two.rotational_drag_coefficient * two.surface_area * two.radius**3, 'rotational CdA')
    assert first.prescribed.motion == second.prescribed.motion
    assert len(first.lines) == len(second.lines)
    for a, b in zip(first.lines, second.lines):
        assert a.masses == b.masses, a.name
        for key in moordyn.PROPERTY_NAMES:
            close(getattr(a, key), getattr(b, key), f'{a.name} {key}')
        close(a.attachment, b.attachment, f'{a.name} attachment', atol=RTOL * depth)
        close(a.end_point, b.end_point, f'{a.name} end_point', atol=RTOL * depth)
        assert [body.node for body in a.bodies] == [body.node for body in b.bodies]
        for x, y in zip(a.bodies, b.bodies):
            for key in ('arclength', 'mass', 'volume', 'drag_area', 'added_mass'):
                close(getattr(x, key), getattr(y, key), f'{a.name} body {key}')


@pytest.mark.parametrize('path', SHIPPED, ids=lambda path: path.name)
def test_export_then_import_gives_the_same_system(tmp_path, path):
    system = motion_files.system_from_params(parameter_files.load_parameter_file(path))
    text = moordyn.write_moordyn(system, title=path.name)
    flat, _ = moordyn.read_moordyn(write(tmp_path, text))
    same_system(system, parameters.from_params(flat))


def test_import_export_import_gives_the_same_values(tmp_path):
    flat, _ = moordyn.read_moordyn(write(tmp_path, HAND_WRITTEN))
    again, _ = moordyn.read_moordyn(write(tmp_path, moordyn.write_moordyn(flat),
                                          'again.dat'))
    same_system(parameters.from_params(flat), parameters.from_params(again))
    # the rope's -zeta came back as the BA it stands for, the clump on its joint
    name = again['lines'][1]
    top = again[f'line.{name}.sections'][0]
    assert again[f'line.{name}.section.{top}.damping'] == pytest.approx(
        flat['line.l2.section.s2.damping'], rel=RTOL)
    body = again[f'line.{name}.bodies'][0]
    assert again[f'line.{name}.body.{body}.mass'] == 500.0
    assert again[f'line.{name}.body.{body}.arclength'] == 40.0


def test_vessel_points_without_a_body_are_a_prescribed_buoy_at_their_centroid(tmp_path):
    text = HAND_WRITTEN.replace('4 Body1 -1.0 0.0 0.0', '4 Vessel -1.0 0.0 -10.0').replace(
        '2 Body1 1.0 0.0 0.0', '2 Vessel 3.0 0.0 -10.0')
    lines = text.splitlines()
    start = line_of(text, '---------------------- BODIES')
    text = '\n'.join(lines[:start - 1] + lines[start + 3:]) + '\n'
    flat, notes = moordyn.read_moordyn(write(tmp_path, text))
    assert flat['buoy.motion'] == 'prescribed'
    assert flat['buoy.position'] == [1.0, 0.0, 40.0]
    assert flat['line.l3.attachment'] == [-2.0, 0.0, 0.0]
    assert any('no body' in note for note in notes)


def test_cli_import_writes_a_parameter_file_the_node_reads(tmp_path, capsys):
    source = write(tmp_path, HAND_WRITTEN)
    output = tmp_path / 'imported.yaml'
    assert cli.main(['import-moordyn', str(source), '-o', str(output)]) == 0
    assert 'not used' in capsys.readouterr().err
    params = parameter_files.load_parameter_file(output, ros_rules=True)
    flat, _ = moordyn.read_moordyn(source)
    same_system(parameters.from_params(params), parameters.from_params(flat))
    assert cli.main(['export-moordyn', str(output), '--set', 'water.depth=60.0']) == 0
    assert '60.0 WtrDpth' in capsys.readouterr().out


def test_cli_bad_file_exits_2_with_the_one_line(tmp_path, capsys):
    text, start, expected = BAD['missing point']
    path = write(tmp_path, text)
    assert cli.main(['import-moordyn', str(path)]) == cli.EXIT_USAGE
    err = capsys.readouterr().err
    assert err == f'{path}: line {line_of(text, start)}: {expected}\n'


@pytest.mark.parametrize('cda, translational, rotational', [
    ('2.0', [2.0, 2.0, 2.0], 2.0), ('2.0|0.5', [2.0, 2.0, 2.0], 0.5),
    ('1.5|1.5|2.0', [1.5, 1.5, 2.0], 0.0)])
def test_body_cda_forms_read_as_moordyn_reads_them(tmp_path, cda, translational, rotational):
    """One value is all six CdA, two are translational|rotational (MoorDyn 2.7's reading)."""
    text = HAND_WRITTEN.replace('2.0 1.5|1.5|2.0 0.6', f'2.0 {cda} 0.6')
    params, notes = moordyn.read_moordyn(write(tmp_path, text))
    buoy = parameters.from_params(params).buoy
    assert np.array_equal(buoy.drag_coefficient * buoy.drag_area, translational)
    assert math.isclose(buoy.rotational_drag_coefficient * buoy.surface_area
                        * buoy.radius**3, rotational, rel_tol=1e-12)   # module RTOL's reason
    assert any(moordyn.CDA_NOTE in note for note in notes) == (cda.count('|') == 2)


def test_export_writes_the_body_cda_forms_moordyn_reads_whole():
    """
    The buoy's CdA is two values (translational|rotational) when its axes agree, else six.

    MoorDyn 2.7.2 reads the first of 3 or 6 Body CdA values as 0 (measured:
    docs/benchmarks.md, "MoorDyn statics"); its OUTPUTS section holds no END, which
    MoorDyn-C reads as an output channel.
    """
    flat = parameter_files.load_parameter_files([REPO / 'config' / 'default.yaml'], 'buoy_mooring',
                                                ros_rules=True)
    body = body_row(moordyn.write_moordyn(flat))
    assert body[12] == '0.3534291735288517|0.0'
    text = moordyn.write_moordyn({**flat, 'buoy.drag_coefficient': [0.4, 0.4, 0.4]})
    assert body_row(text)[12] == '0.7068583470577035|0.0'     # 0.4 pi 0.75^2, exact in repr
    assert 'END' not in text.split('OUTPUTS')[1].split()
    uneven = {**flat, 'buoy.drag_coefficient': [0.2, 0.2, 0.4]}
    assert body_row(moordyn.write_moordyn(uneven))[12].count('|') == 5
    assert any(moordyn.CDA_NOTE in note for note in moordyn.export_notes(
        motion_files.system_from_params(uneven)))


def body_row(text: str) -> list:
    """Return the fields of the one BODIES row of a written MoorDyn file."""
    return text.split('BODIES')[1].splitlines()[3].split()


def test_export_says_which_lines_damp_only_while_taut():
    """The export names the lines that damp only while taut (MoorDyn damps slack ones)."""
    flat = parameter_files.load_parameter_file(
        REPO / 'config' / 'paper_11_three_lines_in_waves.yaml')    # C^S 5 N s/m, taut only
    notes = moordyn.export_notes(parameters.from_params(flat))
    assert any(note.startswith('structural damping of a1, a2, a3: MoorDyn damps slack')
               for note in notes), notes
    flat.update({f'line.{name}.slack_damping': True for name in ('a1', 'a2', 'a3')})
    notes = moordyn.export_notes(parameters.from_params(flat))
    assert not any(note.startswith('structural damping') for note in notes), notes


def test_export_says_that_failures_are_not_written(tmp_path):
    """MoorDyn-C has no FAILURE section: the export writes none and says so."""
    flat, _ = moordyn.read_moordyn(write(tmp_path, with_failures('1 2 2 30.0 0')))
    notes = moordyn.export_notes(parameters.from_params(flat))
    assert any(note.startswith('line failures of l2 not written') for note in notes), notes
    assert 'FAILURE' not in moordyn.write_moordyn(flat)
