"""The fault injector (robot/sim/faults.py): its grammar, and what each fault does to the
simulated robot's bytes, read with the independent codec of tests/helpers/p2os_wire.py."""
from __future__ import annotations

import pytest

from robot.errors import ConfigError
from robot.sim.faults import parse_faults

from tests.helpers.p2os_wire import ENABLE, MOVE, PULSE, VEL, pkt, sip, split, tail
from tests.helpers.sim_rig import Rig


# ============================================================ faults (robot/sim/faults.py)
def test_fault_garbage_between_packets():
    r = Rig(faults="garbage=1.0", seed=3)
    r.send(PULSE)
    r.connect(enable=False)
    r.run(1.0)
    got, bad = split(bytes(r.raw))
    assert len([1 for t, _ in got if t == 0x32]) == 10       # everything still comes through
    # a packet of d data bytes takes d + 6 bytes; every packet had at least one byte before it
    extra = len(r.raw) - sum(len(d) + 6 for _, d in got)
    assert extra >= len(got)
    assert extra == r.robot.faults.stats.garbage_bytes


def test_fault_checksum_corrupts_frames():
    r = Rig(faults="checksum=1.0")
    r.robot.receive(pkt(PULSE))
    out = r.robot.pop_output()
    assert len(out) == 6 and out[:5] == bytes.fromhex("FAFB030000") and out[5] != 0
    assert split(out) == ([], 1)


def test_fault_drop_loses_about_that_share_of_sips():
    r = Rig(faults="drop=0.5", seed=1)
    r.connect(enable=False)
    r.run(20.0, step=0.05, keepalive=0.5)
    n = len(r.sips())
    assert 60 <= n <= 140                     # 200 cycles, half dropped (binomial sd 7)
    assert r.robot.stats.sips == 200 or abs(r.robot.stats.sips - 200) <= 1


def test_fault_cut_silences_both_directions():
    r = Rig(faults="cut=1@0.5")
    r.connect(enable=False)
    t_open = r.clock.t
    r.run(0.7)
    r.send(ENABLE, 1)                         # lost in the cut
    r.run(1.3)
    times = [t - t_open for t, _, _ in r.sips()]
    assert not [t for t in times if 0.5 <= t < 1.5]
    assert [t for t in times if t < 0.5] and [t for t in times if t >= 1.5]
    assert r.last_sip()[2]["flags"] & 1 == 0


def test_fault_stalled_wheel():
    r = Rig(faults="stall=left@0.3+0.5")
    r.connect()
    t_open = r.clock.t
    r.run(0.4)
    r.send(VEL, 200)
    r.run(0.3)
    during = [(t - t_open, v) for t, _, v in r.sips() if 0.35 < t - t_open < 0.75]
    assert during and all(v["stall"] == 0x0001 and v["l"] == 0 for _, v in during)
    r.run(0.5)
    r.send(VEL, 200)
    r.run(1.0, keepalive=0.5)
    assert r.last_sip()[2]["stall"] == 0 and r.last_sip()[2]["l"] == 200


def test_fault_estop_pressed():
    r = Rig(faults="estop@0.5+1")
    r.connect()
    t_open = r.clock.t
    r.send(VEL, 300)
    r.run(1.0, keepalive=0.3)
    s = r.last_sip()[2]
    assert s["flags"] & (1 << 5) and s["flags"] & 1 == 0 and s["l"] == 0
    r.send(ENABLE, 1)                         # refused while pressed
    r.run(0.1)
    assert r.last_sip()[2]["flags"] & 1 == 0
    r.run(0.6, keepalive=0.3)
    assert r.clock.t - t_open > 1.5
    s = r.last_sip()[2]
    assert s["flags"] & (1 << 5) == 0 and s["flags"] & 1 == 0   # released, motors still off
    r.send(ENABLE, 1)
    r.run(0.1)
    assert r.last_sip()[2]["flags"] & 1


def test_fault_battery_sag_reports_the_lower_voltage_in_its_window_only():
    r = Rig(faults="battery=10.8@0.4+0.6,battery=10.2@0.7+0.25")
    r.connect()
    t_open = r.clock.t
    r.run(1.5, keepalive=0.5)
    volts = [(t - t_open, sip(d)["battery"] / 10, tail(d)["battery_x10"] / 10)
             for t, ty, d in r.log if ty in (0x32, 0x33)]
    assert all(b == b10 for _, b, b10 in volts)                           # both fields agree
    assert {b for t, b, _ in volts if t < 0.35} == {13.0}                 # nominal before
    assert {b for t, b, _ in volts if 0.45 < t < 0.65} == {10.8}
    assert {b for t, b, _ in volts if 0.75 < t < 0.9} == {10.2}           # the lower of two overlapping
    assert {b for t, b, _ in volts if t > 1.05} == {13.0}                 # charged again after it


def test_faults_are_reproducible_by_seed():
    def stream(seed):
        r = Rig(faults="garbage=0.3,checksum=0.2,drop=0.2", seed=seed)
        r.connect(enable=False, check=False)
        r.run(3.0, keepalive=0.5)
        assert r.robot.is_open
        return bytes(r.raw)

    assert stream(5) == stream(5)
    assert stream(5) != stream(6)


@pytest.mark.parametrize("token", ["garbage=1.5", "drop=x", "cut=3", "stall=middle@4", "estop=6",
                                   "battery=11", "battery=x@2", "bogus", "drop=0.1,drop=0.2", "garbage=0.1,,drop=0.1", "cut=1@-2"])
def test_bad_fault_spec_names_the_token(token):
    with pytest.raises(ConfigError) as err:
        parse_faults(token, "--faults")
    msg = str(err.value)
    assert "--faults" in msg
    assert any(part in msg for part in token.split(",") if part)


def test_fault_spec_grammar():
    s = parse_faults("garbage=0.02, checksum=0.01,drop=0.1,cut=3@5,stall=left@4,stall=both@1+2.5,estop@6+1")
    assert (s.garbage, s.checksum, s.drop) == (0.02, 0.01, 0.1)
    assert [(w.start_s, w.duration_s) for w in s.cuts] == [(5.0, 3.0)]
    assert [(b, w.start_s, w.duration_s) for b, w in s.stalls] == [(0x0001, 4.0, None), (0x0101, 1.0, 2.5)]
    assert [(w.start_s, w.duration_s) for w in s.estops] == [(6.0, 1.0)]
    b = parse_faults("battery=10.8@5+2,battery=9@7")
    assert [(v, w.start_s, w.duration_s) for v, w in b.sags] == [(10.8, 5.0, 2.0), (9.0, 7.0, None)] and b
    assert not parse_faults("")


def test_fault_checksum_always_changes_the_checksum():
    """Each corruption must change the checksum (a flip by 0 would let a 'corrupted' packet through)."""
    import numpy as np

    from robot.sim.faults import FaultInjector

    inj = FaultInjector(parse_faults("checksum=1"), np.random.default_rng(11))
    good = pkt(MOVE, 100)
    for _ in range(3000):
        out = inj.outgoing(good, is_sip=True)
        assert out[:-1] == good[:-1] and out[-1] != good[-1]
    assert inj.stats.corrupted == 3000


def test_fault_burst_garbles_and_drops_sips_in_its_window_only():
    r = Rig(faults="burst=1@0.5")
    r.connect(enable=False)
    t_open = r.clock.t
    r.run(2.0, keepalive=0.3)
    times = [t - t_open for t, _, _ in r.sips()]
    before, during, after = ([t for t in times if t < 0.5], [t for t in times if 0.5 <= t < 1.5],
                             [t for t in times if t >= 1.5])
    assert len(before) >= 4 and len(after) >= 4                  # every SIP outside the burst
    assert 1 <= len(during) <= 8                                 # about half of its 10 lost
    assert r.robot.faults.stats.dropped_sips == 10 - len(during)
    assert r.robot.faults.stats.garbage_bursts >= len(during)    # every packet in it preceded by garbage


def test_fault_windows_can_be_added_to_a_running_robot():
    r = Rig()
    r.connect(enable=False)
    t_open = r.clock.t
    r.run(0.5, keepalive=0.3)
    with pytest.raises(ConfigError):
        r.robot.faults.add("drop=0.5")
    r.robot.faults.add("cut=0.5@0.7,battery=10.1@0.7+0.5")
    r.run(1.0, keepalive=0.3)
    times = [t - t_open for t, _, _ in r.sips()]
    assert not [t for t in times if 0.7 <= t < 1.2] and [t for t in times if t >= 1.2]
    assert r.robot.faults.battery_v(0.9, 13.0) == 10.1 and r.robot.faults.battery_v(1.3, 13.0) == 13.0
