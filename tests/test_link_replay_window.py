"""The receiver's window of sequence numbers (teleop.link.replay_window)."""

from teleop.link.replay_window import JUMP_SLACK, RATE_MARGIN, WINDOW, ReplayWindow


def _took(window: ReplayWindow, seq: int, t: float = 0.0) -> str | None:
    """The verdict on seq, and seq marked when it passes."""
    verdict = window.verdict(seq, t)
    if verdict is None:
        window.mark(seq, t)
    return verdict


def test_new_numbers_pass_and_a_replay_is_refused():
    w = ReplayWindow(1000.0)
    assert [_took(w, s) for s in (0, 1, 2, 5, 3)] == [None] * 5  # 3: reordered, not seen
    assert [_took(w, s) for s in (5, 3, 0, 2)] == ["replay"] * 4
    assert _took(w, 4) is None and w.newest == 5


def test_a_number_too_far_behind_the_newest_is_a_replay():
    w = ReplayWindow(1000.0)
    _took(w, 0)
    _took(w, 100, 1.0)
    _took(w, 100 + WINDOW - 1, 2.0)
    assert w.verdict(100, 2.0) == "replay"  # seen
    assert w.verdict(99, 2.0) == "replay"  # WINDOW behind: forgotten, so refused
    assert w.verdict(101, 2.0) is None  # inside the window, never seen


def test_the_forged_last_sequence_number_is_a_jump_and_changes_nothing():
    w = ReplayWindow(1000.0)
    for s in range(10):
        _took(w, s, 1e-3 * s)
    assert _took(w, 2**64 - 1, 0.01) == "seq_jump"
    assert w.newest == 9 and _took(w, 10, 0.011) is None  # the real sender goes on


def test_the_jump_allowed_grows_with_the_time_since_the_newest():
    w = ReplayWindow(1000.0, newest=0, t=0.0)
    assert w.verdict(JUMP_SLACK, 0.0) is None and w.verdict(JUMP_SLACK + 1, 0.0) == "seq_jump"
    late = JUMP_SLACK + int(RATE_MARGIN * 1000.0 * 2.0)  # a 2 s outage at 1 kHz
    assert w.verdict(late, 2.0) is None and w.verdict(late + 2, 2.0) == "seq_jump"


def test_a_window_that_starts_at_a_hello_refuses_the_hellos_number():
    w = ReplayWindow(1000.0, newest=3, t=0.0)
    assert w.verdict(3, 0.0) == "replay" and w.verdict(4, 0.0) is None
