"""`pip install --no-build-isolation .` from the repository into a fresh
environment (a venv over Debian's Python and its packages): the module
imports from there. WAVANIM_BUILD_DIR (set by ctest to the build the suite
runs in) lets setup.py bring that build up to date instead of building anew."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def test_pip_installs_the_module_into_a_fresh_environment(tmp_path):
    if not os.environ.get("WAVANIM_BUILD_DIR"):
        pytest.skip("WAVANIM_BUILD_DIR is not set (ctest sets it): a fresh CMake build would take minutes")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    subprocess.run([str(venv / "bin" / "pip"), "install", "--no-build-isolation", "--no-deps", "-q", ROOT], check=True,
                   stdout=subprocess.DEVNULL, timeout=600)
    clean = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # not the build's copy of the module
    found = subprocess.run([str(venv / "bin" / "python"), "-c", "import wavanim; print(wavanim.__file__); wavanim.Clip"], cwd=tmp_path,
                           capture_output=True, text=True, check=True, env=clean)
    assert found.stdout.splitlines()[0].startswith(str(venv)), found.stdout
