"""The MAPLEAF-compatible layer adds no formula of its own, and exports MAPLEAF's names.

The results-equality tests (each class and function against the main API on the same
inputs) are in the other test files of this folder; this file inspects the layer's
source: no transcendental function, no power, no arithmetic on single components
(``v.X * w.Y``, ``q.Q0 ...``, ``a[0] * b[1]``), and no numeric constant beyond MAPLEAF's
documented defaults and the layer's documented mapping (reference, sections 9 and 12).

The value types (:data:`FLOAT_MODULES`) are the exception, for speed (issue 15): they
do their frequent operations on plain floats, with the core's formulas in the core's
order; ``test_mapleaf_client_behaviour.py`` checks them bit for bit against the core.
"""

from __future__ import annotations

import ast
import importlib
import pathlib
import subprocess
import sys

import pytest

import rigidmotion.mapleaf

LAYER = pathlib.Path(rigidmotion.mapleaf.__file__).parent
FLOAT_MODULES = {"vectors.py", "quaternion.py", "forceMomentSystem.py", "AeroParameters.py", "inertia.py"}
SOURCES = sorted(path for path in LAYER.glob("*.py") if path.name not in FLOAT_MODULES)

COMPONENT_NAMES = {"X", "Y", "Z", "Q0", "Q1", "Q2", "Q3", "x", "y", "z", "w"}
TRANSCENDENTAL = {
    "sqrt",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "hypot",
    "exp",
    "log",
    "pow",
    "cbrt",
}
# The one unit conversion the layer makes: getRollAngle keeps MAPLEAF's degrees.
ALLOWED_CALLS = {("AeroParameters.py", "degrees")}
ALLOWED_FLOATS = {
    0.0, 1.0,
    100.0,  # MAPLEAF's weight of rotational errors (Integration: atol = targetError / 100)
    3.0,  # MAPLEAF retries a rejected step with dt / 3 (the constant controller does too)
    0.9,  # MAPLEAF's default safety factor; also the core's cap after a rejection
    0.001, 1.5, 0.3, 0.1, 0.0001,  # AdaptiveIntegrator's default arguments, as in MAPLEAF
}  # fmt: skip

MAPLEAF_NAMES = {
    # MAPLEAF.Motion.__all__ (reference section 0)
    "Vector", "Quaternion", "AngularVelocity", "integratorFactory", "linInterp", "linInterpWeights",
    "calculateCubicInterpCoefficients", "cubicInterp", "NoNaNLinearNDInterpolator", "ForceMomentSystem",
    "Inertia", "RigidBodyState_3DoF", "RigidBodyStateDerivative_3DoF", "RigidBodyState",
    "RigidBodyStateDerivative",
    "interpolateRigidBodyStates", "StateList", "RigidBody_3DoF", "RigidBody", "StatefulRigidBody",
}  # fmt: skip
AERO_NAMES = {
    "getLocalFrameAirVel", "getAirVelRelativeToVehicle", "getNormalAeroForceDirection", "getAltitude",
    "getMachNumber", "getReynoldsNumber", "getTotalAOA", "getAOA", "getAOSS", "getRollAngle",
    "getAeroPropertiesList", "getDynamicPressure", "getBeta", "stringToAeroFunctionMap",
}  # fmt: skip


def _trees(sources=SOURCES):
    return [(path.name, ast.parse(path.read_text(), filename=str(path))) for path in sources]


def _is_component(node: ast.AST) -> bool:
    if isinstance(node, ast.Attribute) and node.attr in COMPONENT_NAMES:
        return True
    return (
        isinstance(node, ast.Subscript)
        and isinstance(node.slice, ast.Constant)
        and isinstance(node.slice.value, int)
    )


def test_layer_calls_no_transcendental_function():
    found = []
    for name, tree in _trees():
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                function = node.func.attr
                if (
                    function in TRANSCENDENTAL | {"degrees", "radians"}
                    and (name, function) not in ALLOWED_CALLS
                ):
                    found.append(f"{name}:{node.lineno} {function}")
    assert found == []


def test_layer_has_no_power_and_no_component_arithmetic():
    found = []
    for name, tree in _trees():
        for node in ast.walk(tree):
            if isinstance(node, ast.BinOp | ast.AugAssign):
                if isinstance(node.op, ast.Pow):
                    found.append(f"{name}:{node.lineno} **")
                operands = (
                    (node.left, node.right) if isinstance(node, ast.BinOp) else (node.target, node.value)
                )
                if any(_is_component(part) for part in operands):
                    found.append(f"{name}:{node.lineno} {ast.unparse(node)}")
    assert found == []


def test_layer_defines_no_numeric_constant_of_its_own():
    found = []
    for name, tree in _trees():
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Constant)
                and type(node.value) is float
                and node.value not in ALLOWED_FLOATS
            ):
                found.append(f"{name}:{node.lineno} {node.value!r}")
    assert found == []


def test_layer_imports_only_the_main_api_numpy_and_the_standard_library():
    allowed_roots = {
        "__future__",
        "typing",
        "numbers",
        "operator",
        "math",
        "collections",
        "dataclasses",
        "numpy",
        "importlib",  # install.py: the MAPLEAF.Motion switch
        "sys",
        "types",
        "pathlib",
    }
    found = []
    for name, tree in _trees(sorted(LAYER.glob("*.py"))):
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 0:
                roots = {node.module.split(".")[0]}
            elif isinstance(node, ast.Import):
                roots = {alias.name.split(".")[0] for alias in node.names}
            else:
                continue
            unexpected = roots - allowed_roots - {"matplotlib"}  # every module, value types too
            if unexpected or ("matplotlib" in roots and name != "quaternion.py"):
                found.append(f"{name}:{node.lineno} {sorted(roots)}")
    assert found == []


def test_star_import_gives_mapleafs_names():
    namespace: dict[str, object] = {}
    exec("from rigidmotion.mapleaf import *", namespace)  # what users write
    assert set(namespace) >= MAPLEAF_NAMES
    for extra in ("IntegrationResult", "ClassicalIntegrator", "AdaptiveIntegrator", "AeroParameters"):
        assert extra in namespace


def test_aero_parameters_is_a_submodule_with_mapleafs_names():
    module = importlib.import_module("rigidmotion.mapleaf.AeroParameters")
    assert set(module.__all__) >= AERO_NAMES
    from rigidmotion.mapleaf import AeroParameters

    assert AeroParameters is module


@pytest.mark.parametrize(
    ("module", "names"),
    [
        (
            "Integration",
            {"integratorFactory", "IntegrationResult", "ClassicalIntegrator", "AdaptiveIntegrator"},
        ),
        ("Interpolation", {"linInterp", "linInterpWeights", "cubicInterp", "NoNaNLinearNDInterpolator"}),
        ("RigidBodyStates", {"RigidBodyState", "StateList", "interpolateRigidBodyStates"}),
        ("RigidBodies", {"RigidBody", "RigidBody_3DoF", "StatefulRigidBody"}),
        ("inertia", {"Inertia"}),
        ("forceMomentSystem", {"ForceMomentSystem"}),
    ],
)
def test_mapleaf_submodule_paths_exist(module, names):
    """``from MAPLEAF.Motion.Integration import ...`` becomes ``from rigidmotion.mapleaf.Integration ...``."""
    assert names <= set(importlib.import_module(f"rigidmotion.mapleaf.{module}").__all__)


def test_importing_the_layer_does_not_import_matplotlib():
    code = "import sys, rigidmotion.mapleaf; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_the_test_files_this_module_names_exist():
    import re

    here = pathlib.Path(__file__).parent
    named = set(re.findall(r"test_\w+\.py", __doc__ or ""))
    assert named and all((here / name).exists() for name in named), named
