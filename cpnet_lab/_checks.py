"""Input conversion shared by every pipeline stage (imports only :mod:`cpnet_lab.errors`).

NumPy's own conversion errors ("could not convert string to float",
"inhomogeneous shape") name neither the argument nor the expected shape;
:func:`as_float_array` turns them into a :class:`cpnet_lab.errors.InputError`
(or the caller's subclass) that names both.
"""

from __future__ import annotations

import numbers

import numpy as np

from cpnet_lab.errors import InputError

__all__ = ["as_float_array", "as_float", "as_finite", "as_count"]


def _shape_text(shape) -> str:
    if shape is None:
        return "any shape"
    return "(" + ", ".join("n" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def as_float_array(value, name: str, shape=None, error=InputError) -> np.ndarray:
    """Convert ``value`` to a new float array, raising a named error when it cannot be.

    Parameters
    ----------
    value : array_like
        What the user passed; never modified (the result is always a copy).
    name : str
        Argument name used in the message, e.g. ``"positions"``.
    shape : tuple of int or None, or list of such tuples, optional
        Accepted shape(s); ``None`` inside a tuple accepts any length on that
        axis, e.g. ``(None, 3)``.  ``None`` (default) accepts any shape.
    error : type, optional
        Exception class raised, a subclass of :class:`InputError`
        (e.g. :class:`cpnet_lab.errors.EncodingError`).

    Returns
    -------
    numpy.ndarray
        ``value`` as float64, shape one of ``shape``.

    Raises
    ------
    InputError (or ``error``)
        If ``value`` is not numeric (a string, a ragged nested list, an
        object NumPy cannot convert) or its shape is not accepted; the message names ``name`` and the expected
        shape.  NaN/inf are *not* checked here; each stage reports them itself.
    """
    shapes = [] if shape is None else (list(shape) if isinstance(shape, list) else [tuple(shape)])
    expected = " or ".join(_shape_text(s) for s in shapes)
    wanted = f"a numeric array of shape {expected}" if shapes else "numeric (a number or an array of numbers)"
    if isinstance(value, (str, bytes)):
        raise error(f"{name} must be {wanted}, got the string {value!r}")
    try:
        raw = np.asarray(value)
        if raw.dtype.kind == "O" and any(v is None or isinstance(v, (bool, np.bool_, str, bytes))
                                         for v in raw.flat):
            bad = next(v for v in raw.flat if v is None or isinstance(v, (bool, np.bool_, str, bytes)))
            raise error(f"{name} must be {wanted}, got {type(value).__name__} holding {bad!r} (not converted)")
        if raw.dtype.kind in "bUS":
            kind = "booleans" if raw.dtype.kind == "b" else "strings"
            shown = repr(raw.tolist())
            raise error(f"{name} must be {wanted}, got {kind} {shown[:80]}{'…' if len(shown) > 80 else ''} "
                        "(not converted)")
        array = np.array(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise
        raise error(f"{name} must be {wanted}, got {type(value).__name__} "
                    f"that NumPy cannot convert to float ({exc})") from exc
    if shapes and not any(len(s) == array.ndim and all(e is None or e == a for e, a in zip(s, array.shape))
                          for s in shapes):
        raise error(f"{name} must have shape {expected}, got shape {array.shape}")
    return array


def as_float(value, name: str, error=InputError) -> float:
    """Convert a scalar argument to ``float``, rejecting bools, strings and arrays.

    Parameters
    ----------
    value : int or float
        A real number (Python or NumPy scalar).
    name : str
        Argument or field name used in the message.
    error : type, optional
        Exception class raised, a subclass of :class:`InputError`.

    Returns
    -------
    float
        ``float(value)`` (may be NaN or inf; callers check finiteness).

    Raises
    ------
    InputError (or ``error``)
        If ``value`` is a bool or not a real number.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise error(f"{name} must be a real number, got {value!r} ({type(value).__name__})")
    return float(value)


def as_finite(value, name: str, error=InputError, minimum=None, maximum=None,
              open_minimum: bool = False, open_maximum: bool = False) -> float:
    """A finite real-number argument, optionally inside bounds; strings and bools are refused.

    Parameters
    ----------
    value : int or float
        What the user passed.
    name : str
        Argument name used in the message.
    error : type, optional
        Exception class raised, a subclass of :class:`InputError`.
    minimum, maximum : float, optional
        Bounds, inclusive unless ``open_minimum`` / ``open_maximum``.
    open_minimum, open_maximum : bool, optional
        Make the bound exclusive.

    Returns
    -------
    float

    Raises
    ------
    InputError (or ``error``)
        Not a real number, NaN or inf, or outside the bounds; the message names ``name`` and the value.

    Examples
    --------
    >>> as_finite(0.05, "speed_threshold", minimum=0)
    0.05
    >>> as_finite("0.05", "speed_threshold")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: speed_threshold must be a real number, got '0.05' (str)
    """
    number = as_float(value, name, error)
    if not np.isfinite(number):
        raise error(f"{name} must be a finite real number, got {value!r}")
    below = minimum is not None and (number <= minimum if open_minimum else number < minimum)
    above = maximum is not None and (number >= maximum if open_maximum else number > maximum)
    if below or above:
        low = "" if minimum is None else ("(" if open_minimum else "[") + f"{minimum}"
        high = "" if maximum is None else f"{maximum}" + (")" if open_maximum else "]")
        wanted = (f"in {low}, {high}" if minimum is not None and maximum is not None
                  else f"{'>' if open_minimum else '>='} {minimum}" if minimum is not None
                  else f"{'<' if open_maximum else '<='} {maximum}")
        raise error(f"{name} must be {wanted}, got {value!r}")
    return number


def as_count(value, name: str, minimum: int = 0, error=InputError) -> int:
    """An integer argument ``>= minimum`` (Python or NumPy int; bools, floats and strings are refused).

    Parameters
    ----------
    value : int
        What the user passed.
    name : str
        Argument name used in the message.
    minimum : int, optional
        Smallest accepted value.
    error : type, optional
        Exception class raised, a subclass of :class:`InputError`.

    Returns
    -------
    int

    Examples
    --------
    >>> as_count(3, "radius")
    3
    >>> as_count(True, "radius")
    Traceback (most recent call last):
    ...
    cpnet_lab.errors.InputError: radius must be an integer >= 0, got True (bool)
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) or value < minimum:
        raise error(f"{name} must be an integer >= {minimum}, got {value!r} ({type(value).__name__})")
    return int(value)
