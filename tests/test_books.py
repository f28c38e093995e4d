"""A book property reads one entry of its owner's books array, read-only, with its docstring."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.passivity.books import book
from teleop.passivity.energy_tank import EnergyTank, TankInbox
from teleop.passivity.tdpa import ImpedancePassivityController


class Ledger:
    energy_J = book(1, "An energy [J].")
    count = book(2, "A count.", kind=int)

    def __init__(self):
        self.books = np.array([0.0, 2.5, 7.0])


def test_a_book_reads_its_entry_as_a_float_or_an_int_and_follows_the_array():
    ledger = Ledger()
    assert ledger.energy_J == 2.5 and type(ledger.energy_J) is float
    assert ledger.count == 7 and type(ledger.count) is int
    ledger.books[1] = -1.0
    assert ledger.energy_J == -1.0


def test_a_book_cannot_be_assigned_and_documents_itself():
    ledger = Ledger()
    with pytest.raises(AttributeError, match="energy_J"):
        ledger.energy_J = 3.0
    assert Ledger.energy_J.__doc__ == "An energy [J]."


def test_the_tank_and_tdpa_books_read_their_arrays():
    tank = EnergyTank()
    tank.books[:] = np.arange(tank.books.size, dtype=float)
    from teleop.jit.tank_kernel import LAST_SEQ, LEVEL, REJECTED, SENT

    assert (tank.level, tank.sent_J) == (LEVEL, SENT)
    inbox = TankInbox(tank)
    assert (inbox.last_seq, inbox.rejected) == (LAST_SEQ, REJECTED)
    port = ImpedancePassivityController()
    port.observer.books[:] = np.arange(port.observer.books.size, dtype=float)
    from teleop.jit.tdpa_kernel import E_IN, E_IN_REMOTE, E_OUT, E_PC

    assert (port.observer.E_in, port.observer.E_out) == (E_IN, E_OUT)
    assert (port.E_pc, port.E_in_remote) == (E_PC, E_IN_REMOTE)
    assert port.W == E_IN_REMOTE - E_OUT + E_PC
