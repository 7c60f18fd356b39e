"""The engine cache key covers every source compiled into an engine: the model's module and
every module it reaches that is neither the standard library nor installed (a user's helper
module beside it included), and numba's per-function disk cache of rigidmotion's ``njit``
sees an edit to a helper in another file."""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

pytest.importorskip("numba")

from rigidmotion.compiled import engine
from rigidmotion.compiled.models import standard_model

HELPER = '''
from rigidmotion.compiled import njit


@njit
def gain(x):
    return {factor} * x
'''

MODEL = '''
from rigidmotion.compiled import njit

from {helpers} import gain


@njit
def model(t, s, p, out):
    for i in range(3):
        out[i] = -gain(p[0]) * s[i]
        out[6 + i] = 0.0
    out[9] = p[1]
'''


@pytest.fixture
def user_modules(tmp_path: Path, request: pytest.FixtureRequest) -> Iterator[tuple[Path, str, str]]:
    """Two tiny top-level user modules in ``tmp_path`` (on ``sys.path``): a model and the helper it calls."""
    tag = request.node.name.replace("[", "_").replace("]", "_").replace("-", "_")
    helpers, model = f"myhelpers_{tag}", f"mymodel_{tag}"
    (tmp_path / f"{helpers}.py").write_text(HELPER.format(factor="2.0"))
    (tmp_path / f"{model}.py").write_text(MODEL.format(helpers=helpers))
    sys.path.insert(0, str(tmp_path))
    try:
        importlib.import_module(model)
        yield tmp_path, model, helpers
    finally:
        sys.path.remove(str(tmp_path))
        for name in (model, helpers):
            sys.modules.pop(name, None)


def test_the_engine_key_changes_when_a_helper_module_is_edited(user_modules: tuple[Path, str, str]) -> None:
    folder, model, helpers = user_modules
    function = sys.modules[model].model
    assert {model, helpers} <= engine.compiled_dependencies(model)
    stem, text = engine.engine_source(function, False)
    (folder / f"{helpers}.py").write_text(HELPER.format(factor="3.25"))
    edited_stem, edited_text = engine.engine_source(function, False)
    assert edited_stem != stem  # the file name carries the key: another engine file
    assert edited_text.splitlines()[0] != text.splitlines()[0]
    assert edited_text.splitlines()[1:] == text.splitlines()[1:]  # only the key differs


def test_the_standard_library_and_installed_packages_are_not_followed() -> None:
    modules = engine.compiled_dependencies(standard_model.py_func.__module__)
    assert {"rigidmotion.compiled.models", "rigidmotion.compiled.blocks", "rigidmotion.forcemodels.formulas",
            "rigidmotion.bodies.kernels"} <= modules  # fmt: skip
    # numpy and numba live in site-packages, math and typing in the standard library:
    # their source changes only with their version (numba's cache checks its own version).
    assert not {"numpy", "numba", "math", "typing", "pathlib"} & modules
    assert all(name.startswith("rigidmotion") for name in modules)


# A process that builds a generated module calling the user's model, named by its key as the
# engine and the DAVE-ML modules are, and prints the model's first force component for k = 1.
RUN = '''
import importlib.util, sys
import numpy as np
sys.path.insert(0, {folder!r})
from rigidmotion.compiled.engine import compiled_dependencies, source_key, write_checked
import {model}
text = "from rigidmotion.compiled import njit\\nfrom {model} import model\\n\\n\\n@njit\\ndef run(out):\\n" \\
       "    model(0.0, np.ones(6), np.array([1.0, 1.0]), out)\\n    return out[0]\\nimport numpy as np\\n"
stem = "rm_keytest_" + source_key(text, compiled_dependencies({model!r}))[:16]
path = write_checked(__import__("pathlib").Path({folder!r}), stem, text)
spec = importlib.util.spec_from_file_location(stem, path)
module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(module)
print(stem, module.run(np.zeros(24)))
'''


def _run(folder: Path, model: str) -> tuple[str, float]:
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    env["PYTHONPATH"] = os.pathsep.join([str(Path(engine.__file__).parents[2]), env.get("PYTHONPATH", "")])
    done = subprocess.run([sys.executable, "-c", RUN.format(folder=str(folder), model=model)],
                          capture_output=True, text=True, env=env, timeout=600, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    stem, value = done.stdout.split()
    return stem, float(value)


def test_an_edited_helper_runs_in_a_new_process_despite_the_disk_caches(
    user_modules: tuple[Path, str, str],
) -> None:
    # Each process loads what numba cached on disk when it can: the generated module's code
    # (keyed by its file name) and the model's own (beside mymodel.py, which is not edited).
    folder, model, helpers = user_modules
    stem, before = _run(folder, model)
    assert before == -2.0  # -gain(k) s[0] = -2 k
    assert _run(folder, model) == (stem, before)  # unchanged sources: the same module, from the cache
    (folder / f"{helpers}.py").write_text(HELPER.format(factor="3.25"))
    edited_stem, after = _run(folder, model)
    assert edited_stem != stem
    assert after == -3.25  # the edited helper's value, not the machine code cached before the edit


def test_two_threads_writing_one_engine_file_do_not_collide(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Both threads find the file stale and write it; each must rename a complete file of
    # its own (a temporary named by the process id alone is shared by the threads: the
    # second rename finds it gone).
    import threading

    text = "# rigidmotion engine key: test\n" + "x = 1\n" * 100_000
    (tmp_path / "rm_engine_test.py").write_text("stale\n")
    both_written = threading.Barrier(2, timeout=30)
    replace = os.replace

    def replace_when_both_wrote(src, dst):  # type: ignore[no-untyped-def]
        both_written.wait()
        return replace(src, dst)

    monkeypatch.setattr(os, "replace", replace_when_both_wrote)
    errors: list[BaseException] = []

    def write() -> None:
        try:
            engine.write_checked(tmp_path, "rm_engine_test", text)
        except BaseException as exc:
            errors.append(exc)

    threads = [threading.Thread(target=write) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert errors == []
    assert (tmp_path / "rm_engine_test.py").read_text() == text
    assert not list(tmp_path.glob(".rm_engine_test*"))  # no temporary left behind


def test_the_per_function_key_follows_an_edit_and_reload(user_modules: tuple[Path, str, str]) -> None:
    """The key numba's per-function cache entries carry (``_jit._module_key``, memoized per process)
    is computed again after an edit and ``importlib.reload``: the reload keeps the module's names,
    and the old memo (keyed on the namespace's size alone) kept the old key, so numba would load
    the old machine code (review finding)."""
    from rigidmotion.compiled import _jit

    folder, model, helpers = user_modules
    before = _jit._module_key(model)
    helper_file = folder / f"{helpers}.py"
    helper_file.write_text(HELPER.format(factor="3.0"))  # the same size as "2.0": the mtime tells
    stat = helper_file.stat()
    os.utime(helper_file, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000_000))
    importlib.reload(sys.modules[helpers])
    importlib.reload(sys.modules[model])
    assert _jit._module_key(model) != before
    assert _jit._module_key(model) == _jit.source_key("", _jit.source_modules(model))


INSTALLED_HELPER = '''
from rigidmotion.compiled import njit


@njit
def gain(x):
    return 2.0 * x
'''


@pytest.fixture
def installed_package(tmp_path: Path, request: pytest.FixtureRequest) -> Iterator[tuple[Path, str, str]]:
    """A package installed in a ``site-packages`` folder on ``sys.path`` (with its ``dist-info``
    metadata, as pip leaves it) holding a jitted helper, and a user model beside it that calls it."""
    tag = request.node.name.replace("[", "_").replace("]", "_").replace("-", "_")
    package, model = f"rmfakepkg_{tag}", f"mymodel_{tag}"
    site = tmp_path / "site-packages"
    (site / package).mkdir(parents=True)
    (site / package / "__init__.py").write_text(INSTALLED_HELPER)
    info = site / f"{package}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {package}\nVersion: 1.0\n")
    (info / "top_level.txt").write_text(package + "\n")
    (tmp_path / f"{model}.py").write_text(MODEL.format(helpers=package))
    sys.path[:0] = [str(tmp_path), str(site)]
    try:
        importlib.import_module(model)
        yield info, model, package
    finally:
        sys.path.remove(str(tmp_path))
        sys.path.remove(str(site))
        for name in (model, package):
            sys.modules.pop(name, None)


def test_the_engine_key_changes_with_the_version_of_an_installed_package(
    installed_package: tuple[Path, str, str],
) -> None:
    # An installed package's source is not hashed (its files change only with its version), so
    # `pip install -U` of a package holding a jitted helper the model calls must change the key
    # through the version: before, the key ignored such packages and the old machine code ran.
    from rigidmotion.compiled import _jit

    info, model, package = installed_package
    function = sys.modules[model].model
    assert package not in engine.compiled_dependencies(model)  # installed: not followed, its version is
    assert (package, "1.0") in engine.installed_versions(engine.compiled_dependencies(model))
    stem, _ = engine.engine_source(function, False)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {package}\nVersion: 1.1\n")
    _jit._distribution_version.cache_clear()  # a new process (one process keeps the version it found first)
    upgraded, _ = engine.engine_source(function, False)
    assert upgraded != stem
    assert (package, "1.1") in engine.installed_versions(engine.compiled_dependencies(model))


def test_a_model_naming_a_namespace_package_has_a_key(tmp_path: Path) -> None:
    # A namespace package (no __init__.py, as mpl_toolkits) installed by hand has no file and no
    # distribution: the key names its folder; before, Path(None) raised a bare TypeError.
    site = tmp_path / "site-packages"
    (site / "rmnamespace" / "inner").mkdir(parents=True)
    (site / "rmnamespace" / "inner" / "__init__.py").write_text(INSTALLED_HELPER)
    (tmp_path / "nsmodel.py").write_text("from rmnamespace.inner import gain\n")
    sys.path[:0] = [str(tmp_path), str(site)]
    try:
        importlib.import_module("nsmodel")
        versions = dict(engine.installed_versions(["nsmodel"]))
    finally:
        sys.path.remove(str(tmp_path))
        sys.path.remove(str(site))
        for name in ("nsmodel", "rmnamespace.inner", "rmnamespace"):
            sys.modules.pop(name, None)
    assert versions["rmnamespace"] == f"namespace {(site / 'rmnamespace').resolve()}"


# A fresh process runs spring's fixed-step engine with progress on; with ``edited``, the key of
# the engine module's entries in numba's cache is changed, as an edit to a module the engine
# runs does (the engine file, its name and its index file stay as they were: an edit to
# integrate/tableau.py changes the key of numba's entries, not the engine's name).
NOTICE_RUN = '''
import sys
from rigidmotion.compiled import _jit, simulate_compiled
from tests.compiled.user_models import spring
if {edited}:
    key = _jit._module_key
    _jit._module_key = lambda name: key(name) + ("-edited" if name.startswith("rm_engine_") else "")
simulate_compiled(spring, [1.0, 0, 0, 0, 0, 0], [1.0, 0.5], 0.5, six_dof=False, method="RK4", dt=0.25)
'''


def _notice(folder: Path, edited: bool) -> str:
    root = Path(__file__).resolve().parents[2]
    env = dict(os.environ, RIGIDMOTION_CACHE_DIR=str(folder), NUMBA_CACHE_DIR=str(folder / "numba"))
    env["PYTHONPATH"] = os.pathsep.join([str(Path(engine.__file__).parents[2]), str(root),
                                         env.get("PYTHONPATH", "")])  # fmt: skip
    done = subprocess.run([sys.executable, "-c", NOTICE_RUN.format(edited=edited)], capture_output=True,
                          text=True, env=env, cwd=root, timeout=900, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    return done.stderr


def test_the_compile_line_is_said_exactly_when_numba_compiles(tmp_path: Path) -> None:
    # Before, the line was said when numba's index file of the entry point was missing: a key
    # miss with the index present (after such an edit, a rewritten engine file, a new
    # signature) compiled for minutes without a word. Now numba's own compile event says it.
    assert "compiling the compiled engine for spring once" in _notice(tmp_path, edited=False)
    assert "compiling" not in _notice(tmp_path, edited=False)  # loaded from numba's disk cache
    assert "compiling the compiled engine for spring once" in _notice(tmp_path, edited=True)
