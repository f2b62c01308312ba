"""Builds the wavanim Python module with the project's CMake build and
packages it (docs/pipeline.md#python):

    pip install --no-build-isolation .

The CMake build goes to build/python-package (or WAVANIM_BUILD_DIR, e.g. an
existing build/release, which is then only brought up to date)."""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    """The extension is the CMake target _wavanim, built for this Python."""

    def build_extension(self, ext):
        build = os.environ.get("WAVANIM_BUILD_DIR", os.path.join(ROOT, "build", "python-package"))
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.run(["cmake", "-G", "Ninja", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG",
                            "-DWAVANIM_PYTHON=ON", "-DWAVANIM_BUILD_TESTS=OFF", f"-DPYTHON_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", build, "--target", "_wavanim", "-j", str(os.cpu_count() or 2)], check=True)
        built = os.path.join(build, "python", "wavanim")
        target = os.path.dirname(self.get_ext_fullpath(ext.name))
        os.makedirs(target, exist_ok=True)
        for name in os.listdir(built):
            if name.startswith("_wavanim") and name.endswith(".so"):
                shutil.copy(os.path.join(built, name), self.get_ext_fullpath(ext.name))


setup(
    name="wavanim",
    version="0.1.0",
    description="Wavelet animation clips, a pose prior and a MAP poser (the wavanim middleware's Python module)",
    packages=["wavanim"],
    package_dir={"wavanim": "python/wavanim"},
    package_data={"wavanim": ["__init__.pyi", "py.typed"]},
    ext_modules=[Extension("wavanim._wavanim", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    install_requires=["numpy"],
    python_requires=">=3.9",
    zip_safe=False,
)
