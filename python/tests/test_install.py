# cmake --install puts the package where the interpreter finds it under the prefix.
import os
import subprocess
import sys

import pytest


@pytest.mark.skipif("HELISIM_BUILD_DIR" not in os.environ, reason="run by ctest (needs the build directory)")
def test_cmake_install_installs_an_importable_package(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", os.environ["HELISIM_BUILD_DIR"], "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / os.environ["HELISIM_PYTHON_INSTALL_DIR"]
    assert (site / "helisim" / "__init__.py").is_file()
    env = dict(os.environ, PYTHONPATH=str(site))
    p = subprocess.run([sys.executable, "-c", "import helisim; print(helisim.__file__); "
                        "print(helisim.load_model.__doc__ is not None)"], env=env, capture_output=True, text=True,
                       check=True, cwd=tmp_path)
    assert p.stdout.splitlines() == [str(site / "helisim" / "__init__.py"), "True"]
