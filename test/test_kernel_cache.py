"""
numba's cache of the model is kept only for the source it was built from.

numba keys a cached kernel by its own file only (its SHA-256 in numba 0.68, its time stamp
and size before), so a caller compiled with a callee inlined would survive a change in the
callee's file; :func:`buoy_mooring_ros.model.kernel_cache.drop_stale_kernel_cache` drops
the cache when the hash of the model's source changes, and the kernels' decorators
(:func:`buoy_mooring_ros.model.compiled.fresh_cache`) run it before the first kernel is
declared, not the package's import.  The node says whether it loads or compiles
(:func:`buoy_mooring_ros.warm_up.start_message`).
"""
import subprocess
import sys
from types import SimpleNamespace

import pytest

from buoy_mooring_ros.model import compiled
from buoy_mooring_ros.model import kernel_cache
from buoy_mooring_ros.model.kernel_cache import drop_stale_kernel_cache
from buoy_mooring_ros.warm_up import start_message

pytestmark = pytest.mark.packaging


def fake_model(tmp_path):
    model = tmp_path / 'model'
    (model / '__pycache__').mkdir(parents=True)
    (model / 'step.py').write_text('def step(): return 1\n')
    (model / 'rhs.py').write_text('def rhs(): return 2\n')
    return model


def cache_files(model):
    for name in ('step.step-1.py311.nbi', 'step.step-1.py311.1.nbc'):
        (model / '__pycache__' / name).write_bytes(b'compiled')
    return sorted(p.name for p in (model / '__pycache__').glob('*.nb?'))


def test_the_cache_stays_while_the_source_is_the_same(tmp_path, monkeypatch):
    monkeypatch.delenv('NUMBA_DISABLE_JIT', raising=False)
    model = fake_model(tmp_path)
    stamp = model / '__pycache__' / 'kernels.sha256'
    assert drop_stale_kernel_cache(model, stamp)        # no stamp yet: built from unknown
    files = cache_files(model)
    assert not drop_stale_kernel_cache(model, stamp)
    assert sorted(p.name for p in (model / '__pycache__').glob('*.nb?')) == files


def test_a_change_in_any_model_file_drops_every_cached_kernel(tmp_path, monkeypatch):
    monkeypatch.delenv('NUMBA_DISABLE_JIT', raising=False)
    model = fake_model(tmp_path)
    stamp = model / '__pycache__' / 'kernels.sha256'
    drop_stale_kernel_cache(model, stamp)
    cache_files(model)
    (model / 'rhs.py').write_text('def rhs(): return 3\n')     # a callee, not step.py
    assert drop_stale_kernel_cache(model, stamp)
    assert list((model / '__pycache__').glob('*.nb?')) == []
    assert not drop_stale_kernel_cache(model, stamp)


def test_the_start_says_it_compiles_without_cached_kernels(tmp_path, monkeypatch):
    monkeypatch.delenv('NUMBA_CACHE_DIR', raising=False)
    model = fake_model(tmp_path)
    message = start_message(model / '__pycache__')
    assert message.startswith('compiling the model'), message
    assert 'minutes' in message


def test_the_start_says_it_loads_the_cached_kernels_it_has(tmp_path, monkeypatch):
    monkeypatch.delenv('NUMBA_CACHE_DIR', raising=False)
    model = fake_model(tmp_path)
    cache_files(model)
    assert start_message(model / '__pycache__').startswith('loading the compiled model')


def test_the_start_names_numba_cache_dir_when_set(tmp_path, monkeypatch):
    monkeypatch.setenv('NUMBA_CACHE_DIR', str(tmp_path))
    model = fake_model(tmp_path)
    assert 'NUMBA_CACHE_DIR' in start_message(model / '__pycache__')


def test_the_check_runs_once_before_the_first_kernel_is_declared(monkeypatch):
    calls = []
    monkeypatch.setattr(kernel_cache, 'drop_stale_kernel_cache',
                        lambda: calls.append('check') or False)
    monkeypatch.setattr(compiled, 'numba', SimpleNamespace(
        njit=lambda *args, **options: calls.append('njit') or (lambda function: function)))
    compiled.fresh_cache.cache_clear()
    try:
        compiled.kernel(lambda: 0)
        compiled.helper('void()')
        compiled.helper(lambda: 0)
    finally:
        compiled.fresh_cache.cache_clear()     # the next declaration checks for real
    assert calls == ['check', 'njit', 'njit', 'njit']


def test_importing_the_package_touches_no_cache():
    code = ('import sys, buoy_mooring_ros\n'
            'print(sorted(m for m in sys.modules if m.startswith("buoy_mooring_ros.")))')
    loaded = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            check=True).stdout.strip()
    assert loaded == '[]'
