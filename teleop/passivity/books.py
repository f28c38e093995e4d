"""One entry of a passivity layer's books, read as an attribute.

The energy tanks (:mod:`teleop.passivity.energy_tank`) and the TDPA ports
(:mod:`teleop.passivity.tdpa`) keep their energies in one array that their compiled kernels
read and write; each entry is exposed as a read-only attribute by :class:`Book`, written once.
"""

from __future__ import annotations

from operator import attrgetter


class Book:
    """A read-only attribute: ``kind(obj.<path>[index])``.

    Args:
        index: The entry of the books array.
        doc: What the entry holds, with its unit (the attribute's docstring).
        path: The attribute (dotted) that holds the books array on the owner.
        kind: ``float`` for an energy [J], ``int`` for a count or a sequence number.
    """

    def __init__(self, index: int, doc: str, path: str = "books", kind: type = float):
        self.index, self.kind = index, kind
        self._books_of = attrgetter(path)
        self.__doc__ = doc

    def __set_name__(self, owner, name: str) -> None:
        self.name = name

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        return self.kind(self._books_of(obj)[self.index])

    def __set__(self, obj, value) -> None:
        raise AttributeError(f"{self.name} is read from the books; the kernels write them")
