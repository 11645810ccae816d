"""
ROS parameters of the node, built from the parameter schema (``interface.schema.*_PARAMETERS``).

The node and the offline command must accept and reject exactly the same files, so the
node validates with :func:`~buoy_mooring_ros.interface.parameters.from_params` on the
flat dictionary of everything it was given (``--params-file`` and ``-p`` overrides),
before it declares anything.  It then
declares each parameter of the schema, with a descriptor made from its
:class:`~buoy_mooring_ros.interface.schema.ParameterSpec` (unit, meaning, range, choices),
holding the given value or the default.  Parameters marked ``runtime`` in the schema may be
set while the node runs; all others are read-only.

Two conventions make the ROS tools work with these types (docs/interface.md, "Parameters"):

* Read-only parameters are refused by the node itself (:func:`read_only_change`), not by
  rclpy's descriptor flag, and setting one to its present value is accepted and changes
  nothing: ``ros2 param load`` of what ``ros2 param dump`` wrote then succeeds quietly.
* A ``double[]`` parameter (``waves.components``) is dynamically typed so that an empty
  list, which ROS cannot type (``-p waves.components:=[]`` comes as not set,
  ``ros2 param set ... '[]'`` as a bool array), and a list of integers mean what they
  say (:func:`double_array`); ``[]`` is calm water.
"""

import math
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Mapping, Sequence, Tuple

from rcl_interfaces.msg import FloatingPointRange
from rcl_interfaces.msg import IntegerRange
from rcl_interfaces.msg import ParameterDescriptor
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter

from buoy_mooring_ros.interface import line_parameters
from buoy_mooring_ros.interface import parameter_files
from buoy_mooring_ros.interface.schema import (
    body_parameter_name, BODY_PARAMETERS, ConfigError, GLOBAL_PARAMETERS, line_parameter_name,
    LINE_PARAMETERS, ParameterSpec, section_parameter_name, SECTION_PARAMETERS)

INT64_MAX = 2**63 - 1

ROS_TYPES = {
    'double': ParameterType.PARAMETER_DOUBLE,
    'int': ParameterType.PARAMETER_INTEGER,
    'bool': ParameterType.PARAMETER_BOOL,
    'string': ParameterType.PARAMETER_STRING,
    'vector': ParameterType.PARAMETER_DOUBLE_ARRAY,
    'double[]': ParameterType.PARAMETER_DOUBLE_ARRAY,
    'names': ParameterType.PARAMETER_STRING_ARRAY,
}
"""ROS parameter type of each schema kind; ``segment`` is dynamically typed."""

EMPTY_ARRAYS = {'double[]': Parameter.Type.DOUBLE_ARRAY, 'names': Parameter.Type.STRING_ARRAY}
"""Array kinds whose empty value is a value (calm water, a line without sections, a buoy
without lines)."""


def schema(flat: Mapping[str, Any],
           lines: Iterable[str]) -> List[Tuple[str, ParameterSpec]]:
    """
    Return (flat name, spec) of every parameter for the line names ``lines``.

    A line's parameters depend on its sections and bodies, named in ``flat``
    (``line_parameters.flat_names``): a line in sections has the sections' parameters
    instead of its own length, masses and properties.
    """
    entries = [(spec.name, spec) for spec in GLOBAL_PARAMETERS]
    for line in lines:
        entries += [(name, spec_of(name))
                    for name in line_parameters.flat_names(flat, line)]
    return entries


def _range_text(spec: ParameterSpec) -> str:
    parts = []
    if spec.minimum is not None:
        parts.append(f'{">" if spec.exclusive_minimum else ">="} {spec.minimum:g}')
    if spec.maximum is not None:
        parts.append(f'<= {spec.maximum:g}')
    if spec.choices:
        parts.append('one of: ' + ', '.join(spec.choices))
    if spec.kind == 'vector':
        parts.append(f'{spec.size} values')
    if spec.kind == 'segment':
        parts.append('one value for all segments, or masses + 1 values (S_1..S_{n+1})')
    return '; '.join(parts)


def descriptor(name: str, spec: ParameterSpec) -> ParameterDescriptor:
    """Return the ParameterDescriptor of parameter ``name`` described by ``spec``."""
    unit = f' [{spec.unit}]' if spec.unit else ''
    constraints = _range_text(spec)
    if not spec.runtime:
        constraints = '; '.join(filter(None, [READ_ONLY_TEXT, constraints]))
    result = ParameterDescriptor(
        name=name, description=f'{spec.description}{unit}',
        additional_constraints=constraints)
    if spec.kind in ('segment',) + tuple(EMPTY_ARRAYS):
        result.dynamic_typing = True
    else:
        result.type = ROS_TYPES[spec.kind]
    if spec.kind in ('double', 'segment') and (spec.minimum is not None
                                               or spec.maximum is not None):
        result.floating_point_range = [FloatingPointRange(
            from_value=-math.inf if spec.minimum is None else float(spec.minimum),
            to_value=math.inf if spec.maximum is None else float(spec.maximum), step=0.0)]
    if spec.kind == 'int' and (spec.minimum is not None or spec.maximum is not None):
        result.integer_range = [IntegerRange(
            from_value=-INT64_MAX if spec.minimum is None else int(spec.minimum),
            to_value=INT64_MAX if spec.maximum is None else int(spec.maximum), step=1)]
    return result


READ_ONLY_TEXT = 'read-only: set at start-up'
"""Start of the constraints of the parameters that cannot be set while the node runs."""

ARRAY_TYPES = (Parameter.Type.BYTE_ARRAY, Parameter.Type.BOOL_ARRAY,
               Parameter.Type.INTEGER_ARRAY, Parameter.Type.DOUBLE_ARRAY,
               Parameter.Type.STRING_ARRAY)


def spec_of(name: str) -> Any:
    """Return the ParameterSpec of the flat parameter ``name``, or None if it has none."""
    for spec in GLOBAL_PARAMETERS:
        if spec.name == name:
            return spec
    parts = name.split('.')
    if parts[0] != 'line' or len(parts) < 3:
        return None
    if len(parts) == 5 and parts[2] == 'section':
        specs, key = SECTION_PARAMETERS, parts[-1]
    elif len(parts) == 5 and parts[2] == 'body':
        specs, key = BODY_PARAMETERS, parts[-1]
    else:
        specs, key = LINE_PARAMETERS, '.'.join(parts[2:])   # failure.time
    for spec in specs:
        if spec.name == key:
            return spec
    return None


def double_array(name: str, parameter: Parameter) -> Any:
    """
    Return the value of a ``double[]`` parameter as a list of floats.

    Not set (an empty list given to rcl) and an empty array of any type are ``[]``; an
    integer array is converted.  Raises ConfigError naming ``name`` for any other type.
    """
    kind = parameter.type_
    if _empty(parameter):
        return []
    if kind in (Parameter.Type.INTEGER_ARRAY, Parameter.Type.DOUBLE_ARRAY):
        return [float(v) for v in parameter.value]
    raise ConfigError(name, f'expected a list of numbers (got a {kind.name.lower()})')


def _empty(parameter: Parameter) -> bool:
    """Return whether ``parameter`` is not set or an empty array (rcl's ``[]``)."""
    return parameter.type_ == Parameter.Type.NOT_SET or (
        parameter.type_ in ARRAY_TYPES and len(parameter.value) == 0)


def read_only_change(parameters: Iterable[Parameter], present: Callable[[str], Any]) -> str:
    """
    Return the refusal of a change of a read-only parameter among ``parameters``, or ''.

    ``present(name)`` is a parameter's present value; setting a read-only one to it is
    no change (a dumped file loaded back), so it is not refused.
    """
    for parameter in parameters:
        spec = spec_of(parameter.name)
        if spec is None or spec.runtime:
            continue
        if python_value(parameter.value) != python_value(present(parameter.name)):
            return (f'{parameter.name}: read-only, set at start-up (restart the node with '
                    f'the new value)')
    return ''


def rerig_change(parameters: Iterable[Parameter], parted: Sequence[str]) -> str:
    """
    Return the refusal of ``line.<line>.parted`` set false for a parted line, or ''.

    ``parted`` names the lines that have parted: only ``~/reset`` re-rigs them.
    """
    for parameter in parameters:
        name = parameter.name.split('.')
        if (len(name) == 3 and name[0] == 'line' and name[2] == 'parted'
                and parameter.value is False and name[1] in parted):
            return (f'{parameter.name}: line {name[1]} has parted; ~/reset re-rigs it '
                    f'(with every other line)')
    return ''


def python_value(value: Any) -> Any:
    """Return a parameter value as plain Python: scalars as they are, arrays as lists."""
    if value is None or isinstance(value, (str, bytes, bool, int, float)):
        return value
    return list(value)


def from_files(paths: Sequence[str], node_name: str) -> Dict[str, Any]:
    """
    Return the flat parameters of the ``node_name:`` sections of parameter files.

    rcl applies a section ``buoy_mooring:`` to the node ``/buoy_mooring`` only; the
    contract moves the node into any namespace (``-r __ns:=/buoy2``) with the same file,
    so the node reads these sections itself (as if they were ``/**/buoy_mooring:``), with
    the offline command's reader (:func:`parameter_files.load_parameter_files`, ROS 2's
    rules).  What rcl gives the node (:func:`given`) takes precedence.  Files without a
    section for the node (parameters of other nodes) give nothing, but when no file has
    one, or a file is bad, the reader's :class:`~buoy_mooring_ros.interface.schema.ConfigError`
    is raised: the line that the offline command prints for the same file.
    """
    return parameter_files.load_parameter_files(paths, node_name, ros_rules=True)


def given(overrides: Mapping[str, Parameter]) -> Dict[str, Any]:
    """
    Return the flat dict of the parameter values given to the node.

    ``overrides`` is rclpy's ``Node._parameter_overrides`` (parameter file and ``-p``).
    Values that are not set (an empty YAML list is read as "not set" by rcl) are left
    out, so that the schema default applies, except for ``double[]`` parameters, where
    they are the empty list (:func:`double_array`); parameters of rclpy itself
    (``use_sim_time``, ``qos_overrides.*``) are not the model's and are left out too.
    """
    flat = {}
    for name, parameter in overrides.items():
        if parameter_files.is_reserved(name):
            continue
        spec = spec_of(name)
        if spec is not None and spec.kind == 'double[]':
            flat[name] = double_array(name, parameter)   # [] (calm water) is a value here
        elif spec is not None and spec.kind == 'names' and _empty(parameter):
            flat[name] = []
        elif parameter.type_ != Parameter.Type.NOT_SET:
            flat[name] = python_value(parameter.value)
    return flat


def merged(from_files: Mapping[str, Any], given: Mapping[str, Any],
           files: Sequence[str]) -> Dict[str, Any]:
    """
    Return the node's flat parameters: those read from ``files``, what rcl ``given`` over them.

    ``from_files`` is :func:`from_files` of ``files``, its paths (``buoy.prescribed.file``,
    ``parameter_files.PATH_PARAMETERS``) relative to the directory of the file that sets
    them; rcl gives a file's path as written.  A given path that, taken relative to one of
    the ``files``, is the reader's is that file's own: the reader's value stays.  Any other
    (``-p``) is relative to the working directory, as it is (so a ``-p`` with the very text
    of the file's value is taken as the file's).
    """
    flat = dict(from_files)
    for name, value in given.items():
        if name in parameter_files.PATH_PARAMETERS and name in flat and any(
                parameter_files.resolve_path(value, Path(path).parent) == flat[name]
                for path in files):
            continue
        flat[name] = value
    return flat


def ros_value(spec: ParameterSpec, value: Any) -> Any:
    """Return ``value`` (already validated for ``spec``) in its declared ROS type."""
    kind = spec.kind
    if kind == 'double':
        return float(value)
    if kind == 'int':
        return int(value)
    if kind in ('vector', 'double[]'):
        return [float(v) for v in value]
    if kind == 'segment':
        if isinstance(value, (int, float)):
            return float(value)
        return [float(v) for v in value]
    if kind == 'names':
        return [str(v) for v in value]
    return value


def declare(node, flat: Mapping[str, Any], lines: Iterable[str]) -> None:
    """
    Declare every schema parameter on ``node`` with the value from ``flat`` or default.

    ``flat`` must have passed
    :func:`~buoy_mooring_ros.interface.parameters.from_params`.  Overrides are not read again
    (``ignore_override``): ``flat`` already holds them, converted to the declared type
    (a YAML ``1`` for a double becomes ``1.0``).  A property that a line's catalogue type
    gives (``diameter``, ``mass_per_length``, ...; no default of its own) holds the
    catalogue's value (:func:`line_parameters.catalogue_values`).
    """
    lines = list(lines)
    given = dict(flat)
    for line in lines:
        given.update(line_parameters.catalogue_values(flat, line))
    for name, spec in schema(flat, lines):
        value = ros_value(spec, given.get(name, spec.default))
        description = descriptor(name, spec)
        if spec.kind in EMPTY_ARRAYS and not value:
            # An empty list has no element type (rclpy would make it a byte array):
            # declare without a value (dynamically typed), then set it typed.
            node.declare_parameter(name, None, description, ignore_override=True)
            node.set_parameters([Parameter(name, EMPTY_ARRAYS[spec.kind], [])])
        else:
            node.declare_parameter(name, value, description, ignore_override=True)


def updated(flat: Mapping[str, Any], parameters: Iterable[Parameter]) -> Dict[str, Any]:
    """
    Return a copy of ``flat`` with the values of ``parameters`` (model ones only).

    Raises ConfigError for a ``double[]`` value that is no list of numbers.
    """
    result = dict(flat)
    for parameter in parameters:
        name = parameter.name
        if parameter_files.is_reserved(name):
            continue
        spec = spec_of(name)
        if spec is not None and spec.kind == 'double[]':
            result[name] = double_array(name, parameter)
        else:
            result[name] = python_value(parameter.value)
    return result


def _default_text(spec: ParameterSpec) -> str:
    if spec.default is None:
        return 'required'
    if isinstance(spec.default, bool):
        return str(spec.default).lower()
    if isinstance(spec.default, float):
        return f'{spec.default:g}'
    if isinstance(spec.default, list):
        return '[' + ', '.join(f'{v:g}' for v in spec.default) + ']'
    return str(spec.default)


def markdown_table() -> str:
    """
    Return the parameter table of docs/interface.md (Markdown), made from the schema.

    One row per parameter: name, type, default, unit, range, whether it can be set at
    run time, and meaning.  ``line.<name>.<key>`` stands for each line's parameters,
    ``line.<name>.section.<section>.<key>`` for a section's and
    ``line.<name>.body.<body>.<key>`` for a point body's.
    """
    kinds = {'double': 'double', 'int': 'integer', 'bool': 'bool', 'string': 'string',
             'names': 'string[]', 'vector': 'double[{size}]',
             'double[]': 'double[]', 'segment': 'double or double[n+1]'}
    rows = ['| parameter | type | default | unit | range | run time | meaning |',
            '|---|---|---|---|---|---|---|']
    entries = (schema({}, [])
               + [(line_parameter_name('<name>', spec.name), spec)
                  for spec in LINE_PARAMETERS]
               + [(section_parameter_name('<name>', '<section>', spec.name), spec)
                  for spec in SECTION_PARAMETERS]
               + [(body_parameter_name('<name>', '<body>', spec.name), spec)
                  for spec in BODY_PARAMETERS])
    for name, spec in entries:
        cells = [f'`{name}`', kinds[spec.kind].format(size=spec.size), _default_text(spec),
                 spec.unit, _range_text(spec), 'yes' if spec.runtime else '',
                 spec.description]
        rows.append('| ' + ' | '.join(cell.replace('|', '\\|') for cell in cells) + ' |')
    return '\n'.join(rows)
