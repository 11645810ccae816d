"""
MoorDyn v2 input files: read into our flat parameters, and written from our system.

:func:`read_moordyn` reads a MoorDyn v2 input file (docs/interface.md, "MoorDyn input
files") and returns the flat parameters of the same system, with notes on what it did
not use; :func:`write_moordyn` writes a system as a MoorDyn v2 input file.  The file:

* sections start at a line holding ``---`` and a keyword (LINE TYPES / LINE DICTIONARY,
  BODIES / BODY LIST, POINTS / POINT LIST, LINES / LINE LIST, OPTIONS, OUTPUTS, MoorDyn-F's
  FAILURE, and the refused ROD TYPES, RODS); a table section has two header lines (column names,
  units) after its keyword; the text before the first section is free;
* a line starting with ``#`` is a comment, and so is the rest of a line from a ``#`` or
  ``--`` after a blank; fields are separated by blanks; ``a|b|c`` is a vector;
* a table row starts with its ID; lines name their points by ID (``3``, ``P3``, ``C3``,
  ``Point3``), in any order.  MoorDyn itself takes such a number as the row's position in
  the POINTS table: a file whose IDs are not 1, 2, ... in order is read by ID here, with
  a note.  The v1 sections (CONNECTION PROPERTIES, NODE PROPERTIES, LINE PROPERTIES) and
  the v1 line-type columns (Can, Cat, Cdn, Cdt) are refused: their columns differ.

The mapping (MoorDyn's z is 0 at the still water level, ours on the seabed, so z is
shifted by the depth; units SI):

* one Body is our buoy (Free: ``buoy.motion: free``, Coupled: ``prescribed``); its points
  (``Body1``) are the attachments, in the buoy frame relative to G (the body's reference
  point plus CG); a buoy's radius is that of the sphere of its Volume, its drag
  ``CdA`` = C_D^(i) A^(i) per axis (read with C_D = 1), its rotational ``CdA`` = C_omega A_B
  R_B^3 (all three equal), ``Ca`` = A_ii / (rho V_0);
* with no body, the Vessel (Coupled) points are the fairleads of a prescribed buoy at their
  centroid (radius 1 m, neutrally buoyant: its size and mass do not act while prescribed);
* Fixed points are end points (anchors); with a body, Coupled points are moving end points;
* each of our lines is a chain of MoorDyn lines from the buoy to an end point through
  Free points that join two lines: one MoorDyn line is a plain line (``masses`` =
  NumSegs - 1), several are ``line.<l>.sections`` (``segments`` = NumSegs), and a joint
  with mass, volume or drag is a point body (``line.<l>.bodies``) there;
* line types: Diam -> ``diameter``, Mass/m -> ``mass_per_length``, EA -> ``youngs_modulus``
  = EA / (pi d^2 / 4), BA (N s, MoorDyn's damping force BA times the strain rate) ->
  ``damping`` C^S = BA / l (N s/m, times our stretch rate; l the segment length
  UnstrLen / NumSegs), BA = -zeta -> C^S = zeta sqrt(EA Mass/m) (MoorDyn's
  c = zeta l sqrt(E rho) on the area), Cd -> ``drag_normal``, CdAx ->
  ``drag_tangential``, Ca -> ``added_mass_normal``, CaAx -> ``added_mass_tangential``;
  every line gets ``slack_damping`` true, as MoorDyn's damping acts on slack segments
  too (the export notes a line that damps only while taut);
* options: WtrDpth, WtrDnsty (or rho), g; kBot (Pa/m) and cBot (Pa s/m) act on the contact
  area d l of a node: ``seabed.stiffness`` = kBot d l and ``seabed.damping`` = cBot d l,
  with d and l of the segment at the end point of the first line (one value for the
  whole seabed here; a note says so when other lines differ); FrictionCoefficient ->
  ``seabed.friction.transverse`` and ``axial`` (MoorDyn-C's one coefficient; MoorDyn-F's
  MU_KT and MU_KA are read too), FricDamp (or CV) -> ``seabed.friction.damping``,
  StatDynFricScale (or MC) -> ``seabed.friction.static_scale``.  Unset, MoorDyn's
  defaults: g 9.8, rho 1025, kBot 3e6, cBot 3e5, the depth of the lowest point.

* FAILURE (MoorDyn-F: FailureID, Point, Line(s), FailTime, FailTen): a row that frees one
  line from a point at one of its ends parts our line at that line's segment at the point
  (``line.<l>.failure.segment``), at FailTime > 0 (``failure.time``) or when the tension
  reaches FailTen > 0 (``breaking_load`` of the line, or of its section: every segment of
  it parts at that tension here, where it is reached first, with a note; MoorDyn-F checks
  the tension at the point), whichever comes first, as in MoorDyn-F.  Several lines in one
  row (MoorDyn keeps them joined at a free point) and a second failure of one of our
  lines are refused.  MoorDyn-C has no FAILURE section, and the export writes none.

Refused, with one line naming the feature, the file and its line: rods, several bodies,
a Fixed body or a rotated one, lines that do not make a chain from the buoy to an end
point (e.g. between two free points), nonlinear EA or damping tables, VIV, point forces,
negative UnstrLen, EI != 0 unless ``ignore_bending``.  Options that only tune MoorDyn's
solver (:data:`SOLVER_OPTIONS`) and the outputs are reported once as not used.

It sits in the simulation layer, above the interface's parameter files
(:mod:`buoy_mooring_ros.interface.parameter_files`): the model reads no files.

The modules: :mod:`~buoy_mooring_ros.moordyn.format` (the file model: sections, rows,
the errors with file and line, the shared tables), :mod:`~buoy_mooring_ros.moordyn.tables`
(each table section read and checked), :mod:`~buoy_mooring_ros.moordyn.read` and
:mod:`~buoy_mooring_ros.moordyn.write`.
"""

from buoy_mooring_ros.moordyn.format import CDA_NOTE, parse, SOLVER_OPTIONS
from buoy_mooring_ros.moordyn.read import read_moordyn
from buoy_mooring_ros.moordyn.write import export_notes, pieces, PROPERTY_NAMES, write_moordyn

__all__ = ['CDA_NOTE', 'export_notes', 'parse', 'pieces', 'PROPERTY_NAMES', 'read_moordyn',
           'SOLVER_OPTIONS', 'write_moordyn']
