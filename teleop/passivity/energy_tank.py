"""An energy tank: the energy a controller may inject, booked from sampled power (docs/energy.md).

Franken, Stramigioli, Misra, Secchi & Macchelli, "Bilateral telemanipulation with time
delays: a two-layer approach combining passivity and transparency", IEEE T-RO 27(4), 2011.
A tank holds a level H [J]. Per control sample k, with the torque tau(k-1) held over the
sample,

    H(k) = H(k-1) - tau(k-1)^T (q(k) - q(k-1)) + H_in(k) - H_out(k),

which is exact for a zero-order-hold torque whatever the motion within the sample (so
sampling is covered, not only delay). H_in is energy received (from the other site's tank, or
what a damping dissipated), H_out energy sent away. Above H_max the excess is dissipated.
The controller's torque is scaled by a factor s in [0, 1], in one of two ways:

- :meth:`EnergyTank.scaling` (the null-space tank): s is 1 well above H_low and falls
  smoothly (a C1 cubic) to 0 at H_low whatever the torque does; a predicted draw can further
  limit s so that the sample's draw stays within H - H_low.
- the link's tanks (the two-layer idea, :mod:`teleop.jit.tank_kernel`): the transparency
  layer's torque is applied whole unless the sample's draw bound s a + s^2 b exceeds the
  budget :meth:`EnergyTank.budget_J`, which vanishes at H_low; only then is s lowered, to the
  root. A braking or holding torque needs no energy and is not scaled.

The same class serves the link's tanks and the null-space tank (energy stored by a damping,
drawn by a gradient torque).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from teleop.errors import ConfigError
from teleop.jit.tank_kernel import (
    BOOKS,
    DRAWN,
    LAST_SEQ,
    LEVEL,
    OVERFLOW,
    RECEIVED,
    REJECTED,
    SENT,
    STORED,
    accept_packet,
    add_energy,
    budget,
    withdraw_transfer,
)
from teleop.passivity.books import book


@dataclass(frozen=True)
class TankParams:
    """Levels and transfer rate of a tank [J].

    Defaults are sized for the link's tanks on small arms (docs/delay.md, section 5): the
    paper's pair draws about 1-3 mJ per tank over its experiment, phantom_omni_3dof ->
    panda about 1 mJ.

    Attributes:
        initial_J: Level at the start [J].
        low_J: H_low: the scale (:meth:`EnergyTank.scaling`) and the budget
            (:meth:`EnergyTank.budget_J`) are 0 here [J] (> 0 keeps a margin for the
            prediction error of one sample).
        band_J: Width above H_low over which sigma rises from 0 to 1 [J].
        max_J: H_max: energy above it is dissipated [J].
        desired_J: Level above which a tank sends energy to the other site [J].
        transfer_fraction: Share of (H - desired) a tank sends with each packet.
        drain_time_s: T_drain: the link's gate lets a tank give at most
            (H - H_low) / T_drain [W] (predicted), so it empties no faster than
            exponentially with this time constant [s]; unused by :meth:`scaling`.
    """

    initial_J: float = 0.005
    low_J: float = 0.0005
    band_J: float = 0.001
    max_J: float = 0.05
    desired_J: float = 0.005
    transfer_fraction: float = 0.05
    drain_time_s: float = 0.2

    def __post_init__(self):
        for key in ("initial_J", "low_J", "band_J", "max_J", "desired_J"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"tank {key} = {value!r} must be a finite number >= 0 [J]")
        if not self.low_J + self.band_J <= self.max_J:
            raise ConfigError(f"tank low_J + band_J must not exceed max_J = {self.max_J!r}")
        for key in ("initial_J", "desired_J"):
            if getattr(self, key) > self.max_J:
                raise ConfigError(
                    f"tank {key} = {getattr(self, key)!r} must not exceed max_J = "
                    f"{self.max_J!r} [J]; lower it or raise max_J"
                )
        if not (math.isfinite(self.drain_time_s) and self.drain_time_s > 0):
            raise ConfigError(
                f"tank drain_time_s = {self.drain_time_s!r} must be a finite number > 0 [s]"
            )
        if not 0 <= self.transfer_fraction <= 1:
            raise ConfigError(
                f"tank transfer_fraction = {self.transfer_fraction!r} must be in [0, 1]"
            )


class EnergyTank:
    """One tank and its books (a float64 array the compiled tick updates in place).

    Args:
        params: Levels and transfer rate.

    Attributes:
        books: ``[H, stored, drawn, sent, received, overflow, last_seq, rejected]``, then
            the inbox's record of credited packets (:mod:`teleop.jit.tank_kernel`).
        parameters: ``params`` as the compiled calls read them.
    """

    def __init__(self, params: TankParams | None = None):
        p = self.params = params or TankParams()
        self.parameters = np.array(
            (p.initial_J, p.low_J, p.band_J, p.max_J, p.desired_J, p.transfer_fraction,
             p.drain_time_s)
        )  # fmt: skip
        self.books = np.zeros(BOOKS)
        self.reset()

    def reset(self) -> None:
        """A new run: the level at ``initial_J``, no flows, no packet credited yet."""
        self.books[:] = 0.0
        self.books[LEVEL] = self.params.initial_J
        self.books[LAST_SEQ] = -1.0

    level = book(LEVEL, "H [J].")
    stored_J = book(STORED, "Energy put in so far (dissipated by the arm or a damping) [J].")
    drawn_J = book(DRAWN, "Energy taken out so far by the torques it allowed [J].")
    sent_J = book(SENT, "Energy sent away so far [J].")
    received_J = book(RECEIVED, "Energy received so far [J].")
    overflow_J = book(OVERFLOW, "Energy dissipated above H_max so far [J].")

    def scaling(self, predicted_draw_J: float = 0.0) -> float:
        """Factor s in [0, 1] for the torque of the coming sample.

        s = sigma((H - H_low) / band) with sigma(u) = 3u^2 - 2u^3 on [0, 1] (continuous
        with its slope), times min(1, (H - H_low) / draw) when the unscaled torque is
        predicted to draw ``predicted_draw_J`` > 0 (e.g. tau^T qdot dt).
        """
        p = self.params
        room = self.level - p.low_J
        u = min(max(room / p.band_J, 0.0), 1.0) if p.band_J > 0 else float(room > 0)
        s = u * u * (3.0 - 2.0 * u)
        if predicted_draw_J > 0 and s > 0:
            s = min(s, max(room, 0.0) / predicted_draw_J)
        return s

    def budget_J(self, period_s: float) -> float:
        """B = sigma(u) (H - H_low) min(1, dt / T_drain) [J]: what the coming sample may draw.

        u = (H - H_low) / band and sigma as in :meth:`scaling`: 0 at and below H_low, rising
        with a continuous slope. The factor dt / T_drain caps the power a tank gives at
        (H - H_low) / T_drain [W], so that a draw that keeps coming (a delayed loop
        oscillating) empties it no faster than exponentially, with time constant T_drain.
        """
        return budget(self.books, self.parameters, period_s)

    def add(self, energy_J: float) -> None:
        """Store energy (> 0) or draw it (< 0) [J]; the excess over H_max is dissipated."""
        add_energy(self.books, self.parameters, energy_J)

    def update(self, tau_prev: np.ndarray, dq: np.ndarray) -> float:
        """Book one sample: the held torque tau(k-1) over the motion q(k) - q(k-1).

        Args:
            tau_prev: Torque (or force) held over the sample [N m] ([N]).
            dq: Motion over the sample [rad] ([m]).

        Returns:
            The work the torque did on the arm [J] (drawn from the tank when > 0).
        """
        work = float(np.dot(tau_prev, dq))
        self.add(-work)
        return work

    def withdraw_transfer(self) -> float:
        """Take the energy for one outgoing packet: fraction * max(0, H - desired) [J]."""
        return withdraw_transfer(self.books, self.parameters)

    def balance_J(self) -> float:
        """Initial level plus all inflows minus all outflows [J]; equals ``level`` always."""
        return (
            self.params.initial_J + self.stored_J - self.drawn_J
            + self.received_J - self.sent_J - self.overflow_J
        )  # fmt: skip


class TankInbox:
    """Credits energy packets to a tank once each, by sequence number.

    The link's receiver holds its newest packet over several ticks, and an old packet can
    arrive late: a packet is credited once, whenever it arrives (a late one too), so a
    duplicate is rejected and a lost packet only destroys the energy it carried; so does one
    later than :data:`~teleop.jit.tank_kernel.WINDOW` sequence numbers. Its state lives in
    the tank's books (so that a link tank's tick is one compiled call).

    Args:
        tank: The tank to credit.
    """

    def __init__(self, tank: EnergyTank):
        self.tank = tank

    last_seq = book(
        LAST_SEQ,
        "Sequence number of the newest credited packet (-1 before the first).",
        path="tank.books",
        kind=int,
    )

    rejected = book(REJECTED, "Packets rejected so far.", path="tank.books", kind=int)

    def accept(self, seq: int, energy_J: float) -> bool:
        """Credit ``energy_J`` [J] carried by packet ``seq``.

        Rejected (counted, nothing credited) when the packet was credited before, or its
        energy is not a finite number >= 0 (see :func:`~teleop.jit.tank_kernel.accept_packet`).
        """
        tank = self.tank
        return bool(accept_packet(tank.books, tank.parameters, float(seq), float(energy_J)))
