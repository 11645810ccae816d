"""
ROS 2 parameter files, read as rcl reads them, for both front ends.

The node and the offline command take the same files, in rcl's layout::

    buoy_mooring:            # the node's name, or /**, or /<namespace>/buoy_mooring
      ros__parameters:
        water: {depth: 25.0}

Nested keys flatten to the dotted parameter names of the schema (``water.depth``,
:mod:`buoy_mooring_ros.interface.schema`).  This module is the one reader of that layout:

* numbers as rcl's parser reads them (``1e4`` is a double, not YAML 1.1's string:
  :func:`yaml_loader`, also for the offline command's ``--set key=value``,
  :func:`read_yaml_value`);
* several sections for the node merged in file order, and several files in order, files
  for other nodes only skipped (:func:`load_parameter_files`);
* with ``ros_rules``, what rcl refuses although it is YAML, refused in one line naming the
  parameter (:func:`check_ros_rules`, anchors and aliases), so that the node can check
  its files before rcl parses them and print what the offline command prints;
* rclpy's own parameters (:data:`RESERVED_PREFIXES`: ``use_sim_time``,
  ``qos_overrides.``) are the node's, not the model's: they are left out of what is read;
* a parameter that names a file (:data:`PATH_PARAMETERS`) is relative to the directory
  of the parameter file that sets it: made so as the file is read (:func:`resolve_path`).

It sits in the interface layer (model -> interface -> simulation -> (ros | offline)): the
model does no file IO and never imports yaml.
"""

from pathlib import Path
import re
from typing import Any, Mapping, Optional, Sequence

import numpy as np
import yaml

from buoy_mooring_ros.interface import motion_files
from buoy_mooring_ros.interface.schema import ConfigError
from buoy_mooring_ros.model.system import SystemConfig

NODE_NAME = 'buoy_mooring'
"""Name of the node, and of its section in a parameter file."""

RESERVED_PREFIXES = ('qos_overrides.', 'use_sim_time', 'start_type_description_service')
"""Parameters that rclpy declares itself (QoS overrides, simulated time, the type
description service): accepted in a file, never passed to the model."""

_FLOAT = re.compile(r"""^[-+]?(?:[0-9][0-9_]*\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[0-9][0-9_]*[eE][-+]?[0-9]+
    |\.(?:inf|Inf|INF)|[-+]\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X)
"""YAML 1.1's float pattern, with the exponent's sign optional, as in rcl."""

NO_VALUE = 'has no value (give one, or leave the key out for the default)'
"""Reason of a key without a value (YAML ``key:``); rcl refuses it too ("No value")."""

PATH_PARAMETERS = (motion_files.PARAMETER,)
"""Parameters that name a file: a relative path is relative to the directory of the
parameter file that sets it, and to the working directory elsewhere (``--set``, ``-p``)."""


class MissingSectionError(ConfigError):
    """
    A parameter file holds no parameters for the node (empty, or other nodes' only).

    Harmless for one of several files (rcl reads each for every node); an error when
    no file has the node's section (:func:`load_parameter_files`).
    """


def yaml_loader():
    """
    Return a PyYAML safe loader class that reads numbers as the ROS 2 parser does.

    YAML 1.1 reads ``1.0e4`` and ``1e4`` (no sign in the exponent) as strings; the ROS 2
    parameter parser reads them as doubles, and so does this loader.
    """
    class Loader(yaml.SafeLoader):
        """Safe loader that reads ``1.0e4`` as a float."""

    Loader.add_implicit_resolver('tag:yaml.org,2002:float', _FLOAT, list('-+0123456789.'))
    return Loader


def read_yaml_value(text: str, name: str = 'value') -> Any:
    """
    Return ``text`` read as a YAML value (``--set name=text``), numbers as ROS 2 reads them.

    Raises :class:`ConfigError` naming ``name`` when ``text`` is not YAML.
    """
    try:
        return yaml.load(text, Loader=yaml_loader())
    except yaml.YAMLError as error:
        raise ConfigError(name, f'value {text!r} is not YAML ({_one_line(error)})') from None


def flatten(tree: Mapping[str, Any], prefix: str = '') -> dict:
    """Flatten nested mappings to dotted keys (``{'a': {'b': 1}}`` -> ``{'a.b': 1}``)."""
    flat = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            flat.update(flatten(value, name + '.'))
        else:
            flat[name] = value
    return flat


def nest(flat: Mapping[str, Any]) -> dict:
    """Return the dotted keys of ``flat`` as nested mappings (the inverse of :func:`flatten`)."""
    tree: dict = {}
    for name, value in flat.items():
        *parents, key = name.split('.')
        branch = tree
        for part in parents:
            branch = branch.setdefault(part, {})
        branch[key] = value
    return tree


def _plain(value: Any) -> Any:
    """Return ``value`` with numpy scalars and arrays as Python numbers and lists."""
    if isinstance(value, np.ndarray):
        return [_plain(item) for item in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [_plain(item) for item in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def dump_parameter_file(params: Mapping[str, Any], node_name: str = NODE_NAME,
                        header: str = '') -> str:
    """
    Return the text of a ROS 2 parameter file holding the flat ``params``.

    The layout that :func:`load_parameter_file` and rcl read (``<node>: ros__parameters:``
    with the dotted names nested); ``header``: comment lines put first (each gets ``# ``).
    Mappings are written as blocks, lists in flow style; numbers as YAML writes them,
    which this module's loader and rcl read back as the same values.
    """
    class Dumper(yaml.SafeDumper):
        """Safe dumper writing mappings as blocks and lists in flow style ([1.0, 2.0])."""

    Dumper.add_representer(list, lambda dumper, value: dumper.represent_sequence(
        'tag:yaml.org,2002:seq', value, flow_style=True))
    tree = {node_name: {'ros__parameters': nest({k: _plain(v) for k, v in params.items()})}}
    comments = ''.join(f'# {line}'.rstrip() + '\n' for line in header.splitlines())
    return comments + yaml.dump(tree, Dumper=Dumper, sort_keys=False,
                                default_flow_style=False, width=99)


def resolve_path(value: Any, directory) -> Any:
    """
    Return the file path ``value`` of a parameter file in ``directory``, joined to it.

    An absolute path, '' (no file) and a value that is no string (refused later by the
    schema) are returned as they are.
    """
    if not isinstance(value, str) or not value or Path(value).is_absolute():
        return value
    return str(Path(directory) / value)


def is_reserved(name: str) -> bool:
    """Return True for a parameter of rclpy itself (:data:`RESERVED_PREFIXES`)."""
    return name.startswith(RESERVED_PREFIXES)


def _one_line(error: Exception) -> str:
    return ' '.join(str(error).split())


def load_parameter_file(path, node_name: str = NODE_NAME, ros_rules: bool = False) -> dict:
    """
    Read a ROS 2 parameter file and return the model's parameters in it as a flat dict.

    The file has the standard layout ``<node>: ros__parameters: {...}``; the node key may
    also be ``/**`` or carry a namespace (``/ns/buoy_mooring``), and several matching
    sections are merged in file order, later values winning, as rcl does.  rclpy's own
    parameters (:data:`RESERVED_PREFIXES`) are left out.  Raises :class:`ConfigError`
    naming the file when it cannot be read, is not YAML or has a section for the node
    without parameters under it; :class:`MissingSectionError` when it has no section for
    the node (empty file, misspelt node name); ConfigError naming the parameter for a key
    without a value.

    ``ros_rules``: also refuse what rcl's parameter-file parser refuses although it is
    YAML (:func:`check_ros_rules`, anchors and aliases), with one line naming the
    parameter; rcl would refuse such a file with two lines of its own.
    """
    path = Path(path)
    try:
        text = path.read_text()
        document = yaml.load(text, Loader=yaml_loader())
    except OSError as error:
        raise ConfigError(str(path), f'cannot read parameter file ({error.strerror})')
    except UnicodeDecodeError:
        raise ConfigError(str(path), 'not a parameter file (not UTF-8 text)') from None
    except yaml.YAMLError as error:
        raise ConfigError(str(path), f'not a valid YAML file ({_one_line(error)})') from None
    except RecursionError:
        raise ConfigError(str(path), 'not a parameter file (nested too deeply)') from None
    expected = f'expected "{node_name}: ros__parameters: {{...}}"'
    if document is None:
        raise MissingSectionError(str(path), f'empty file ({expected})')
    if not isinstance(document, Mapping):
        raise MissingSectionError(str(path), f'not a ROS 2 parameter file (no mapping at top '
                                             f'level; {expected})')
    sections = [key for key in document if str(key).split('/')[-1] in (node_name, '**')]
    merged = {}
    for key in sections:
        section = document[key]
        params = section.get('ros__parameters') if isinstance(section, Mapping) else None
        if not isinstance(params, Mapping):
            raise ConfigError(str(path), f'section "{key}" holds no parameters ({expected})')
        merged.update(flatten(params))     # in file order, as rcl merges them
    if ros_rules:
        _check_no_aliases(path, text)
        check_ros_rules(document)
    if not sections:
        found = ', '.join(str(key) for key in list(document)[:5])
        raise MissingSectionError(str(path), f'no "{node_name}: ros__parameters:" section '
                                             f'(sections: {found})')
    for name, value in merged.items():
        if value is None:
            raise ConfigError(name, NO_VALUE)
    for name in PATH_PARAMETERS:
        if name in merged:
            merged[name] = resolve_path(merged[name], path.parent)
    return {name: value for name, value in merged.items() if not is_reserved(name)}


def load_parameter_files(paths: Sequence, node_name: str = NODE_NAME,
                         ros_rules: bool = True) -> dict:
    """
    Return the node's parameters from several files, merged in order as rcl merges them.

    Files for other nodes only are skipped (a launch may pass one file to many nodes),
    but when no file has a section for ``node_name``, the first file's reason is raised
    (:class:`MissingSectionError`: empty file, misspelt node name), as the offline
    command reports it for its one file.  Other errors are raised as they are.  No
    ``paths``: an empty dict.
    """
    merged, found, missing = {}, False, None
    for path in paths:
        try:
            merged.update(load_parameter_file(path, node_name, ros_rules))
            found = True
        except MissingSectionError as error:
            missing = missing or error
    if missing is not None and not found:
        raise missing
    return merged


def load_system(path, overrides: Optional[Mapping[str, Any]] = None,
                ros_rules: bool = False) -> SystemConfig:
    """
    Read a parameter file, apply ``overrides`` (flat names) and build the system.

    ``ros_rules``: refuse what ROS 2 refuses in a parameter file too
    (:func:`load_parameter_file`); the offline command does, so that it accepts the files
    that the node accepts.  A path in ``overrides`` is relative to the working directory.
    Raises :class:`ConfigError` (:func:`motion_files.system_from_params`, the node's way
    from parameters to the system).
    """
    params = load_parameter_file(path, ros_rules=ros_rules)
    params.update(overrides or {})
    return motion_files.system_from_params(params)


def _check_no_aliases(path: Path, text: str) -> None:
    """Raise ConfigError for YAML anchors or aliases (rcl: "Will not support aliasing")."""
    for event in yaml.parse(text, Loader=yaml_loader()):
        if isinstance(event, yaml.AliasEvent) or getattr(event, 'anchor', None):
            raise ConfigError(str(path), f'YAML anchors and aliases (& and *) are not read in '
                                         f'ROS 2 parameter files (line '
                                         f'{event.start_mark.line + 1})')


def check_ros_rules(tree: Mapping, where: str = '', parameters: bool = False) -> None:
    """
    Raise ConfigError for what rcl's parameter-file parser refuses in a YAML mapping.

    Those are (rcl_yaml_param_parser, Jazzy): a value above ``ros__parameters`` (a node
    key without parameters under it), a key without a value, a list of lists or of
    mappings, and a list mixing types (``[0.0, 0.0, 16]`` mixes double and integer).
    The message names the key: the dotted parameter name below ``ros__parameters``, the
    node's key above it.  ``where`` and ``parameters`` are for the recursion.
    """
    for key, value in tree.items():
        name = f'{where}.{key}' if where else str(key)
        if isinstance(value, Mapping):
            if not parameters and key == 'ros__parameters':
                check_ros_rules(value, '', True)
            else:
                check_ros_rules(value, name, parameters)
        elif not parameters:
            raise ConfigError(name, 'a value above "ros__parameters:" (ROS 2 parameter files '
                                    'have "<node>: ros__parameters: {...}")')
        elif value is None:
            raise ConfigError(name, NO_VALUE)
        elif isinstance(value, list):
            kinds = sorted({_ros_type(item) for item in value})
            if 'list' in kinds or 'mapping' in kinds:
                raise ConfigError(name, 'a list of lists or mappings (ROS 2 parameters are '
                                        'flat lists of one type)')
            if kinds == ['double', 'integer']:
                raise ConfigError(name, f'a list mixing integers and doubles ({value}): ROS 2 '
                                        f'refuses it; write every number with a decimal '
                                        f'point (16.0, not 16)')
            if len(kinds) > 1:
                raise ConfigError(name, f'a list mixing {" and ".join(kinds)} values: ROS 2 '
                                        f'parameters are lists of one type')


def _ros_type(value) -> str:
    """Return the ROS parameter type of one YAML value as rcl sees it (lists: 'list')."""
    for kind, types in (('bool', bool), ('integer', int), ('double', float), ('string', str),
                        ('list', list), ('mapping', Mapping)):
        if isinstance(value, types):
            return kind
    return type(value).__name__
