"""Shared fixtures of the Python module's tests (tests/python/).

Every test module starts with ``pytest.importorskip("semex")``: without the built module
(SEMEX_PYTHON off, or PYTHONPATH not at <build>/python) the suite is skipped, not failed.
The fixtures are made once for the whole directory (scope "package": tests/python is one
directory, so the model is trained and two-rooms explored once per pytest run).
"""

import os
import subprocess

import pytest


@pytest.fixture(scope="package")
def semex_module():
    return pytest.importorskip("semex")


@pytest.fixture(scope="package")
def small_model(semex_module):
    """The small place model the C++ explorer tests use (tests/support/small_place_model.hpp):
    150 rendered views each of l-office and small-house, 300 words, one SVM setting. Trains in
    seconds, where the default model trains for minutes on a cold cache."""
    return semex_module.train_model(["l-office", "small-house"], views_per_world=150, seed=3, words=300,
                                    c_grid=[10.0], gamma_grid=[1.0])


@pytest.fixture(scope="package")
def small_model_file(small_model, tmp_path_factory):
    path = tmp_path_factory.mktemp("model") / "small.semex"
    small_model.save(str(path))
    return path


@pytest.fixture(scope="package")
def two_rooms_run(semex_module, small_model):
    """One exploration of two-rooms (a lab and a corridor joined by one door), seed 1."""
    progress = []
    result = semex_module.explore("two-rooms", seed=1, model=small_model, on_progress=progress.append)
    return result, progress


@pytest.fixture(scope="package")
def semex_binary():
    """The semex command of the same build (set by ctest), for comparing error messages."""
    path = os.environ.get("SEMEX_BINARY", "")
    if not path or not os.path.exists(path):
        pytest.skip("SEMEX_BINARY is not set to the semex command")
    return path


def cli_error(binary, *args):
    """The message `semex ARGS...` prints after 'semex: error: ' (it must fail with exit code 2)."""
    p = subprocess.run([binary, *args], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stderr
    line = [l for l in p.stderr.splitlines() if l.startswith("semex: error: ")][-1]
    return line[len("semex: error: "):]
