"""The P2OS packet codec and stream parser (robot/p2os/packet.py) against the byte vectors of
docs/p2os.md section 2, and fuzzed."""
import pytest
from hypothesis import given, settings, strategies as st

from robot.p2os.commands import Cmd
from robot.p2os.packet import Packet, Parser, checksum, command, frame, parse_int_arg


# (packet, hex bytes) from the protocol reference, section 2 (observed on the wire against ARIA)
VECTORS = [
    (command(Cmd.PULSE), "FA FB 03 00 00 00"),
    (command(Cmd.OPEN), "FA FB 03 01 00 01"),
    (command(Cmd.CLOSE), "FA FB 03 02 00 02"),
    (command(Cmd.ENABLE, 1), "FA FB 06 04 3B 01 00 05 3B"),
    (command(Cmd.MOVE, 100), "FA FB 06 08 3B 64 00 6C 3B"),
    (command(Cmd.VEL, -100), "FA FB 06 0B 1B 64 00 6F 1B"),
    (command(Cmd.HEAD, 15), "FA FB 06 0C 3B 0F 00 1B 3B"),
    (command(Cmd.DHEAD, -15), "FA FB 06 0D 1B 0F 00 1C 1B"),
    (command(Cmd.SETV, 300), "FA FB 06 06 3B 2C 01 32 3C"),
    (command(Cmd.CONFIG, 1), "FA FB 06 12 3B 01 00 13 3B"),
    (frame(2, b"AMRISim\0Pioneer\0p3dx-sh\0"), "FA FB 1B 02" + b"AMRISim\0Pioneer\0p3dx-sh\0".hex() + "5F 52"),
]


@pytest.mark.parametrize("pkt, hexstr", VECTORS)
def test_reference_vectors(pkt, hexstr):
    assert pkt == bytes.fromhex(hexstr.replace(" ", ""))
    # and the parser takes each one back
    (p,) = Parser().feed(pkt)
    assert frame(p.ptype, p.data) == pkt


def test_checksum_odd_length_xors_last_byte():
    # 3 bytes: word 0x0102, then 0x03 XORed (not added) into the low byte: 0x0102 ^ 0x03 = 0x0101
    assert checksum(bytes([1, 2, 3])) == 0x0101
    # even: plain 16-bit sum of big-endian words with wrap: 0xFFFF + 0x0002 = 0x0001
    assert checksum(bytes([0xFF, 0xFF, 0x00, 0x02])) == 0x0001


def test_negative_and_positive_int_args_round_trip():
    for v in (-32767, -1, 0, 1, 255, 256, 32767):
        p = Parser().feed(command(Cmd.VEL, v))[0]
        assert parse_int_arg(p.data) == v


def test_parser_splits_across_feeds_and_counts_bad():
    pkts = command(Cmd.MOVE, 100) + command(Cmd.DHEAD, -15)
    bad = bytearray(command(Cmd.ENABLE, 1))
    bad[-1] ^= 0x01
    stream = b"\x00\x11" + bytes(bad) + pkts
    parser = Parser()
    out = []
    for i in range(len(stream)):
        out += parser.feed(stream[i:i + 1])
    assert [p.ptype for p in out] == [Cmd.MOVE, Cmd.DHEAD]
    assert parser.stats.bad_checksum == 1 and parser.stats.ok == 2


def test_bad_length_is_counted_and_skipped():
    parser = Parser()
    out = parser.feed(b"\xfa\xfb\x01" + command(Cmd.PULSE))
    assert out == [Packet(0, b"")]
    assert parser.stats.bad_length == 1


def test_fa_fa_fb_does_not_lose_packet():
    # ARIA loses a packet after "FA FA FB"; a sliding search must not
    out = Parser().feed(b"\xfa" + command(Cmd.OPEN))
    assert out == [Packet(1, b"")]


def test_expire_drops_partial_packet():
    parser = Parser()
    assert parser.feed(command(Cmd.MOVE, 100)[:5]) == []
    parser.expire()
    assert parser.stats.timeout == 1 and parser.pending == 0
    assert parser.feed(command(Cmd.PULSE)) == [Packet(0, b"")]


packet_st = st.builds(lambda t, d: frame(t, d), st.integers(0, 255), st.binary(max_size=40))


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=600))
def test_arbitrary_bytes_never_raise(data):
    p = Parser()
    for k in range(0, len(data), 7):
        p.feed(data[k:k + 7])
    p.expire()


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.binary(max_size=30), packet_st), max_size=8), st.binary(max_size=30))
def test_packets_between_garbage_all_come_out_in_order(pairs, tail):
    # Garbage must not contain FA FB, else it may legitimately frame something; strip 0xFA from it.
    stream, expect = b"", []
    for junk, pkt in pairs:
        stream += junk.replace(b"\xfa", b"") + pkt
        expect.append(pkt)
    stream += tail.replace(b"\xfa", b"")
    got = [frame(p.ptype, p.data) for p in Parser().feed(stream)]
    assert got == expect


@settings(max_examples=300, deadline=None)
@given(packet_st, st.data())
def test_single_bit_flip_never_accepted_as_original(pkt, data):
    i = data.draw(st.integers(0, len(pkt) - 1))
    b = data.draw(st.integers(0, 7))
    bad = bytearray(pkt)
    bad[i] ^= 1 << b
    out = Parser().feed(bytes(bad))
    original = Packet(pkt[3], pkt[4:-2])
    # a flipped packet is either rejected or decodes as something else; never as the original
    assert original not in out


def test_parser_accepts_the_manuals_largest_byte_count_and_rejects_one_more():
    # byte count 249 (the AROS manual's maximum): type + 246 data bytes + checksum
    body = bytes([0x20]) + bytes(range(246))
    c = checksum(body)
    good = b"\xfa\xfb" + bytes([249]) + body + bytes([c >> 8, c & 0xFF])
    parser = Parser()
    (p,) = parser.feed(good)
    assert p.ptype == 0x20 and len(p.data) == 246
    body = bytes([0x20]) + bytes(247)
    c = checksum(body)
    too_long = b"\xfa\xfb" + bytes([250]) + body + bytes([c >> 8, c & 0xFF])
    assert parser.feed(too_long) == [] and parser.stats.bad_length >= 1


def test_expire_returns_a_packet_hidden_behind_a_bogus_header():
    parser = Parser()
    assert parser.feed(b"\xfa\xfb\x40" + bytes.fromhex("FAFB03000000")) == []   # waits for 64 bytes
    assert parser.expire() == [Packet(0, b"")]
    assert parser.stats.timeout == 1 and parser.pending == 0


def test_expire_all_leaves_nothing_pending():
    parser = Parser()
    parser.feed(b"\xfa\xfb\x40\x01\x02\xfa\xfb\x30\x05")      # two nested partial headers
    assert parser.expire_all() == [] and parser.pending == 0
    assert parser.stats.timeout == 2


def test_a_packet_inside_a_rejected_frame_is_still_found():
    # a bogus header whose count (9) swallows a whole PULSE; its checksum fails, and the search
    # restarts at the byte after its FA (sect. 4's recommendation), not after the 9 bytes (ARIA)
    stream = b"\xfa\xfb\x09" + bytes.fromhex("FAFB03000000") + b"\x55\x66\x77"
    parser = Parser()
    assert parser.feed(stream) == [Packet(0, b"")]
    assert parser.stats.bad_checksum == 1
