"""rigidmotion: generalized rigid-body motion integration.

The 3-DoF and 6-DoF motion core that rocket, aircraft, projectile and spacecraft
simulations are built on. Conventions (SI units, frames, quaternions, Euler angles)
are described in the README and in ``docs/``.

>>> from rigidmotion import Quaternion, Vector
>>> Quaternion.from_axis_angle(Vector(0, 0, 1), 3.141592653589793 / 2).rotate(Vector(1, 0, 0))
Vector(2.220446049250313e-16, 1.0, 0.0)
"""

from ._lazy import lazy_exports

#: Where each public name lives: imported on first access (PEP 562), so that importing
#: ``rigidmotion`` or one of its modules costs only what is used (see :mod:`rigidmotion._lazy`).
_EXPORTS = {
    ".bodies": ("BodyStep", "RigidBody", "RigidBody3DoF", "StatefulRigidBody"),
    ".environment": ("CallableWind", "ConstantAtmosphere", "ConstantWind", "Environment", "J2Gravity",
                     "LocalConditions", "PointMassGravity", "ProfileWind", "StandardAtmosphere1976",
                     "TableAtmosphere", "UniformGravity"),
    ".errors": ("CallbackError", "EventError", "IntegrationError", "InvalidTypeError", "InvalidValueError",
                "MassPropertiesError", "NonFiniteError", "RigidMotionError", "ScenarioError", "StepSizeError",
                "TableauError", "TableError", "UnknownNameError"),
    ".forcemodels": ("BurningMassModel", "CompositeForces", "ConstantForce", "ConstantMoment",
                     "DampingMoments", "Drag", "ForceModel", "InterpolatedMassModel", "MachCoefficient",
                     "MassModel", "NormalForce", "Propellant", "Thrust", "ThrustCurve"),
    ".forces": ("ForceMomentSystem",),
    ".inertia": ("Inertia",),
    ".inertia_rate": ("InertiaRate",),
    ".integrate": ("ButcherTableau", "ConstantController", "IController", "Integrator", "MethodInfo",
                   "PIController", "PIDController", "Solution", "StepResult", "get_tableau", "methods",
                   "register_tableau", "solve"),
    ".interpolation": ("LinearNDTable", "LinearTable", "cubic_hermite"),
    ".quaternion": ("Quaternion",),
    ".scenario": ("Scenario", "load_scenario", "scenario_from_dict"),
    ".simulation": ("Trajectory",),
    ".simulation.events": ("Apogee", "Condition", "Event", "GroundImpact"),
    ".simulation.runner": ("Simulation",),
    ".states": ("RigidBodyState", "RigidBodyState3DoF", "RigidBodyStateDerivative",
                "RigidBodyStateDerivative3DoF", "StateList", "interpolate_states"),
    ".vector": ("AngularVelocity", "Vector"),
}  # fmt: skip
#: The subpackages and modules, read as attributes (``rigidmotion.compiled``) on first access.
_SUBMODULES = (
    "aero", "bodies", "cli", "compiled", "daveml", "earth", "environment", "errors", "examples",
    "forcemodels", "forces", "inertia", "inertia_rate", "integrate", "interpolation", "launch", "mapleaf",
    "montecarlo", "motors", "parallel_axis", "quaternion", "rigid_states", "scenario", "simulation", "states",
    "vector", "verify",
)  # fmt: skip


def _version() -> str:
    """The installed distribution's version (``importlib.metadata`` costs ~0.1 s: read on first use)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("rigidmotion")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "0+unknown"


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, _SUBMODULES, {"__version__": _version})
__all__ = sorted([name for names in _EXPORTS.values() for name in names] + ["__version__"])
