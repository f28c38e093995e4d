"""The two messages of the site split and their wire form (docs/delay.md, section 1).

Master -> slave, :class:`StateMessage`: the master's state as the decomposition needs it,
from one kinematics update at the master (joint state, M1, C1, g1, task position,
velocity, J1, J1dot and the orientation for a pose task: the task inertia
M1b = (J1 M1^-1 J1^T)^-1 and its rate follow at the slave site), the human-torque estimate
(the observer runs at the master, where tau1 is known), the clutch, and the passivity
layer's energy value (TDPA: the master port's E_in; tanks: the energy packet).
Slave -> master, :class:`ForceMessage`: the task force f1 in the master's own task
coordinates and the slave site's energy value.

In one process a packet carries its message as is (the arrays are never written after
they are made). On a socket a :class:`MessageCodec` writes it as the float64 payload of
the one packet layout (:mod:`teleop.link.packet`), in the field order of
:func:`state_layout` and :func:`force_layout`; decoding gives the message back bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from teleop.link.packet import NO_SESSION, Packet, PacketLayout
from teleop.robot.robot_state import RobotState

STATE_KIND = 1
FORCE_KIND = 2
_MATRICES = ("M", "C", "J", "Jdot")
_NO_R = np.zeros(0)


class StateMessage(NamedTuple):
    """Master -> slave.

    Attributes:
        state: The master's state at the send time (its own task coordinates).
        tau_h: Human joint-torque estimate (n1,) [N m].
        clutch: The clutch is pressed.
        energy: The master's passivity value [J] (TDPA: E_in; tank: energy packet; else 0).
    """

    state: RobotState
    tau_h: np.ndarray
    clutch: bool
    energy: float


class ForceMessage(NamedTuple):
    """Slave -> master.

    Attributes:
        f1: Task force for the master (m,) [N], in its own task coordinates.
        energy: The slave site's passivity value [J].
    """

    f1: np.ndarray
    energy: float


@dataclass(frozen=True)
class MessageCodec:
    """A message's wire form: a packet layout and the maps between message and payload.

    It answers like the :class:`~teleop.link.packet.PacketLayout` it wraps (``kind``,
    ``size``, ``nbytes``, ``pack``, ``unpack``), with packets that carry messages.
    """

    layout: PacketLayout
    encode: Callable[[Any], np.ndarray]
    decode: Callable[[np.ndarray], Any]

    @property
    def kind(self) -> int:
        """The layout's kind."""
        return self.layout.kind

    @property
    def size(self) -> int:
        """Number of float64 values in the payload."""
        return self.layout.size

    @property
    def nbytes(self) -> int:
        """Size of a packed packet [bytes]."""
        return self.layout.nbytes

    def pack(
        self, packet: Packet, session: tuple[int, int] = NO_SESSION, key: bytes | None = None
    ) -> bytes:
        """The packet, its message encoded, as bytes (``session``, ``key``: as PacketLayout's)."""
        payload = self.encode(packet.payload)
        return self.layout.pack(self.layout.packet(packet.seq, packet.stamp, payload), session, key)

    def unpack(self, data: bytes) -> Packet:
        """A packet with its message from bytes (:class:`PacketError` on a mismatch)."""
        packet = self.layout.unpack(data)
        return Packet(packet.seq, packet.stamp, self.decode(packet.payload))


def state_layout(s: RobotState) -> PacketLayout:
    """Master -> slave layout for states shaped like ``s`` (then tau_h, clutch, energy)."""
    fields = [(name, np.size(getattr(s, name))) for name in ("q", "v", "g", "x", "xdot")]
    fields += [(name, np.size(getattr(s, name))) for name in _MATRICES]
    fields += [("R", 0 if s.R is None else 9), ("potential_energy", 1)]
    fields += [("tau_h", len(s.v)), ("clutch", 1), ("energy", 1)]
    return PacketLayout(STATE_KIND, tuple(fields))


def encode_state(message: StateMessage) -> np.ndarray:
    """The state message as the payload of :func:`state_layout`."""
    s = message.state
    R = _NO_R if s.R is None else s.R.ravel()
    tail = np.array((s.potential_energy, *message.tau_h, float(message.clutch), message.energy))
    return np.concatenate(
        (s.q, s.v, s.g, s.x, s.xdot, s.M.ravel(), s.C.ravel(), s.J.ravel(), s.Jdot.ravel(), R, tail)
    )


def decode_state(layout: PacketLayout, payload: np.ndarray) -> StateMessage:
    """The state message of a payload of ``layout`` (arrays are views into it)."""
    p = layout.split(Packet(0, 0.0, payload))
    nv, m = len(p["v"]), len(p["xdot"])
    R = p["R"].reshape(3, 3) if len(p["R"]) else None
    state = RobotState(
        p["q"], p["v"], p["M"].reshape(nv, nv), p["C"].reshape(nv, nv), p["g"], p["x"],
        p["xdot"], p["J"].reshape(m, nv), p["Jdot"].reshape(m, nv), R,
        float(p["potential_energy"][0]),
    )  # fmt: skip
    return StateMessage(state, p["tau_h"], bool(p["clutch"][0] > 0.5), float(p["energy"][0]))


def state_codec(s: RobotState) -> MessageCodec:
    """The wire form of state messages for states shaped like ``s``."""
    layout = state_layout(s)
    return MessageCodec(layout, encode_state, lambda payload: decode_state(layout, payload))


def force_layout(m: int) -> PacketLayout:
    """Slave -> master: f1 (m,) [N] in the master's task coordinates, energy [J]."""
    return PacketLayout(FORCE_KIND, (("f1", m), ("energy", 1)))


def encode_force(message: ForceMessage) -> np.ndarray:
    """The force message as the payload of :func:`force_layout`."""
    payload = np.empty(len(message.f1) + 1)
    payload[:-1], payload[-1] = message.f1, message.energy
    return payload


def force_codec(m: int) -> MessageCodec:
    """The wire form of force messages for a task of dimension m."""
    return MessageCodec(force_layout(m), encode_force, lambda p: ForceMessage(p[:-1], float(p[-1])))
