"""The library's exception hierarchy.

Every error a user can cause raises a subclass of :class:`RigidMotionError`. Each
class also subclasses the matching builtin (``ValueError``, ``TypeError``,
``RuntimeError``), so code written against the builtins keeps working. Messages
name the offending value and what was expected.

Examples
--------
>>> from rigidmotion.errors import InvalidValueError, RigidMotionError
>>> issubclass(InvalidValueError, ValueError) and issubclass(InvalidValueError, RigidMotionError)
True
"""

from __future__ import annotations

__all__ = [
    "CallbackError",
    "EventError",
    "IntegrationError",
    "InvalidTypeError",
    "InvalidValueError",
    "MassPropertiesError",
    "MaxStepsError",
    "ModelFaultError",
    "NonFiniteError",
    "NotCompilable",
    "RigidMotionError",
    "ScenarioError",
    "StepSizeError",
    "StiffnessError",
    "TableError",
    "TableauError",
    "TrimError",
    "UnknownNameError",
]


class RigidMotionError(Exception):
    """Base class of every error raised by rigidmotion."""


class InvalidValueError(RigidMotionError, ValueError):
    """A value has the right type but is outside what is allowed."""


class InvalidTypeError(RigidMotionError, TypeError):
    """A value has the wrong type."""


class NonFiniteError(InvalidValueError):
    """A value that must be finite is NaN or infinite."""


class MassPropertiesError(InvalidValueError):
    """Non-physical mass properties: non-positive mass, a non-symmetric or
    non-positive-definite inertia tensor, or a violated triangle inequality."""


class TableauError(InvalidValueError):
    """A Butcher tableau is inconsistent (row sums, weight sums, order conditions)."""


class UnknownNameError(InvalidValueError):
    """A name (method, controller, model, parameter) is not registered."""


class TableError(InvalidValueError):
    """A look-up table is malformed (unsorted or duplicate keys, mismatched lengths),
    or a look-up falls outside it under a policy that forbids it."""


class ScenarioError(InvalidValueError):
    """A scenario file or dictionary is invalid."""


class CallbackError(RigidMotionError, TypeError):
    """A user callback returned a value of the wrong type or a non-finite value."""


class IntegrationError(RigidMotionError, RuntimeError):
    """Integration cannot continue (non-finite derivative, failed step)."""


class StepSizeError(IntegrationError):
    """An adaptive step cannot meet its tolerance at the minimum step size."""


class MaxStepsError(IntegrationError):
    """An integration reached its ``max_steps`` limit, or cannot reach its end within it."""


class ModelFaultError(IntegrationError):
    """A compiled model reported a fault (e.g. a state outside a table whose policy is "raise").

    ``code`` is the model's fault code and ``t`` the time of the stage that reported it (s),
    when known (None otherwise), so that a caller can raise its own error for a code it defines.
    """

    def __init__(self, *args: object, code: float | None = None, t: float | None = None) -> None:
        super().__init__(*args)
        self.code = code
        self.t = t


class StiffnessError(MaxStepsError):
    """The problem appears stiff: the explicit method's step is held at its stability limit."""


class EventError(IntegrationError):
    """An event function misbehaves (non-finite value, wrong type)."""


class TrimError(RigidMotionError, RuntimeError):
    """A trim (an equilibrium solved numerically) did not converge; the message gives the residuals."""


class NotCompilable(RigidMotionError, TypeError):  # noqa: N818 - the name the engine reports
    """A model cannot run on the compiled engine (a user callback, an unknown block).

    The message names the object and why, in one line; the Python path still runs it.
    """
