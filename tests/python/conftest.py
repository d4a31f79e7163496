"""Fixtures of the Python module's tests (ctest python_pytest runs them with PYTHONPATH=build/python;
ICETRAJ_SOURCE_DIR and ICETRAJ_BATCH name the source tree and icetraj-batch)."""
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("ICETRAJ_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def batch_exe():
    exe = os.environ.get("ICETRAJ_BATCH")
    if not exe:
        pytest.skip("ICETRAJ_BATCH (icetraj-batch) not given")
    return exe


@pytest.fixture(scope="session")
def run_batch(batch_exe, tmp_path_factory):
    """run_batch(case, *args) -> the output folder of icetraj-batch case --no-plots --quiet --out DIR args."""
    def run(case, *args):
        out = tmp_path_factory.mktemp("batch")
        subprocess.run([batch_exe, str(case), "--no-plots", "--quiet", "--out", str(out), *args], check=True)
        return out
    return run
