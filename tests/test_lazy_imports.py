"""The packages' lazy public names (PEP 562, :mod:`rigidmotion._lazy`): every name resolves, is listed
by ``dir()`` and imports with ``from ... import``; importing a package imports none of its modules;
an error inside a module is raised at access with its own type and message."""

from __future__ import annotations

import importlib
import subprocess
import sys
import textwrap

import pytest

from rigidmotion._lazy import lazy_exports

LAZY_PACKAGES = ["rigidmotion", "rigidmotion.earth", "rigidmotion.montecarlo", "rigidmotion.simulation",
                 "rigidmotion.verify"]  # fmt: skip


@pytest.mark.parametrize("name", LAZY_PACKAGES)
def test_every_public_name_resolves_is_listed_and_imports(name: str) -> None:
    package = importlib.import_module(name)
    listed = dir(package)
    for public in package.__all__:
        value = getattr(package, public)
        assert public in listed
        namespace: dict = {}
        exec(f"from {name} import {public} as found", namespace)  # the statement users write
        assert namespace["found"] is value
    for module in package._SUBMODULES:
        assert getattr(package, module) is importlib.import_module(f"{name}.{module}")
        assert module in listed
    with pytest.raises(AttributeError, match="has no attribute 'not_a_name'"):
        package.not_a_name  # noqa: B018


def _fresh(code: str) -> str:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          check=True).stdout.strip()  # fmt: skip


def test_importing_the_package_imports_none_of_its_modules() -> None:
    loaded = _fresh("""
        import sys
        import rigidmotion, rigidmotion.montecarlo, rigidmotion.verify, rigidmotion.earth
        heavy = ("numpy", "importlib.metadata")
        print(sorted(m for m in sys.modules if m.startswith("rigidmotion.") or m in heavy))
    """)
    assert loaded == str(sorted(["rigidmotion._lazy", "rigidmotion.earth", "rigidmotion.montecarlo",
                                 "rigidmotion.verify"]))  # fmt: skip


def test_the_version_is_read_on_first_access() -> None:
    from importlib.metadata import PackageNotFoundError, version

    import rigidmotion

    try:
        expected = version("rigidmotion")
    except PackageNotFoundError:
        expected = "0+unknown"
    assert rigidmotion.__version__ == expected


@pytest.fixture
def broken_package(tmp_path, monkeypatch):
    """A package whose lazily exported modules fail to import in three ways."""
    root = tmp_path / "brokenpkg"
    root.mkdir()
    (root / "__init__.py").write_text(
        "from rigidmotion._lazy import lazy_exports\n"
        "__getattr__, __dir__ = lazy_exports(__name__, {'.attr': ('A',), '.value': ('B',),"
        " '.missing': ('C',), '.empty': ('D',)})\n"
    )
    (root / "attr.py").write_text("import math\nA = math.not_a_function()\n")
    (root / "value.py").write_text("raise ValueError('the table in value.py is empty')\n")
    (root / "missing.py").write_text("import not_an_installed_module\n")
    (root / "empty.py").write_text("E = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "brokenpkg"
    for name in [m for m in sys.modules if m == "brokenpkg" or m.startswith("brokenpkg.")]:
        del sys.modules[name]


def test_an_error_inside_a_module_is_raised_at_access_with_its_own_message(broken_package) -> None:
    package = importlib.import_module(broken_package)
    with pytest.raises(ValueError, match=r"the table in value\.py is empty"):
        package.B  # noqa: B018
    with pytest.raises(ModuleNotFoundError, match="not_an_installed_module"):
        package.C  # noqa: B018
    # an AttributeError inside would read as "no attribute A" (and hasattr would hide it): an ImportError
    with pytest.raises(ImportError, match="AttributeError: module 'math' has no attribute 'not_a_function'"):
        package.A  # noqa: B018
    with pytest.raises(ImportError, match="AttributeError: module 'math' has no attribute 'not_a_function'"):
        hasattr(package, "A")
    with pytest.raises(ImportError, match="AttributeError: module 'math'"):
        exec(f"from {broken_package} import A", {})
    with pytest.raises(ImportError, match="does not define 'D'"):
        package.D  # noqa: B018


def test_a_name_exported_twice_is_refused() -> None:
    with pytest.raises(ValueError, match=r"'x' is exported by both '\.a' and '\.b'"):
        lazy_exports("somepackage", {".a": ("x",), ".b": ("x",)})


def test_first_accesses_from_many_threads_at_once_all_succeed() -> None:
    # Threads released together each read a different public name of a fresh `rigidmotion`, so that
    # they enter the package's import cycles at different modules at the same moment. Without the
    # lazy imports' lock Python hands some of them half-initialised modules (8-18 of the 85 names
    # failed in each of 4 runs in review); every access must return the name's object.
    out = _fresh("""
        import threading, rigidmotion
        names = sorted(rigidmotion.__all__)
        barrier = threading.Barrier(len(names))
        errors = []
        def read(name):
            barrier.wait()
            try:
                getattr(rigidmotion, name)
            except Exception as exc:
                errors.append(f"{name}: {type(exc).__name__}: {exc}")
        threads = [threading.Thread(target=read, args=(n,)) for n in names]
        for t in threads: t.start()
        for t in threads: t.join()
        print(len(names), len(errors), *errors[:3], sep="\\n")
    """)
    count, failed, *examples = out.splitlines()
    assert int(count) > 50
    assert failed == "0", examples
