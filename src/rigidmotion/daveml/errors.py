"""The error raised for a malformed or unsupported DAVE-ML file.

Examples
--------
>>> from rigidmotion.daveml.errors import DaveMLError
>>> from rigidmotion.errors import InvalidValueError
>>> issubclass(DaveMLError, InvalidValueError) and issubclass(DaveMLError, ValueError)
True
"""

from __future__ import annotations

from ..errors import InvalidValueError

__all__ = ["DaveMLError"]


class DaveMLError(InvalidValueError):
    """A DAVE-ML file is malformed, unsafe or uses a feature this reader does not support.

    The message names the file (when known), the element, its identifier (``varID``,
    ``bpID``, ``gtID``...) and what was expected.
    """
