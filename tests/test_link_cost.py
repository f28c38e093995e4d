"""``python -m teleop.link.link_cost``: the protection's cost per packet, timed (no socket)."""

from teleop.link.link_cost import link_cost, main


def test_the_link_cost_times_both_directions_without_refusing_a_packet(capsys):
    figures = link_cost("paper", 200)  # (it raises if a timed packet was refused)
    assert set(figures) == {"master->slave", "slave->master"}
    assert figures["master->slave"]["bytes"] == 304 and figures["slave->master"]["bytes"] == 80
    for f in figures.values():
        for key in ("send_us", "receive_us", "cpu_receive_us", "layout_receive_us"):
            median, p99 = f[key]
            assert 0 < median <= p99
    main(["paper", "100"])
    out = capsys.readouterr().out
    assert "master site" in out and "slave site" in out and "% of the 1 ms period" in out
