"""Two-port time-domain passivity approach: observers and controllers at the link's ports.

Ryu, Artigas & Preusche, "A passive bilateral control scheme for a teleoperator with
time-varying communication delay", Mechatronics 20(7), 2010; Artigas, Ryu, Preusche &
Hirzinger, "Network representation and passivity of delayed teleoperation systems",
IROS 2011. See docs/delay.md.

Each site's port of the link has power variables: the task velocity v (m,) [m/s] and the
task force f (m,) [N]. ``power_in = f . v`` is the power entering the channel at that port
(sign conventions per port in the classes). The observer books, per sample of dt [s],

    E_in  += max(power_in, 0) dt,     E_out += max(-power_in, 0) dt     (both monotone).

Each site sends its E_in with its packets. With the newest remote value E_in,remote (its
maximum so far: a lost packet is covered by the next), the site observes

    W(k) = E_in,remote - E_out(k) + E_pc(k - 1),

the energy the channel still owes it; the channel is passive while W >= 0 at both ports.
When W < 0 the passivity controller dissipates exactly the deficit -W at this port, within
its clamp, and books it in E_pc. A deficit the clamp leaves stays in W and is dissipated
at the next samples. The observers use the channel-side variables (before the correction);
the energy the sites put into link and controllers together is then the channel's plus
E_pc, and it is >= W_master + W_slave >= 0 (E_in,remote lags the remote's E_in).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from teleop.errors import ConfigError
from teleop.jit.tdpa_kernel import (
    BOOKS,
    DISSIPATED,
    E_IN,
    E_IN_REMOTE,
    E_OUT,
    E_PC,
    W_OBSERVED,
    admittance_sample,
    impedance_sample,
    impedance_torque,
    observe_sample,
    received_motion,
)
from teleop.passivity.books import book


@dataclass(frozen=True)
class TdpaParams:
    """Clamps and thresholds of the passivity controllers.

    Attributes:
        damping_max: Largest adaptive damping beta on the impedance side [N s/m].
        damping_force_max: Largest damping force beta |v| on the impedance side [N]. The
            force that dissipates one sample's deficit, -W / (dt |v|), is at most the
            received force when no deficit was carried, so this clamp (unlike a damping
            clamp) does not leave deficits at low speed.
        velocity_min: Below this speed the impedance side does not damp (numerical guard
            for -W / (dt |v|^2) at v = 0) [m/s].
        force_min: Below this force the admittance side does not correct [N].
        correction_max: Largest velocity correction on the admittance side [m/s].
        drift_time_s: Time constant with which the admittance side's position drift
            (the integral of its corrections) is led back to zero [s], or None to keep it.
    """

    damping_max: float = math.inf
    damping_force_max: float = 10.0
    velocity_min: float = 1e-9
    force_min: float = 1e-3
    correction_max: float = 0.5
    drift_time_s: float | None = 1.0

    def __post_init__(self):
        for key in ("damping_max", "damping_force_max", "velocity_min", "force_min",
                    "correction_max"):  # fmt: skip
            value = getattr(self, key)
            if math.isnan(value) or value < 0:
                raise ConfigError(f"tdpa {key} = {value!r} must be a number >= 0")
        if self.drift_time_s is not None and not self.drift_time_s > 0:
            raise ConfigError(f"tdpa drift_time_s = {self.drift_time_s!r} must be > 0 or None")


class PortCorrection(NamedTuple):
    """One sample of a passivity controller.

    Attributes:
        value: The corrected force [N] (impedance side) or velocity [m/s] (admittance side).
        W_observed: W before the correction [J].
        dissipated: Energy the controller dissipated this sample [J].
        W: W after the correction [J].
    """

    value: np.ndarray
    W_observed: float
    dissipated: float
    W: float


class PassivityObserver:
    """Cumulative input and output energy of one port of the channel [J].

    Args:
        books: The port's books (:mod:`teleop.jit.tdpa_kernel`) [J] it shares with its
            controller (fresh zeros when None).
    """

    def __init__(self, books: np.ndarray | None = None):
        self.books = np.zeros(BOOKS) if books is None else books

    E_in = book(E_IN, "Energy that has entered the channel at this port [J] (monotone).")
    E_out = book(E_OUT, "Energy that has left the channel at this port [J] (monotone).")

    def observe(self, power_in_W: float, dt: float) -> None:
        """Book one sample of the power entering the channel [W] over dt [s]."""
        observe_sample(self.books, power_in_W, -math.inf, dt)


class _PortController:
    """Observer, dissipated energy and the remote E_in shared by both causalities."""

    def __init__(self, params: TdpaParams | None = None):
        self.params = params or TdpaParams()
        self.observer = PassivityObserver()
        self._books = self.observer.books

    def reset(self) -> None:
        """A new run: every energy booked so far back to zero."""
        self._books[:] = 0.0

    def _correction(self, value: np.ndarray) -> PortCorrection:
        """The last sample's books with its corrected value."""
        b = self._books
        W_observed, dissipated = float(b[W_OBSERVED]), float(b[DISSIPATED])
        return PortCorrection(value, W_observed, dissipated, W_observed + dissipated)

    E_pc = book(E_PC, "Energy the controller has dissipated [J].", path="_books")
    E_in_remote = book(
        E_IN_REMOTE, "The newest (largest) E_in the other side sent [J].", path="_books"
    )

    @property
    def W(self) -> float:
        """E_in,remote - E_out + E_pc [J]: >= 0 while the channel is passive at this port."""
        b = self._books
        return float(b[E_IN_REMOTE] - b[E_OUT] + b[E_PC])


class ImpedancePassivityController(_PortController):
    """The side that receives a force and sends its velocity (here: the master).

    ``f`` is the force applied to the arm at the port, so the power entering the channel
    is ``-f_rx . v``. On a deficit the force gets an adaptive damping,

        f = f_rx - beta v,   beta = min(-W / (dt |v|^2), damping_max, damping_force_max / |v|),

    (written f = f_rx + beta v in the literature's sign for the force the arm exerts),
    which dissipates beta |v|^2 dt; none below ``velocity_min``.
    """

    def __init__(self, params: TdpaParams | None = None):
        super().__init__(params)
        p = self.params  # frozen: the kernel's copy of the three below stays theirs
        self._prm = np.array((p.damping_max, p.damping_force_max, p.velocity_min))

    def torque(self, J, xdot, f_rx, E_in_remote: float, dt: float, local, limit, tau_out):
        """One sample at the arm's port, and the torque it applies, in one compiled call.

        The force f as :meth:`force` at the port velocity xdot, and tau_out = J^T f + local
        [N m] clipped to ``limit`` (:func:`teleop.jit.tdpa_kernel.impedance_torque`).

        Args:
            J: The arm's task Jacobian (m, n).
            xdot: Port velocity (m,) [m/s].
            f_rx: Received force (m,) [N].
            E_in_remote: Newest E_in the other side sent [J].
            dt: Sample period [s].
            local: What the site adds to J^T f (n,) [N m].
            limit: |tau| bound (n,) [N m].
            tau_out: The joint torque (n,) [N m], written in place.

        Returns:
            (f [N], some entry was clipped, the port power f . xdot [W]).
        """
        f = np.empty(len(f_rx))
        clipped, power = impedance_torque(self._books, self._prm, J, xdot, f_rx, E_in_remote,
                                          dt, local, limit, tau_out, f)  # fmt: skip
        return f, clipped, power

    def force(self, v: np.ndarray, f_rx: np.ndarray, E_in_remote: float, dt: float):
        """One sample: the force to apply [N] (the books as :meth:`step`'s, without them).

        Args:
            v: Port velocity (m,) [m/s].
            f_rx: Received force (m,) [N].
            E_in_remote: Newest E_in the other side sent [J].
            dt: Sample period [s].
        """
        p = self.params
        f = np.empty(len(f_rx))
        impedance_sample(
            self._books, v, f_rx, E_in_remote, dt, p.damping_max, p.damping_force_max,
            p.velocity_min, f,
        )  # fmt: skip
        return f

    def step(self, v: np.ndarray, f_rx: np.ndarray, E_in_remote: float, dt: float):
        """One sample: the force to apply [N] and the books (:class:`PortCorrection`)."""
        return self._correction(self.force(v, f_rx, E_in_remote, dt))


class AdmittancePassivityController(_PortController):
    """The side that receives a velocity and sends a force (here: the slave site).

    ``f`` is the force the site applies at the port (to the remote arm it stands for), so
    the power entering the channel is ``f . v``. On a deficit the velocity gets

        v_cmd = v_rx + alpha f,   alpha = -W / (dt |f|^2), |alpha f| <= correction_max,

    which dissipates alpha |f|^2 dt; none below ``force_min``. The force paired with the
    velocity is the one held over the sample (the previous tick's). The corrections
    integrate to a position drift d = int (v_cmd - v_rx) dt, applied as x_cmd = x_rx + d
    so position and velocity stay consistent; with ``drift_time_s`` = T the command also
    carries -d / T, which leads the drift back (that recovery is itself observed, so it
    can only happen while the channel has the energy for it).
    """

    def __init__(self, params: TdpaParams | None = None):
        super().__init__(params)
        self.drift: np.ndarray | None = None  # the position drift [m] (None before a sample)
        T = self.params.drift_time_s
        self.drift_rate = 0.0 if T is None else 1.0 / T  # 1 / drift_time_s [1/s]
        p = self.params
        self._prm = np.array((self.drift_rate, p.force_min, p.correction_max))

    def velocity(self, v_rx: np.ndarray, f: np.ndarray, E_in_remote: float, dt: float):
        """One sample: the velocity to use [m/s] (the books as :meth:`step`'s, without them).

        Args:
            v_rx: Received velocity (m,) [m/s].
            f: Force held at the port over this sample (m,) [N].
            E_in_remote: Newest E_in the other side sent [J].
            dt: Sample period [s].
        """
        if self.drift is None:
            self.drift = np.zeros(len(v_rx))
        p = self.params
        v = np.empty(len(v_rx))
        admittance_sample(
            self._books, self.drift, v_rx, f, E_in_remote, dt, self.drift_rate, p.force_min,
            p.correction_max, v,
        )  # fmt: skip
        return v

    def step(self, v_rx: np.ndarray, f: np.ndarray, E_in_remote: float, dt: float):
        """One sample: the velocity to use [m/s] and the books (:class:`PortCorrection`)."""
        return self._correction(self.velocity(v_rx, f, E_in_remote, dt))

    def reset(self) -> None:
        """A new run: the books at zero, no drift."""
        super().reset()
        self.drift = None

    def moved(self, J, v, x, v_rx, f, E_in_remote: float, dt: float):
        """One sample, and the received arm's motion moved with its correction.

        Args:
            J: The arm's task Jacobian (m, n) [m/rad].
            v: Its received joint velocity (n,) [rad/s].
            x: Its received task position (k <= m,) [m].
            v_rx: Its received task velocity (m,) [m/s].
            f: Force held at the port over this sample (m,) [N].
            E_in_remote: Newest E_in the other side sent [J].
            dt: Sample period [s].

        Returns:
            (joint velocity v + J^T (J J^T)^-1 (v_cmd - v_rx) [rad/s], position x + drift
            [m], task velocity v_cmd [m/s]), as :func:`teleop.jit.tdpa_kernel.received_motion`.
        """
        if self.drift is None:
            self.drift = np.zeros(len(v_rx))
        v_out, x_out, v_cmd = np.empty(len(v)), np.empty(len(x)), np.empty(len(v_rx))
        received_motion(self._books, self.drift, self._prm, J, v, x, v_rx, f, E_in_remote, dt,
                        v_out, x_out, v_cmd)  # fmt: skip
        return v_out, x_out, v_cmd

    def position(self, x_rx: np.ndarray) -> np.ndarray:
        """The position consistent with the corrected velocity, x_rx + drift [m]."""
        return x_rx if self.drift is None else x_rx + self.drift
