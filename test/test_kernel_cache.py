"""
numba's cache of the model is kept only for the source it was built from.

numba keys a cached kernel by its own file only (its SHA-256 in numba 0.68, its time stamp
and size before), so a caller compiled with a callee inlined would survive a change in the
callee's file; :func:`buoy_mooring_ros.drop_stale_kernel_cache` drops the cache when the
hash of the model's source changes.  The node says whether it loads or compiles
(:func:`buoy_mooring_ros.warm_up.start_message`).
"""
import pytest

from buoy_mooring_ros import drop_stale_kernel_cache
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
