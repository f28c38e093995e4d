"""The simulated channel's per-packet fate, for a block of packets at once (docs/delay.md).

From each packet's draws (u_loss, u_state uniform on [0, 1), e standardized jitter) in send
order: the Gilbert-Elliott chain steps once per packet on u_state (good -> bad when
u_state < enter, bad -> good when u_state < leave); a packet is lost while the chain is bad
or when u_loss < loss; else it takes max(0, delay + jitter e) [s] to arrive.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit

LOST = -1.0  # the delay of a lost packet


@njit
def packet_delays(u_loss, u_state, e, delay_s, jitter_s, loss, enter, leave, bad, out) -> bool:
    """Each packet's delay [s] into ``out`` (LOST for a lost one), in send order.

    Args:
        u_loss: Uniform draws of the independent loss (n,).
        u_state: Uniform draws of the Gilbert-Elliott step (n,).
        e: Jitter samples of mean 0 and deviation 1 (n,).
        delay_s: Mean delay [s].
        jitter_s: Delay deviation [s].
        loss: Independent loss probability.
        enter: Chain's good -> bad probability per packet.
        leave: Chain's bad -> good probability per packet.
        bad: The chain's state before the block's first packet.
        out: The delays (n,) [s], written in place.

    Returns:
        The chain's state after the block's last packet.
    """
    for i in range(u_loss.shape[0]):
        bad = (u_state[i] >= leave) if bad else (u_state[i] < enter)
        if bad or u_loss[i] < loss:
            out[i] = LOST
        else:
            out[i] = max(0.0, delay_s + jitter_s * e[i])
    return bad


def block_delays(draws: np.ndarray, params, bad: bool) -> tuple[np.ndarray, bool]:
    """(delays [s] of the block's packets, chain state after it) from draws (3, n)."""
    out = np.empty(draws.shape[1])
    p = params
    bad = packet_delays(draws[0], draws[1], draws[2], p.delay_s, p.jitter_s, p.loss,
                        p.burst_enter, p.burst_leave, bad, out)  # fmt: skip
    return out, bool(bad)
