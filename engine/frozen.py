"""Read-only arrays for frozen dataclasses.

``@dataclass(frozen=True)`` stops rebinding a field, not writing into the array a field holds:
``pose.position[0] = 1e9`` would move a "frozen" pose (and every cached thing that shares it).
A frozen dataclass that holds arrays calls :func:`freeze_arrays` in ``__post_init__``: each
ndarray field (also inside a tuple) is replaced by a read-only view of itself. A view costs no
copy and leaves the caller's own array as writable as it was (the caller keeps what it passed in;
an engine value never writes through its fields).
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

_FIELDS: dict[type, tuple[str, ...]] = {}


def readonly(array: np.ndarray) -> np.ndarray:
    """``array`` itself when it is read-only already, else a read-only view of it."""
    if not array.flags.writeable:
        return array
    view = array.view()
    view.setflags(write=False)
    return view


def _frozen(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return readonly(value)
    if isinstance(value, tuple) and any(isinstance(v, np.ndarray) for v in value):
        return tuple(readonly(v) if isinstance(v, np.ndarray) else v for v in value)
    return value


def freeze_arrays(obj: DataclassInstance) -> None:
    """Make every ndarray field of the frozen dataclass instance ``obj`` read-only (see above)."""
    cls = type(obj)
    names = _FIELDS.get(cls)
    if names is None:
        names = _FIELDS[cls] = tuple(f.name for f in dataclasses.fields(cls))
    for name in names:
        value = getattr(obj, name)
        frozen = _frozen(value)
        if frozen is not value:
            object.__setattr__(obj, name, frozen)
