"""Parse a JSON object whose one large array member is handed over element by element.

An Azure Kinect recording parsed whole with :func:`json.loads` becomes 96
Python floats per frame, several times the file's size in memory.
:func:`parse_streaming` walks the
top-level object itself and decodes each element of the streamed array with
the standard library's C scanner (:meth:`json.JSONDecoder.raw_decode`), passing
it to a callback and dropping it, so memory stays at the size of the text.
Syntax errors carry the same message and position as :func:`json.loads` would
give; nesting too deep and integers too long become :class:`JSONLimitError`.
"""

from __future__ import annotations

import json
import re
import sys
from json.decoder import scanstring
from typing import Callable

__all__ = ["JSONLimitError", "parse_streaming"]

_WHITESPACE = re.compile(r"[ \t\n\r]*")


class JSONLimitError(ValueError):
    """The document is valid JSON syntax but exceeds a decoder limit (nesting depth, integer digits)."""


#: Python 3.13's json reports a comma before a closing bracket as a trailing comma, at the comma;
#: earlier versions report the missing value or name after it.  The stream says what json.loads says.
_TRAILING_COMMA_MESSAGES = sys.version_info >= (3, 13)

def _skip(text: str, index: int) -> int:
    return _WHITESPACE.match(text, index).end()


def _decode(decoder: json.JSONDecoder, text: str, index: int):
    """One JSON value at ``index`` (no leading whitespace): (value, end)."""
    try:
        return decoder.raw_decode(text, index)
    except RecursionError:
        raise JSONLimitError(f"nested more deeply than Python's JSON decoder allows (about "
                             f"{sys.getrecursionlimit()} levels), in the value starting at character "
                             f"{index}") from None
    except json.JSONDecodeError:
        raise
    except ValueError as exc:                       # e.g. an integer of more than 4300 digits
        raise JSONLimitError(f"{exc} (in the value starting at character {index})") from None


def _stream_array(decoder, text: str, index: int, on_element: Callable[[int, object], None]) -> int:
    """Hand each element of the array opening at ``text[index] == '['`` to ``on_element``; return its end."""
    index = _skip(text, index + 1)
    if text[index:index + 1] == "]":
        return index + 1
    count = 0
    while True:
        if index >= len(text):
            raise json.JSONDecodeError("Expecting value", text, index)
        value, index = _decode(decoder, text, index)
        on_element(count, value)
        count += 1
        index = _skip(text, index)
        if text[index:index + 1] == "]":
            return index + 1
        if text[index:index + 1] != ",":
            raise json.JSONDecodeError("Expecting ',' delimiter", text, index)
        comma, index = index, _skip(text, index + 1)
        if _TRAILING_COMMA_MESSAGES and text[index:index + 1] == "]":
            raise json.JSONDecodeError("Illegal trailing comma before end of array", text, comma)


def parse_streaming(text: str, key: str, on_element: Callable[[int, object], None],
                    on_start: Callable[[], object] | None = None):
    """Parse ``text``; if it is an object, stream the elements of its array member ``key``.

    Parameters
    ----------
    text : str
        The whole JSON document.
    key : str
        The member whose array is streamed (e.g. ``"frames"``).
    on_element : callable
        Called as ``on_element(k, element)`` for element ``k`` of that array, in order.
    on_start : callable, optional
        Called with no argument before each streamed array (a repeated key starts
        again, as in :func:`json.loads`, where the last one wins); its return value
        is stored as the member's value.

    Returns
    -------
    document : object
        The parsed document; the streamed member holds ``on_start()``'s return value
        (``None`` without ``on_start``).  A top-level value that is not an object is
        returned whole.
    streamed : bool
        Whether ``key`` was streamed (present with an array value).

    Raises
    ------
    json.JSONDecodeError
        Invalid JSON, with the message and position of :func:`json.loads`.
    JSONLimitError
        Nesting or an integer beyond the decoder's limits.

    Examples
    --------
    >>> seen = []
    >>> parse_streaming('{"a": 1, "frames": [10, 20]}', "frames", lambda k, v: seen.append(v))
    ({'a': 1, 'frames': None}, True)
    >>> seen
    [10, 20]
    """
    decoder = json.JSONDecoder()
    index = _skip(text, 0)
    if text[index:index + 1] != "{":
        document, end = _decode(decoder, text, index)
        _expect_end(text, end)
        return document, False
    document, streamed = {}, False
    index = _skip(text, index + 1)
    if text[index:index + 1] == "}":
        _expect_end(text, index + 1)
        return document, False
    while True:
        if text[index:index + 1] != '"':
            raise json.JSONDecodeError("Expecting property name enclosed in double quotes", text, index)
        name, index = scanstring(text, index + 1)
        index = _skip(text, index)
        if text[index:index + 1] != ":":
            raise json.JSONDecodeError("Expecting ':' delimiter", text, index)
        index = _skip(text, index + 1)
        if name == key and text[index:index + 1] == "[":
            document[name] = on_start() if on_start is not None else None
            index = _stream_array(decoder, text, index, on_element)
            streamed = True
        else:
            document[name], index = _decode(decoder, text, index)
            streamed = streamed and name != key
        index = _skip(text, index)
        if text[index:index + 1] == "}":
            break
        if text[index:index + 1] != ",":
            raise json.JSONDecodeError("Expecting ',' delimiter", text, index)
        comma, index = index, _skip(text, index + 1)
        if _TRAILING_COMMA_MESSAGES and text[index:index + 1] == "}":
            raise json.JSONDecodeError("Illegal trailing comma before end of object", text, comma)
    _expect_end(text, index + 1)
    return document, streamed


def _expect_end(text: str, index: int) -> None:
    end = _skip(text, index)
    if end != len(text):
        raise json.JSONDecodeError("Extra data", text, end)
