#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""mavpy: a small MAVLink 1 and 2 encoder and decoder with signing, written
from the protocol's published facts, independently of the core's codec, so
that tests/sim/test_mav_py.sh can check vigil-mav against a second
implementation in both directions.

Facts used (credited, not code): the message definitions (ids, field
names, types, array lengths, the <extensions/> mark, definition order) of
message_definitions/v1.0/common.xml and the files it includes (minimal.xml,
standard.xml) in github.com/mavlink/mavlink; the frame layouts, the
CRC-16/MCRF4XX checksum with CRC_EXTRA, field reordering, payload
truncation and message signing as the MAVLink specification (mavlink.io)
describes them. The CRC_EXTRA values of PUBLISHED are those of the C
headers generated from the same XML (github.com/mavlink/c_library_v2).

    python3 tests/support/mavpy.py selftest

checks the CRC against its catalogue value, SHA-256 against hashlib's
FIPS 180-4 "abc" vector, and each CRC_EXTRA computed from MESSAGES below
against PUBLISHED. Standard library only.
"""
import hashlib
import math
import struct
import sys

# The messages: "<id> <NAME>", then one line per field in definition
# order, "<type>[<n>] <name>" for an array; the fields after the line
# "extensions" are extension fields.
MESSAGES = """
0 HEARTBEAT
  uint8_t type
  uint8_t autopilot
  uint8_t base_mode
  uint32_t custom_mode
  uint8_t system_status
  uint8_t_mavlink_version mavlink_version
2 SYSTEM_TIME
  uint64_t time_unix_usec
  uint32_t time_boot_ms
32 LOCAL_POSITION_NED
  uint32_t time_boot_ms
  float x
  float y
  float z
  float vx
  float vy
  float vz
33 GLOBAL_POSITION_INT
  uint32_t time_boot_ms
  int32_t lat
  int32_t lon
  int32_t alt
  int32_t relative_alt
  int16_t vx
  int16_t vy
  int16_t vz
  uint16_t hdg
39 MISSION_ITEM
  uint8_t target_system
  uint8_t target_component
  uint16_t seq
  uint8_t frame
  uint16_t command
  uint8_t current
  uint8_t autocontinue
  float param1
  float param2
  float param3
  float param4
  float x
  float y
  float z
  extensions
  uint8_t mission_type
40 MISSION_REQUEST
  uint8_t target_system
  uint8_t target_component
  uint16_t seq
  extensions
  uint8_t mission_type
43 MISSION_REQUEST_LIST
  uint8_t target_system
  uint8_t target_component
  extensions
  uint8_t mission_type
44 MISSION_COUNT
  uint8_t target_system
  uint8_t target_component
  uint16_t count
  extensions
  uint8_t mission_type
  uint32_t opaque_id
45 MISSION_CLEAR_ALL
  uint8_t target_system
  uint8_t target_component
  extensions
  uint8_t mission_type
47 MISSION_ACK
  uint8_t target_system
  uint8_t target_component
  uint8_t type
  extensions
  uint8_t mission_type
  uint32_t opaque_id
51 MISSION_REQUEST_INT
  uint8_t target_system
  uint8_t target_component
  uint16_t seq
  extensions
  uint8_t mission_type
73 MISSION_ITEM_INT
  uint8_t target_system
  uint8_t target_component
  uint16_t seq
  uint8_t frame
  uint16_t command
  uint8_t current
  uint8_t autocontinue
  float param1
  float param2
  float param3
  float param4
  int32_t x
  int32_t y
  float z
  extensions
  uint8_t mission_type
76 COMMAND_LONG
  uint8_t target_system
  uint8_t target_component
  uint16_t command
  uint8_t confirmation
  float param1
  float param2
  float param3
  float param4
  float param5
  float param6
  float param7
77 COMMAND_ACK
  uint16_t command
  uint8_t result
  extensions
  uint8_t progress
  int32_t result_param2
  uint8_t target_system
  uint8_t target_component
84 SET_POSITION_TARGET_LOCAL_NED
  uint32_t time_boot_ms
  uint8_t target_system
  uint8_t target_component
  uint8_t coordinate_frame
  uint16_t type_mask
  float x
  float y
  float z
  float vx
  float vy
  float vz
  float afx
  float afy
  float afz
  float yaw
  float yaw_rate
85 POSITION_TARGET_LOCAL_NED
  uint32_t time_boot_ms
  uint8_t coordinate_frame
  uint16_t type_mask
  float x
  float y
  float z
  float vx
  float vy
  float vz
  float afx
  float afy
  float afz
  float yaw
  float yaw_rate
242 HOME_POSITION
  int32_t latitude
  int32_t longitude
  int32_t altitude
  float x
  float y
  float z
  float[4] q
  float approach_x
  float approach_y
  float approach_z
  extensions
  uint64_t time_usec
245 EXTENDED_SYS_STATE
  uint8_t vtol_state
  uint8_t landed_state
253 STATUSTEXT
  uint8_t severity
  char[50] text
  extensions
  uint16_t id
  uint8_t chunk_seq
"""

# MAVLINK_MSG_ID_<NAME>_CRC of the generated C headers.
PUBLISHED = {
    "HEARTBEAT": 50, "SYSTEM_TIME": 137, "LOCAL_POSITION_NED": 185,
    "GLOBAL_POSITION_INT": 104, "MISSION_ITEM": 254, "MISSION_REQUEST": 230,
    "MISSION_REQUEST_LIST": 132, "MISSION_COUNT": 221,
    "MISSION_CLEAR_ALL": 232, "MISSION_ACK": 153, "MISSION_REQUEST_INT": 196,
    "MISSION_ITEM_INT": 38, "COMMAND_LONG": 152, "COMMAND_ACK": 143,
    "SET_POSITION_TARGET_LOCAL_NED": 143, "POSITION_TARGET_LOCAL_NED": 140,
    "HOME_POSITION": 104, "EXTENDED_SYS_STATE": 130, "STATUSTEXT": 83,
}

# type: (struct code, size in bytes)
TYPES = {
    "char": ("s", 1), "int8_t": ("b", 1), "uint8_t": ("B", 1),
    "int16_t": ("h", 2), "uint16_t": ("H", 2), "int32_t": ("i", 4),
    "uint32_t": ("I", 4), "float": ("f", 4), "int64_t": ("q", 8),
    "uint64_t": ("Q", 8), "double": ("d", 8),
}

STX1, STX2 = 0xFE, 0xFD
SIGNED = 0x01


class Field:
    def __init__(self, ctype, name, count, ext):
        # uint8_t_mavlink_version is a uint8_t on the wire and in CRC_EXTRA
        self.ctype = "uint8_t" if ctype == "uint8_t_mavlink_version" else ctype
        self.name = name
        self.count = count  # 0: a scalar
        self.ext = ext
        self.code, self.size = TYPES[self.ctype]

    def wire_size(self):
        return self.size * max(self.count, 1)

    def zero(self):
        if self.ctype == "char":
            return b""
        z = 0.0 if self.code in "fd" else 0
        return [z] * self.count if self.count else z


class Message:
    def __init__(self, msgid, name, fields):
        self.id = msgid
        self.name = name
        self.fields = fields  # definition order
        base = [f for f in fields if not f.ext]
        # largest type first, definition order among equals (sorted is stable)
        self.wire = sorted(base, key=lambda f: -f.size) + [f for f in fields if f.ext]
        self.min_len = sum(f.wire_size() for f in base)
        self.max_len = sum(f.wire_size() for f in fields)
        self.crc_extra = crc_extra(name, self.wire[:len(base)])

    def field(self, name):
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError("%s has no field %s" % (self.name, name))

    def pack(self, values):
        """The untruncated payload (max_len bytes) of values (name -> value;
        missing fields are 0)."""
        out = b""
        for f in self.wire:
            v = values.get(f.name, f.zero())
            if f.ctype == "char":
                out += struct.pack("<%ds" % f.count, bytes(v))
            elif f.count:
                out += struct.pack("<%d%s" % (f.count, f.code), *v)
            else:
                out += struct.pack("<" + f.code, v)
        return out

    def unpack(self, payload, v1=False):
        """Field values from a payload, missing bytes read as 0; MAVLink 1
        carries no extension."""
        limit = self.min_len if v1 else self.max_len
        buf = bytes(payload[:limit]).ljust(self.max_len, b"\0")
        values, off = {}, 0
        for f in self.wire:
            n = f.wire_size()
            chunk = buf[off:off + n]
            off += n
            if f.ctype == "char":
                values[f.name] = chunk
            elif f.count:
                values[f.name] = list(struct.unpack("<%d%s" % (f.count, f.code), chunk))
            else:
                values[f.name] = struct.unpack("<" + f.code, chunk)[0]
        return values


def crc16(data, crc=0xFFFF):
    """CRC-16/MCRF4XX (X.25 polynomial reflected, no final xor)."""
    for b in data:
        t = b ^ (crc & 0xFF)
        t = (t ^ (t << 4)) & 0xFF
        crc = ((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4)) & 0xFFFF
    return crc


def crc_extra(name, base_wire):
    c = crc16((name + " ").encode())
    for f in base_wire:
        c = crc16((f.ctype + " " + f.name + " ").encode(), c)
        if f.count:
            c = crc16(bytes([f.count]), c)
    return (c & 0xFF) ^ (c >> 8)


def parse_table(text):
    msgs, cur, ext = [], None, False
    for line in text.splitlines():
        if not line.strip():
            continue
        if not line[0].isspace():
            msgid, name = line.split()
            cur = (int(msgid), name, [])
            msgs.append(cur)
            ext = False
        elif line.strip() == "extensions":
            ext = True
        else:
            ctype, fname = line.split()
            count = 0
            if ctype.endswith("]"):
                ctype, n = ctype[:-1].split("[")
                count = int(n)
            cur[2].append(Field(ctype, fname, count, ext))
    return [Message(*m) for m in msgs]


TABLE = parse_table(MESSAGES)
BY_NAME = {m.name: m for m in TABLE}
BY_ID = {m.id: m for m in TABLE}


def f32(x):
    """x rounded to a float32, as the wire holds it."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def signature(key, frame, link, timestamp):
    """The 13 bytes after a signed frame: link id, timestamp, tag."""
    tail = bytes([link]) + struct.pack("<Q", timestamp)[:6]
    return tail + hashlib.sha256(key + frame + tail).digest()[:6]


def encode(name, values=None, sysid=1, comp=1, seq=0, v1=False, key=None,
           link=0, timestamp=0, truncate=True, incompat=0, payload=None,
           bad_crc=False, bad_tag=False):
    """One frame. payload overrides the packed fields (for frames of odd
    lengths); incompat adds flags; bad_crc and bad_tag spoil the frame."""
    m = BY_NAME.get(name)
    msgid = m.id if m else int(name)
    if payload is None:
        payload = m.pack(values or {})
        if v1:
            payload = payload[:m.min_len]
        elif truncate:
            n = len(payload)
            while n > 1 and payload[n - 1] == 0:
                n -= 1
            payload = payload[:n]
    extra = m.crc_extra if m else 0
    if v1:
        head = bytes([len(payload), seq, sysid, comp, msgid])
        start = STX1
    else:
        flags = incompat | (SIGNED if key is not None else 0)
        head = bytes([len(payload), flags, 0, seq, sysid, comp]) + \
            struct.pack("<I", msgid)[:3]
        start = STX2
    crc = crc16(head + payload + bytes([extra]))
    if bad_crc:
        crc ^= 0x0100
    frame = bytes([start]) + head + payload + struct.pack("<H", crc)
    if key is not None and not v1:
        sig = signature(key, frame, link, timestamp)
        if bad_tag:
            sig = sig[:12] + bytes([sig[12] ^ 0x01])
        frame += sig
    return frame


def decode(data, key=None):
    """The frames of a byte stream: a list of dicts (v1, msgid, name, sys,
    comp, seq, len, values; link and timestamp when signed; name None for
    an id not in the table) or ("!", reason) for a refused frame. Without
    a key, signatures are not checked; with one, every frame must carry a
    valid one."""
    out, i, n = [], 0, len(data)
    while i < n:
        b = data[i]
        if b not in (STX1, STX2) or i + 1 >= n:
            i += 1
            continue
        plen = data[i + 1]
        v1 = b == STX1
        hlen = 6 if v1 else 10
        if v1:
            seq, sysid, comp, msgid = data[i + 2], data[i + 3], data[i + 4], data[i + 5]
            flags = 0
        else:
            if i + hlen > n:
                break
            flags = data[i + 2]
            seq, sysid, comp = data[i + 4], data[i + 5], data[i + 6]
            msgid = data[i + 7] | data[i + 8] << 8 | data[i + 9] << 16
            if flags & ~SIGNED:
                out.append(("!", "bad-incompat-flags"))
                i += 1
                continue
        flen = hlen + plen + 2 + (13 if flags & SIGNED else 0)
        if i + flen > n:
            break
        frame = data[i:i + flen]
        payload = frame[hlen:hlen + plen]
        m = BY_ID.get(msgid)
        rec = {"v1": v1, "msgid": msgid, "name": m.name if m else None,
               "sys": sysid, "comp": comp, "seq": seq, "len": plen}
        if m:
            crc = struct.unpack("<H", frame[hlen + plen:hlen + plen + 2])[0]
            if crc != crc16(frame[1:hlen + plen] + bytes([m.crc_extra])):
                out.append(("!", "bad-crc"))
                i += 1
                continue
        if key is not None:
            if not flags & SIGNED:
                out.append(("!", "unsigned"))
                i += flen
                continue
            sig = frame[-13:]
            if hashlib.sha256(key + frame[:-13] + sig[:7]).digest()[:6] != sig[7:]:
                out.append(("!", "bad-signature"))
                i += flen
                continue
        if flags & SIGNED:
            sig = frame[-13:]
            rec["link"] = sig[0]
            rec["timestamp"] = struct.unpack("<Q", sig[1:7] + b"\0\0")[0]
        if m:
            rec["values"] = m.unpack(payload, v1)
        out.append(rec)
        i += flen
    return out


def fmt_float(x):
    if math.isnan(x):
        return "-nan" if math.copysign(1.0, x) < 0 else "nan"
    return "%.9g" % x


def fmt_text(b):
    b = bytes(b).split(b"\0", 1)[0]
    s = ""
    for c in b:
        if c == 0x22:
            s += '\\"'
        elif c == 0x5C:
            s += "\\\\"
        elif 0x20 <= c < 0x7F:
            s += chr(c)
        else:
            s += "\\x%02x" % c
    return '"' + s + '"'


def fmt_value(f, v):
    if f.ctype == "char":
        return fmt_text(v)
    one = fmt_float if f.code in "fd" else str
    if f.count:
        return ",".join(one(x) for x in v)
    return one(v)


def line(name, sysid, comp, seq, values):
    """The line vigil-mav decode prints for a frame of a known message."""
    m = BY_NAME[name]
    parts = ["%d %s sys=%d comp=%d seq=%d" % (m.id, name, sysid, comp, seq)]
    for f in m.fields:
        parts.append("%s=%s" % (f.name, fmt_value(f, values.get(f.name, f.zero()))))
    return " ".join(parts)


def selftest():
    fails = []
    if crc16(b"123456789") != 0x6F91:
        fails.append("CRC-16/MCRF4XX of '123456789' is 0x%04X, not 0x6F91" % crc16(b"123456789"))
    if hashlib.sha256(b"abc").hexdigest()[:16] != "ba7816bf8f01cfea":
        fails.append("SHA-256('abc')")
    for m in TABLE:
        if PUBLISHED.get(m.name) != m.crc_extra:
            fails.append("%s: CRC_EXTRA %d computed, %s published" % (m.name, m.crc_extra, PUBLISHED.get(m.name)))
    for f in fails:
        print("  FAIL: mavpy: " + f)
    if not fails:
        print("  ok: mavpy: CRC check value 0x6F91; CRC_EXTRA of %d messages computed from the field list equals the published value" % len(TABLE))
    return not fails


if __name__ == "__main__":
    if sys.argv[1:] == ["selftest"]:
        sys.exit(0 if selftest() else 1)
    print("usage: mavpy.py selftest", file=sys.stderr)
    sys.exit(2)
