"""``rigidmotion.mapleaf.install()``: MAPLEAF.Motion resolves to the layer (issue 15).

CI has no MAPLEAF, so a fake ``MAPLEAF`` package is written to a tmp folder: its own
``Motion/__init__.py`` fails if it is ever executed, its ``Motion/CythonVector.py``
stands in for the compiled class, and a ``Rocket`` module imports from Motion the way
MAPLEAF's models do. Each case runs in a fresh interpreter.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from rigidmotion.mapleaf import AngularVelocity, Vector
from rigidmotion.mapleaf.install import LAYER_SUBMODULES, VECTOR_ARGUMENTS, _CythonBoundary

FAKE = {
    "MAPLEAF/__init__.py": '__version__ = "0.8.16"\n',
    "MAPLEAF/Motion/__init__.py": 'raise ImportError("MAPLEAF\'s own Motion must not be imported")\n',
    "MAPLEAF/Motion/CythonVector.py": textwrap.dedent(
        """
        class Vector:  # stands in for MAPLEAF's compiled cdef class
            def __init__(self, X, Y, Z):
                self.X, self.Y, self.Z = float(X), float(Y), float(Z)
        """
    ),
    "MAPLEAF/Rocket/__init__.py": "",
    "MAPLEAF/Rocket/model.py": textwrap.dedent(
        """
        from MAPLEAF.Motion import AeroParameters, ForceMomentSystem, Interpolation, Vector
        from MAPLEAF.Motion.Interpolation import linInterp
        from MAPLEAF.Motion.RigidBodyStates import RigidBodyState
        import MAPLEAF.Motion
        import MAPLEAF.Motion.CythonVector as cython_vector

        def rail_force():
            return ForceMomentSystem(Vector(0, 0, 10))
        """
    ),
}


@pytest.fixture
def fake_mapleaf(tmp_path):
    for name, text in FAKE.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path


def _run(folder, code: str) -> subprocess.CompletedProcess:
    script = f"import sys\nsys.path.insert(0, {str(folder)!r})\n" + textwrap.dedent(code)
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)


def test_install_makes_mapleaf_motion_the_layer(fake_mapleaf):
    done = _run(
        fake_mapleaf,
        """
        import rigidmotion.mapleaf
        rigidmotion.mapleaf.install()
        from MAPLEAF.Rocket import model
        import MAPLEAF.Motion
        assert model.Vector is rigidmotion.mapleaf.Vector
        assert model.linInterp is rigidmotion.mapleaf.linInterp
        assert model.AeroParameters.getMachNumber is rigidmotion.mapleaf.AeroParameters.getMachNumber
        assert model.Interpolation.cubicInterp is rigidmotion.mapleaf.cubicInterp
        assert model.RigidBodyState is rigidmotion.mapleaf.RigidBodyState
        assert MAPLEAF.Motion.RigidBody is rigidmotion.mapleaf.RigidBody
        assert sys.modules["MAPLEAF.Motion"] is MAPLEAF.Motion
        # The compiled classes stay MAPLEAF's own, found in MAPLEAF's Motion folder.
        assert model.cython_vector.__file__.endswith("Motion/CythonVector.py")
        assert rigidmotion.mapleaf.installed()
        print("ok")
        """,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"


def test_install_is_idempotent_and_uninstall_restores(fake_mapleaf):
    done = _run(
        fake_mapleaf,
        """
        import rigidmotion.mapleaf
        rigidmotion.mapleaf.install()
        rigidmotion.mapleaf.install()
        rigidmotion.mapleaf.uninstall()
        assert not rigidmotion.mapleaf.installed()
        try:
            import MAPLEAF.Motion
        except ImportError as exc:
            print(exc)
        """,
    )
    assert done.returncode == 0, done.stderr
    assert "must not be imported" in done.stdout


def test_install_after_mapleaf_motion_was_imported_raises(fake_mapleaf):
    done = _run(
        fake_mapleaf,
        """
        import types
        sys.modules["MAPLEAF.Motion"] = types.ModuleType("MAPLEAF.Motion")  # MAPLEAF's own, imported
        import rigidmotion.mapleaf
        try:
            rigidmotion.mapleaf.install()
        except RuntimeError as exc:
            print(type(exc).__name__, exc)
        """,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("InstallError MAPLEAF.Motion was already imported: call")


def test_every_layer_submodule_is_registered(fake_mapleaf):
    done = _run(
        fake_mapleaf,
        f"""
        import importlib, rigidmotion.mapleaf
        rigidmotion.mapleaf.install()
        for name in {list(LAYER_SUBMODULES)!r}:
            module = importlib.import_module("MAPLEAF.Motion." + name)
            real = importlib.import_module("rigidmotion.mapleaf." + name)
            assert set(module.__all__) == set(real.__all__), name
        print("ok")
        """,
    )
    assert done.returncode == 0, done.stderr


class _FakeCythonVector:
    def __init__(self, X, Y, Z):
        self.X, self.Y, self.Z = X, Y, Z


def _typed(vector, factor):
    """Like a Cython ``cpdef f(Vector v, double k)``: refuses anything but its own Vector."""
    if type(vector) is not _FakeCythonVector:
        raise TypeError("Argument 'vector' has incorrect type")
    return vector.X * factor, _FakeCythonVector(vector.X, vector.Y * factor, 0.0)


def test_the_cython_boundary_converts_layer_vectors_both_ways():
    boundary = _CythonBoundary()
    boundary._cython_vector = _FakeCythonVector
    wrapped = boundary.wrap(_typed)
    number, vector = wrapped(Vector(2, 3, 4), 2.0)
    assert number == 4.0
    assert type(vector) is Vector and vector == Vector(2.0, 6.0, 0.0)
    assert wrapped.__wrapped__ is _typed
    with pytest.raises(TypeError, match="has incorrect type"):
        _typed(Vector(1, 2, 3), 1.0)


def test_the_cython_boundary_returns_numbers_and_float_tuples_as_they_are():
    boundary = _CythonBoundary()
    boundary._cython_vector = _FakeCythonVector

    def forces(vector, factor):  # like getSubsonicFinNormalForce: (normal force, moment)
        _typed(vector, factor)
        return vector.X * factor, vector.Z

    pair = (4.0, 4.0)
    assert boundary.wrap(forces)(Vector(2, 3, 4), 2.0) == pair
    assert boundary.wrap(lambda v, k: v.X * k)(AngularVelocity(2, 0, 0), 3.0) == 6.0
    mixed = boundary.wrap(lambda v, k: (k, _FakeCythonVector(v.X, 0.0, 0.0)))(Vector(1, 0, 0), 2.0)
    assert mixed[0] == 2.0 and type(mixed[1]) is Vector and mixed[1] == Vector(1, 0, 0)


def _fin_like(name, positions):
    """A function named like a MAPLEAF fin function that refuses layer vectors at ``positions``."""

    def function(*args):
        for i in positions:
            if type(args[i]) is not _FakeCythonVector:
                raise TypeError(f"Argument {i} has incorrect type")
        return tuple(a.X + a.Y + a.Z if type(a) is _FakeCythonVector else a for a in args)

    function.__name__ = name
    function.__module__ = "MAPLEAF.Rocket.CythonFinFunctions"
    return function


@pytest.fixture
def mapleaf_0_8_16(monkeypatch):
    """The installed MAPLEAF is 0.8.16, whose fin functions' signatures VECTOR_ARGUMENTS lists."""
    monkeypatch.setattr(sys.modules["rigidmotion.mapleaf.install"], "_mapleaf_version", lambda: "0.8.16")


@pytest.mark.parametrize("name", sorted(VECTOR_ARGUMENTS))
def test_known_fin_functions_convert_exactly_their_vector_parameters(name, mapleaf_0_8_16):
    positions = VECTOR_ARGUMENTS[name]
    boundary = _CythonBoundary()
    boundary._cython_vector = _FakeCythonVector
    function = _fin_like(name, positions)
    wrapped = boundary.wrap(function)
    if not positions:  # numbers only: the function itself
        assert wrapped is function
        return
    count = max(positions) + 3
    args = [AngularVelocity(1, 2, 3) if i == positions[0] else Vector(i, 0.5, -0.0) for i in range(count)]
    args = [a if i in positions else float(i) for i, a in enumerate(args)]
    expected = tuple(a.X + a.Y + a.Z if i in positions else a for i, a in enumerate(args))
    assert wrapped(*args) == expected
    assert wrapped.__wrapped__ is function and wrapped.__name__ == name
    assert boundary._wrap_general(function)(*args) == expected  # the general wrapper agrees
    # Anything else at a vector position is passed on for the Cython type check to judge.
    bad = list(args)
    bad[positions[-1]] = (1.0, 2.0, 3.0)
    with pytest.raises(TypeError, match=f"Argument {positions[-1]} has incorrect type"):
        wrapped(*bad)
    # Keyword arguments take the general wrapper (which converts them too).
    seen = {}

    def keywords(*args, **kwargs):
        seen.update(kwargs)
        return 0.0

    keywords.__name__ = name
    boundary.wrap(keywords)(*args, extra=Vector(1, 2, 3))
    assert type(seen["extra"]) is _FakeCythonVector


FINS = "MAPLEAF.Rocket.CythonFinFunctions"


@pytest.mark.parametrize("version, module", [("0.8.17", FINS), (None, FINS), ("0.8.16", "elsewhere")])
def test_a_fin_function_of_another_version_or_module_takes_the_general_wrapper(monkeypatch, version, module):
    # Its signature may differ from 0.8.16's: converting by VECTOR_ARGUMENTS' positions could pass a
    # vector unconverted (or a number converted); the general wrapper examines every argument.
    monkeypatch.setattr(sys.modules["rigidmotion.mapleaf.install"], "_mapleaf_version", lambda: version)
    boundary = _CythonBoundary()
    boundary._cython_vector = _FakeCythonVector
    function = _fin_like("getFinSliceForce_Supersonic", (0,))  # numbers only in 0.8.16, a vector here
    function.__module__ = module
    wrapped = boundary.wrap(function)
    assert wrapped is not function
    assert wrapped(Vector(1, 2, 3), 4.0) == (6.0, 4.0)
