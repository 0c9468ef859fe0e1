"""`pip install ./python`: builds the module with the project's CMake (no download).

Offline, with Debian's setuptools and pip: `pip install --no-build-isolation ./python` (in a venv,
or with --break-system-packages for the system interpreter). CMake configures the whole repository
with tests off and ISOKIT_PYTHON on, builds only the module, and setuptools copies it into the wheel.
"""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                               "-DISOKIT_BUILD_TESTS=OFF", "-DISOKIT_PYTHON=ON",
                               f"-DPython_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", build, "--target", "isokit_python",
                               "-j", os.environ.get("ISOKIT_JOBS", "2")])
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(build, "python", os.path.basename(target)), target)


setup(
    name="isokit",
    version="0.1.0",
    description="Iso-surfaces from numpy volumes with normals from a chosen gradient filter",
    ext_modules=[Extension("isokit", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
