"""A packet layout as a table, compiled once, that both encodes and decodes (docs/p2os.md sect. 3).

A layout is a tuple of ``(name, kind)`` in wire order; kind is a little-endian :mod:`struct`
code (``B b H h I i``) or ``"s"`` for a NUL-terminated string.  :class:`Layout` compiles the
table into runs of fixed-size fields (one :class:`struct.Struct` per run) separated by the
strings, so the CONFIG packet (sect. 11) and the SIP's optional tail (sect. 10) are each
described once and read by the driver, written by the simulated robot, from the same table.

Decoding is ARIA's: a packet may end early; the fields missing at its end are None.
Encoding writes the fields in order up to a named last one; a missing or out-of-range value
raises ValueError naming the field.
"""
from __future__ import annotations

import struct
from typing import Mapping

KINDS = "BbHhIi"


class Layout:
    """``Layout(fields)``: ``decode(bytes) -> dict`` and ``encode(dict, upto=None) -> bytes``."""

    def __init__(self, fields: tuple[tuple[str, str], ...]):
        self.fields = tuple(fields)
        self.names = tuple(n for n, _ in self.fields)
        if len(set(self.names)) != len(self.names):
            raise ValueError("layout has a field name twice")
        # runs: ("s", name) for a string, or (Struct, names, per-field Structs) for fixed fields
        self._runs: list[tuple] = []
        run: list[tuple[str, str]] = []
        for name, kind in self.fields:
            if kind == "s":
                self._flush(run)
                self._runs.append(("s", name))
            elif kind in KINDS:
                run.append((name, kind))
            else:
                raise ValueError(f"field {name!r}: unknown kind {kind!r} (one of {KINDS} or s)")
        self._flush(run)

    def _flush(self, run: list[tuple[str, str]]) -> None:
        if run:
            st = struct.Struct("<" + "".join(k for _, k in run))
            self._runs.append((st, tuple(n for n, _ in run), tuple(struct.Struct("<" + k) for _, k in run)))
            run.clear()

    # ------------------------------------------------------------------ decode
    def decode(self, data: bytes) -> dict[str, str | int | None]:
        """Every field of the table; the ones missing at the end of ``data`` are None."""
        out: dict[str, str | int | None] = dict.fromkeys(self.names)
        off = 0
        for run in self._runs:
            if off >= len(data):
                break
            if run[0] == "s":
                end = data.find(b"\0", off)
                if end < 0:
                    break                       # a string cut off: it and everything after are missing
                out[run[1]] = data[off:end].decode("latin-1")
                off = end + 1
                continue
            st, names, singles = run
            if off + st.size <= len(data):
                out.update(zip(names, st.unpack_from(data, off)))
                off += st.size
                continue
            for name, one in zip(names, singles):   # the packet ends inside this run
                if off + one.size > len(data):
                    return out
                out[name] = one.unpack_from(data, off)[0]
                off += one.size
            return out
        return out

    # ------------------------------------------------------------------ encode
    def encode(self, values: Mapping[str, str | int], upto: str | None = None) -> bytes:
        """The fields in wire order up to and including ``upto`` (default: all), from ``values``."""
        last = self.names.index(upto) if upto is not None else len(self.names) - 1
        wanted = set(self.names[:last + 1])
        parts: list[bytes] = []
        for run in self._runs:
            if run[0] == "s":
                name = run[1]
                if name not in wanted:
                    break
                text = _value(values, name)
                raw = text.encode("latin-1") if isinstance(text, str) else bytes(text)
                if b"\0" in raw:
                    raise ValueError(f"field {name!r}: a NUL inside the string {text!r}")
                parts.append(raw + b"\0")
                continue
            st, names, singles = run
            names = tuple(n for n in names if n in wanted)
            ints = [int(_value(values, n)) for n in names]
            if len(names) == len(run[1]):
                try:
                    parts.append(st.pack(*ints))
                    continue
                except struct.error:
                    pass                                   # find the field that does not fit, below
            for name, one, v in zip(names, singles, ints):
                try:
                    parts.append(one.pack(v))
                except struct.error as err:
                    raise ValueError(f"field {name!r}: value {v!r} does not fit ({err})") from err
            break                                          # the run was cut at ``upto``
        return b"".join(parts)


def _value(values: Mapping, name: str):
    try:
        return values[name]
    except KeyError as err:
        raise ValueError(f"field {name!r} has no value to encode") from err
