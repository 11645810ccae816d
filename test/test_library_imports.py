"""
The import graph of the package: model -> interface -> simulation -> (ros | offline).

No arrow back:

- ``buoy_mooring_ros.model``: the physics and the dataclasses it is made from; imports
  numpy, scipy and numba only, never rclpy, matplotlib or yaml (no file IO), and nothing
  of the package outside model/;
- ``buoy_mooring_ros.interface``: the contract of both front ends, ROS-free, above the
  model only: the parameters (schema, limits, ``from_params``, the parameter-file reader
  and the motion files) and the published topics declared once (both front ends render
  them);
- the simulation layer, ROS-free: ``buoy_mooring_ros.simulation`` (the run above the
  model), ``buoy_mooring_ros.moordyn`` (MoorDyn input files) and
  ``buoy_mooring_ros.warm_up`` (which compiles the model by running it);
- the front ends, side by side and blind to each other: ``buoy_mooring_ros.ros`` (the
  node) and the offline command (``buoy_mooring_ros.offline``, entry point
  ``buoy_mooring_ros.offline.cli``, which imports no ROS);
- ``buoy_mooring_ros.testing``: the pytest plugin, above everything, imported by nothing.

Dask (the optional extra ``sweep``) is imported by one module only,
``buoy_mooring_ros.offline.sweep``, which the offline command imports for ``sweep`` alone:
the node and the rest of the offline command run without it.

The arrows are read from the source (every ``import``, also inside functions); the
absence of ROS is also checked by importing the modules in a fresh interpreter.
"""
import ast
from pathlib import Path
import pkgutil
import subprocess
import sys

import pytest

import buoy_mooring_ros.model

pytestmark = pytest.mark.packaging

PACKAGE = 'buoy_mooring_ros'
ROOT = Path(__file__).resolve().parents[1] / PACKAGE
"""The package's source (the arrows are those of the code under review)."""
ALLOWED = {
    'model': {'model'},
    'simulation': {'simulation', 'interface', 'model'},
    'interface': {'interface', 'model'},
    'ros': {'ros', 'interface', 'simulation', 'model'},
    'offline': {'offline', 'interface', 'simulation', 'model'},
    'testing': {'ros', 'offline', 'interface', 'simulation', 'model'},
    'package': set(),
}
"""Layer -> the layers that its modules may import."""


def layer(module: str) -> str:
    """Return the layer of the package's module ``module`` (dotted name)."""
    parts = module.split('.')
    if parts == [PACKAGE]:
        return 'package'
    first = parts[1]
    return {'moordyn': 'simulation', 'warm_up': 'simulation'}.get(first, first)


def package_modules():
    """Return {dotted name: path} of every module of the package's source."""
    modules = {}
    for path in sorted(ROOT.rglob('*.py')):
        parts = list(path.relative_to(ROOT.parent).with_suffix('').parts)
        if parts[-1] == '__init__':
            parts.pop()
        modules['.'.join(parts)] = path
    return modules


def imports_of(module: str, path: Path):
    """Return the package's modules that ``module`` imports (absolute or relative)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                package = module.split('.')
                if path.name != '__init__.py':
                    package = package[:-1]
                base = '.'.join(package[:len(package) - node.level + 1] + [base])
            base = base.rstrip('.')
            if base == PACKAGE:    # from buoy_mooring_ros import simulation
                found.update(f'{base}.{alias.name}' for alias in node.names)
            else:
                found.add(base)
    return {name for name in found if name == PACKAGE or name.startswith(PACKAGE + '.')}


def test_every_import_goes_down_the_layers_and_never_across_the_front_ends():
    modules = package_modules()
    assert {'model', 'simulation', 'interface', 'ros', 'offline', 'testing'} <= {
        layer(m) for m in modules}
    wrong = []
    for module, path in modules.items():
        for target in imports_of(module, path):
            if layer(target) not in ALLOWED[layer(module)]:
                wrong.append(f'{module} imports {target}')
    assert wrong == [], ('arrows against model -> interface -> simulation -> (ros | offline):\n'
                         + '\n'.join(wrong))


def test_the_layer_check_sees_a_wrong_arrow(tmp_path):
    path = tmp_path / 'bad.py'
    path.write_text('def f():\n    from buoy_mooring_ros.ros import node\n'
                    'from ..simulation import Simulation\n')
    targets = imports_of('buoy_mooring_ros.model.bad', path)
    assert targets == {'buoy_mooring_ros.ros', 'buoy_mooring_ros.simulation'}
    assert not {layer(t) for t in targets} <= ALLOWED['model']


def test_the_model_imports_no_yaml():
    """
    No module of model/ imports yaml, at the top or inside a function (the source).

    Read from the source: numba itself imports yaml, so sys.modules cannot tell.
    """
    found = []
    for module, path in package_modules().items():
        if layer(module) != 'model':
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([alias.name for alias in node.names] if isinstance(node, ast.Import)
                     else [node.module or ''] if isinstance(node, ast.ImportFrom) else [])
            found += [f'{module} imports {name}' for name in names
                      if name.split('.')[0] == 'yaml']
    assert found == []


DASK_MODULE = f'{PACKAGE}.offline.sweep'
"""The one module that imports dask."""


def loaded_after_import(names, watched=('rclpy', 'matplotlib')) -> list:
    """Import ``names`` in a fresh interpreter; return the ``watched`` packages loaded."""
    code = ('import importlib, sys\n'
            f'for name in {sorted(names)!r}:\n'
            '    importlib.import_module(name)\n'
            'print(sorted({m.split(".")[0] for m in sys.modules if m.split(".")[0] in '
            f'{tuple(watched)!r}}}))\n')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            check=True)
    return result.stdout.strip()


def test_model_modules_import_no_ros_and_no_plotting():
    """Importing every module of buoy_mooring_ros.model loads neither rclpy nor matplotlib."""
    names = [f'buoy_mooring_ros.model.{m.name}'
             for m in pkgutil.iter_modules(buoy_mooring_ros.model.__path__)]
    assert len(names) >= 15, names
    assert loaded_after_import(names) == '[]'


def test_the_simulation_the_interface_and_the_offline_command_import_no_ros():
    """The simulation, the interface and the offline command load no rclpy (nor matplotlib)."""
    names = ['buoy_mooring_ros.simulation'] + [
        name for name in package_modules() if layer(name) in ('offline', 'interface')]
    plotting = {'buoy_mooring_ros.offline.plots', 'buoy_mooring_ros.offline.sweep_plot'}
    assert loaded_after_import(set(names) - plotting - {DASK_MODULE}) == '[]'
    assert loaded_after_import(plotting) in ('[]', "['matplotlib']")


def test_only_the_sweep_imports_dask():
    """No module but offline/sweep.py imports dask or distributed (also inside functions)."""
    found = []
    for module, path in package_modules().items():
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([alias.name for alias in node.names] if isinstance(node, ast.Import)
                     else [node.module or ''] if isinstance(node, ast.ImportFrom) else [])
            found += [module for name in names if name.split('.')[0] in ('dask', 'distributed')]
    assert set(found) == {DASK_MODULE}


def test_the_layers_below_the_front_ends_and_the_offline_command_load_no_dask():
    """
    Importing every module of model, interface, simulation and offline but the sweep's: no dask.

    The node's modules import only those layers (the layer rule) and none imports dask
    itself (above), so the node does not need it either.
    """
    names = {name for name in package_modules()
             if layer(name) in ('model', 'interface', 'simulation', 'offline')} - {DASK_MODULE}
    assert loaded_after_import(names, ('dask', 'distributed')) == '[]'
