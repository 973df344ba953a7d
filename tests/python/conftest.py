"""Shared fixtures of the fmpy test bench (run by `cargo xtask test` in target/venv)."""

import os
import pathlib
import shutil
import sys
import tempfile

import pytest
from fmpy import extract, read_model_description

ROOT = pathlib.Path(__file__).resolve().parents[2]
# the sweep package python/flutter_sweep (test_sweep.py)
sys.path.insert(0, str(ROOT / "python"))


@pytest.fixture(scope="session")
def fmu_path() -> str:
    path = os.environ.get("FLUTTER_HARVESTER_FMU", str(ROOT / "target" / "fmu" / "FlutterHarvester.fmu"))
    assert os.path.exists(path), f"{path} is missing: build it with `cargo xtask fmu`"
    return path


@pytest.fixture(scope="session")
def model(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def unzipped(fmu_path):
    directory = tempfile.mkdtemp(prefix="flutter_harvester_")
    extract(fmu_path, directory)
    yield directory
    shutil.rmtree(directory, ignore_errors=True)


@pytest.fixture(scope="session")
def vr(model):
    refs = {v.name: v.valueReference for v in model.modelVariables}
    return lambda name: refs[name]
