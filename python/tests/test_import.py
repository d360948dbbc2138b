"""`import primshade` under an interpreter the compiled module was not built for explains
itself: which Python it needs and which one is running (docs/python.md)."""
import os
import pathlib
import shutil
import subprocess
import sys

import primshade


def _copy_package(tmp_path, so_name):
    """The pure-Python package with a stand-in compiled module named `so_name`."""
    src = pathlib.Path(primshade.__file__).resolve().parent
    dst = tmp_path / "primshade"
    dst.mkdir()
    for f in src.iterdir():
        if f.suffix in (".py", ".pyi"):
            shutil.copy(f, dst / f.name)
    (dst / so_name).write_bytes(b"not a shared object")
    return tmp_path


def _import_in(path):
    env = dict(os.environ, PYTHONPATH=str(path))
    return subprocess.run([sys.executable, "-c", "import primshade"], capture_output=True, text=True, env=env,
                          cwd=path)


def test_a_module_built_for_another_python_names_both_versions(tmp_path):
    result = _import_in(_copy_package(tmp_path, "_primshade.cpython-399-x86_64-linux-gnu.so"))
    assert result.returncode != 0
    running = f"{sys.version_info.major}.{sys.version_info.minor}"
    assert "primshade was built for Python 3.99" in result.stderr
    assert f"but this is Python {running}" in result.stderr
    assert "run it with python3.99" in result.stderr


def test_a_missing_compiled_module_says_how_to_build_it(tmp_path):
    path = _copy_package(tmp_path, "unrelated.txt")
    result = _import_in(path)
    assert result.returncode != 0
    assert "the compiled module _primshade is missing" in result.stderr
    assert "cmake --install build" in result.stderr


def test_a_python_without_numpy_is_told_how_to_get_it(tmp_path):
    # numpy blocked in sys.modules: the import of numpy fails as it does in a virtualenv or
    # pyenv interpreter without it (the first thing a wrong interpreter usually hits).
    src = pathlib.Path(primshade.__file__).resolve().parent.parent
    env = dict(os.environ, PYTHONPATH=str(src))
    result = subprocess.run([sys.executable, "-c", "import sys; sys.modules['numpy'] = None; import primshade"],
                            capture_output=True, text=True, env=env, cwd=tmp_path)
    assert result.returncode != 0
    assert "primshade needs numpy, which this Python" in result.stderr
    assert "apt-get install python3-numpy" in result.stderr
