"""One entry of a passivity layer's books, read as an attribute.

The energy tanks (:mod:`teleop.passivity.energy_tank`) and the TDPA ports
(:mod:`teleop.passivity.tdpa`) keep their energies in one array that their compiled kernels
read and write; each entry is exposed as a read-only property made by :func:`book`, written
once. (A property, not a descriptor class: some are read at every control tick, and a
property's getter costs what a hand-written one does.)
"""

from __future__ import annotations

from operator import attrgetter


def book(index: int, doc: str, path: str = "books", kind: type = float) -> property:
    """A read-only property: ``kind(obj.<path>[index])``.

    Args:
        index: The entry of the books array.
        doc: What the entry holds, with its unit (the property's docstring).
        path: The attribute (dotted) that holds the books array on the owner.
        kind: ``float`` for an energy [J], ``int`` for a count or a sequence number.
    """
    books_of = attrgetter(path)

    def read(obj) -> float | int:
        return kind(books_of(obj)[index])

    return property(read, doc=doc)
