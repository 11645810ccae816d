"""
Write the standard moorings of bench/cases/standard/ (issue #21): their anchor radii.

Each case is three lines at 120 degrees, held either at the fairleads of a vessel (a
prescribed buoy, G at the still water level, the fairleads 10 m from G) or by a free
submerged buoy.  The anchor radius of each prescribed case is the one at which the
elastic catenary with touchdown (``model/seabed_catenary.py``, the line as the static
solve sees it: ``equilibrium.catenary_line``) has the case's share of its unstretched
length on the seabed; for the free buoy, the lines' vertical pull balances the buoy's
net buoyancy with G at its target height, which sets the grounded share.  The header of
each file states that share (``Grounded share of each line at rest: ...``), which
test/test_standard_moorings.py checks on the lumped-mass solve.

The seabed spring of each file lets its heaviest lumped mass rest at most
:data:`REST_DEPTH` deep (k_E >= w l / REST_DEPTH), its damping is :data:`SEABED_DAMPING`
of the critical damping 2 sqrt(k_E m) of that mass, and the structural damping of the
chain is :data:`LINE_DAMPING` of the critical damping of a segment (2 sqrt(EA/l m l)
= 2 sqrt(EA m'), the same for every segment length).

Run from the repository root, after a change of the cases below::

    .venv/bin/python bench/standard_cases.py
"""
from dataclasses import dataclass, field
import math
from pathlib import Path
import sys
import tempfile
from typing import Dict, List, Optional, Tuple

from scipy import optimize

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from buoy_mooring_ros.interface import parameter_files  # noqa: E402
from buoy_mooring_ros.model import catalogue  # noqa: E402
from buoy_mooring_ros.model import equilibrium  # noqa: E402
from buoy_mooring_ros.model import seabed_catenary  # noqa: E402
from buoy_mooring_ros.model.assembly import MooringModel  # noqa: E402

OUT = Path(__file__).resolve().parent / 'cases' / 'standard'
REST_DEPTH = 0.02
"""m: largest depth at which a grounded lumped mass rests in the seabed spring."""
SEABED_DAMPING = 0.5
"""Share of the critical damping of the heaviest grounded mass on the seabed spring."""
LINE_DAMPING = 0.05
"""Share of the critical axial damping of a chain segment."""
FAIRLEAD = 10.0
"""m: horizontal distance of a vessel's fairleads from G."""
SUSPENDED_PER_DEPTH = 1.5
"""Suspended length / depth of the plain chain catenaries (a fairlead angle of about
23 degrees from the vertical): the line length is this times the depth / (1 - share)."""
WATER = 1025.0
GRAVITY = 9.81


@dataclass
class Case:
    """One standard mooring: what its file says and what the anchor radius is solved for."""

    name: str
    title: str                      # the header's first sentence
    depth: float                    # m
    lines: Dict[str, str]           # YAML of one line (without end_point, attachment)
    length: float                   # m, unstretched, of each line
    heaviest: Tuple[float, float]   # (w l N, m l kg) of the heaviest lumped mass
    chain: Tuple[float, float]      # (EA N, m' kg/m) of the chain (structural damping)
    share: Optional[float] = None   # grounded share to solve the anchor radius for
    buoy: Optional[dict] = None     # free buoy: radius, mass, height of G; else vessel
    anchor_radius: float = 0.0      # m, from G (solved)
    notes: List[str] = field(default_factory=list)


def chain(d: float) -> catalogue.LineProperties:
    """Return the catalogue's studless chain of nominal diameter ``d`` (m)."""
    return catalogue.line_properties('studless_chain', d)


def submerged(props: catalogue.LineProperties) -> float:
    """Return the submerged weight per length (N/m) of a catalogue line."""
    return (props.mass_per_length - WATER * math.pi / 4 * props.diameter**2) * GRAVITY


def plain_chain(depth: float, share: float, d: float, masses: int) -> Case:
    """Return a vessel's plain chain catenary with ``share`` of each line on the seabed."""
    length = round(SUSPENDED_PER_DEPTH * depth / (1.0 - share), -1)
    props = chain(d)
    segment = length / (masses + 1)
    line = (f'type: studless_chain\nnominal_diameter: {d}\nlength: {length:g}\n'
            f'masses: {masses}\n')
    return Case(f'chain_{depth:g}m_{round(100 * share)}', f'A chain catenary in {depth:g} m '
                f'of water with about {round(100 * share)} % of each line on the seabed',
                depth, {'line': line}, length,
                (submerged(props) * segment, props.mass_per_length * segment),
                (props.axial_stiffness, props.mass_per_length), share)


def cases() -> List[Case]:
    """Return the standard moorings."""
    grid = [plain_chain(depth, share, d, masses)
            for depth, d in ((50.0, 0.1), (200.0, 0.12), (600.0, 0.14))
            for share, masses in ((0.3, 40), (0.6, 60), (0.9, 150))]
    top, poly, bottom = chain(0.1), catalogue.line_properties('polyester', 0.16), chain(0.1)
    sections = Case(
        'chain_polyester_chain_200m', 'A chain-polyester-chain mooring in 200 m of water: '
        '50 m of 100 mm studless chain at the fairlead, 400 m of 160 mm polyester and '
        '400 m of 100 mm studless chain to the anchor, about a quarter of each line on the '
        'seabed', 200.0,
        {'line': 'sections: [top_chain, polyester, bottom_chain]\nsection:\n'
                 '  top_chain: {length: 50.0, segments: 5, type: studless_chain, '
                 'nominal_diameter: 0.1,\n'
                 '             damping: DAMPING}\n'
                 '  polyester: {length: 400.0, segments: 20, type: polyester, '
                 'nominal_diameter: 0.16,\n'
                 '             damping: ROPE_DAMPING}\n'
                 '  bottom_chain: {length: 400.0, segments: 40, type: studless_chain, '
                 'nominal_diameter: 0.1,\n'
                 '                damping: DAMPING}\n'},
        850.0, (submerged(bottom) * 10.0, bottom.mass_per_length * 10.0),
        (top.axial_stiffness, top.mass_per_length), 0.25)
    sections.notes.append(f'polyester: {poly.mass_per_length:.1f} kg/m, E A '
                          f'{poly.axial_stiffness:.3g} N')
    clump_chain = chain(0.1)
    clump = Case(
        'clump_weight_100m', 'A chain catenary with a clump weight in 100 m of water: 500 m '
        'of 100 mm studless chain with a 10 t clump (1.3 m^3 of steel) 300 m from the '
        'fairlead, suspended, the line touching down 150 m from the anchor (30 %)', 100.0,
        {'line': 'type: studless_chain\nnominal_diameter: 0.1\nlength: 500.0\nmasses: 49\n'
                 'bodies: [clump]\nbody:\n'
                 '  clump: {arclength: 300.0, mass: 10000.0, volume: 1.3, drag_area: 1.0}\n'},
        500.0, ((10000.0 - WATER * 1.3) * GRAVITY, 10000.0),
        (clump_chain.axial_stiffness, clump_chain.mass_per_length), 0.3)
    float_chain = chain(0.12)
    float_line = Case(
        'midwater_float_200m', 'A chain catenary with a mid-water float in 200 m of water: '
        '800 m of 120 mm studless chain with a float of 20 m^3 (4 t, 162 kN of net '
        'buoyancy) 250 m from the fairlead, the line touching down 240 m from the anchor '
        '(30 %)', 200.0,
        {'line': 'type: studless_chain\nnominal_diameter: 0.12\nlength: 800.0\nmasses: 79\n'
                 'bodies: [float]\nbody:\n'
                 '  float: {arclength: 250.0, mass: 4000.0, volume: 20.0, drag_area: 10.0}\n'},
        800.0, (submerged(float_chain) * 10.0, float_chain.mass_per_length * 10.0),
        (float_chain.axial_stiffness, float_chain.mass_per_length), 0.3)
    buoy_chain = chain(0.076)
    free = Case(
        'free_buoy_chain_100m', 'A free submerged buoy on three chain catenaries in 100 m '
        'of water: a sphere of radius 3 m and 40 t (net buoyancy 745 kN), G 20 m below the '
        'still water level, on 500 m of 76 mm studless chain per line, attached at its '
        'equator', 100.0,
        {'line': 'type: studless_chain\nnominal_diameter: 0.076\nlength: 500.0\n'
                 'masses: 49\n'},
        500.0, (submerged(buoy_chain) * 10.0, buoy_chain.mass_per_length * 10.0),
        (buoy_chain.axial_stiffness, buoy_chain.mass_per_length),
        buoy={'radius': 3.0, 'mass': 40000.0, 'height': 80.0})
    return grid + [sections, clump, float_line, free]


def _round_up(value: float) -> float:
    """Return ``value`` rounded up to two significant digits."""
    scale = 10.0 ** (math.floor(math.log10(value)) - 1)
    return math.ceil(value / scale) * scale


def yaml_text(case: Case, radius: float) -> str:
    """Return the parameter file of ``case`` with the anchors ``radius`` (m) from G."""
    weight, mass = case.heaviest
    stiffness = _round_up(weight / REST_DEPTH)
    damping = _round_up(SEABED_DAMPING * 2.0 * math.sqrt(stiffness * mass))
    line_damping = _round_up(LINE_DAMPING * 2.0 * math.sqrt(case.chain[0] * case.chain[1]))
    rope = catalogue.line_properties('polyester', 0.16)
    rope_damping = _round_up(LINE_DAMPING * 2.0 * math.sqrt(rope.axial_stiffness
                                                            * rope.mass_per_length))
    if case.buoy is None:
        arm, height = FAIRLEAD, case.depth
        buoy = (f'      motion: prescribed\n      radius: 5.0\n      mass: 3.0e5\n'
                f'      position: [0.0, 0.0, {case.depth:.1f}]\n')
    else:
        arm, height = case.buoy['radius'], case.buoy['height']
        buoy = (f'      radius: {case.buoy["radius"]:.1f}\n      mass: {case.buoy["mass"]:.1f}\n'
                f'      drag_coefficient: [0.5, 0.5, 0.5]\n'
                f'      position: [0.0, 0.0, {height:.1f}]        # guess for the static solve\n')
    lines = []
    for k in range(3):
        angle = 2.0 * math.pi * k / 3.0
        c, s = math.cos(angle), math.sin(angle)
        text = case.lines['line'].replace('ROPE_DAMPING', f'{rope_damping:.2e}')
        text = text.replace('DAMPING', f'{line_damping:.2e}')
        if 'sections' not in text:
            text += f'damping: {line_damping:.2e}\n'
        body = ''.join(f'        {row}\n' for row in text.splitlines())
        lines.append(f'      l{k + 1}:\n{body}'
                     f'        attachment: [{arm * c:.6f}, {arm * s:.6f}, 0.0]\n'
                     f'        end_point: [{radius * c:.6f}, {radius * s:.6f}, 0.0]\n')
    return ('buoy_mooring:\n  ros__parameters:\n    initial_state: equilibrium\n'
            f'    water:\n      density: {WATER:.1f}\n      depth: {case.depth:.1f}\n'
            f'      gravity: {GRAVITY}\n'
            f'    seabed:\n      stiffness: {stiffness:.2e}\n      damping: {damping:.2e}\n'
            f'    buoy:\n{buoy}    lines: [l1, l2, l3]\n    line:\n' + ''.join(lines))


def model_of(case: Case, radius: float) -> MooringModel:
    """Return the model of ``case`` with the anchors ``radius`` (m) from G."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / 'case.yaml'
        path.write_text(yaml_text(case, radius))
        return MooringModel(parameter_files.load_system(path))


def line_shape(case: Case) -> seabed_catenary.Line:
    """Return line l1 of ``case`` as the static solve's catenary sees it."""
    return equilibrium.catenary_line(model_of(case, 0.9 * case.length), 0)


def solve_radius(case: Case) -> Tuple[float, float]:
    """Return (anchor radius m, grounded share) of ``case`` (module docstring)."""
    shape = line_shape(case)
    total = shape.total_length
    if case.buoy is None:
        def miss(x):
            return seabed_catenary.solve(shape, x, case.depth, True).grounded / total \
                - case.share
        x = optimize.brentq(miss, 0.5 * total, total, xtol=1e-9)
        return FAIRLEAD + x, case.share
    model = model_of(case, 0.9 * case.length)
    lift = -model.buoy.net_weight / 3.0      # N, up, each line's share
    height = case.buoy['height']

    def pull(x):
        return seabed_catenary.solve(shape, x, height, True).vertical - lift
    x = optimize.brentq(pull, 0.3 * total, total, xtol=1e-9)
    grounded = seabed_catenary.solve(shape, x, height, True).grounded
    return case.buoy['radius'] + x, grounded / total


def header(case: Case, radius: float, share: float) -> str:
    """Return the header comment of ``case``'s file."""
    weight, _ = case.heaviest
    text = (f'{case.title}.  Three lines at 120 degrees, anchored {radius:.2f} m from G on '
            'the seabed.  ')
    if case.buoy is None:
        text += ("Hung from a vessel: the buoy is prescribed (the vessel's point, G at "
                 f'the still water level), the fairleads {FAIRLEAD:g} m from G.  ')
    text += (f'Grounded share of each line at rest: {share:.3f} (the elastic catenary '
             'with touchdown of model/seabed_catenary.py; bench/standard_cases.py solved '
             'the anchor radius or the share).  No waves, no current.  The seabed spring '
             f'lets the heaviest lumped mass ({weight / 1e3:.3g} kN under water) rest at '
             f'most {100 * REST_DEPTH:g} cm deep; its damping is about half the critical '
             'damping of that mass on it; the line damping is about 5 % of the critical '
             'axial damping of a segment.  Started `equilibrium` (docs/model.md, "Static '
             'solve with touchdown").')
    for note in case.notes:
        text += f'  {note[0].upper()}{note[1:]}.'
    words, rows, row = text.split(), [], '#'
    for word in words:
        if len(row) + 1 + len(word) > 92:
            rows.append(row)
            row = '#'
        row += ' ' + word
    rows.append(row)
    return '\n'.join(rows) + '\n'


def main() -> None:
    """Write every standard case's file."""
    OUT.mkdir(parents=True, exist_ok=True)
    for case in cases():
        radius, share = solve_radius(case)
        (OUT / f'{case.name}.yaml').write_text(header(case, radius, share)
                                               + yaml_text(case, radius))
        print(f'{case.name}: anchor radius {radius:.2f} m, grounded share {share:.3f}')


if __name__ == '__main__':
    main()
