#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The cross-check of vigil-mav against mavpy (tests/sim/test_mav_py.sh).

    python3 tests/support/mav_cross.py build/sim/vigil-mav

Prints "  ok: ..." and "  FAIL: ..." lines; exits 1 on a failure. Values
are drawn with Python's random under a fixed seed, so a run is repeatable.
"""
import math
import os
import random
import struct
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mavpy  # noqa: E402

SEED = 21
RANDOM_CASES = 12  # random value sets per message, besides the fixed ones
KEY = bytes(range(32))
OTHER = bytes([0xFF]) + bytes(range(1, 32))
MINUTE = 6000000  # the signing timestamp's unit is 10 us

MAV = sys.argv[1]
rng = random.Random(SEED)
fails = []
counts = {}


def fail(what, detail):
    counts[what] = counts.get(what, 0) + 1
    if counts[what] <= 5:
        fails.append("%s: %s" % (what, detail))


def run(args, data=b""):
    p = subprocess.run([MAV] + args, input=data, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, check=False)
    return p.returncode, p.stdout, p.stderr


# ---- values -------------------------------------------------------------------
INT_RANGE = {"b": (-2**7, 2**7 - 1), "B": (0, 2**8 - 1), "h": (-2**15, 2**15 - 1),
             "H": (0, 2**16 - 1), "i": (-2**31, 2**31 - 1), "I": (0, 2**32 - 1),
             "q": (-2**63, 2**63 - 1), "Q": (0, 2**64 - 1)}
FLT_MAX = struct.unpack("<f", bytes.fromhex("ffff7f7f"))[0]
NAN = struct.unpack("<f", bytes.fromhex("0000c07f"))[0]
NEG_NAN = struct.unpack("<f", bytes.fromhex("0000c0ff"))[0]
SPECIAL_FLOATS = [0.0, -0.0, 1.5, -1.5, mavpy.f32(3.4e38), -FLT_MAX, FLT_MAX,
                  mavpy.f32(0.1), mavpy.f32(-1e-7), 1.17549435e-38, math.inf,
                  -math.inf, NAN, NEG_NAN]
TEXT_BYTES = b'"\\ azAZ09~\x01\x1f\x7f\x80\xc3\xa9\xff'


def rand_float():
    r = rng.random()
    if r < 0.3:
        return rng.choice(SPECIAL_FLOATS)
    if r < 0.6:
        return mavpy.f32(rng.uniform(-1e4, 1e4))
    # any float32 with a finite exponent, normal
    bits = rng.getrandbits(32)
    if (bits >> 23) & 0xFF in (0, 0xFF):
        bits ^= 0x40000000
    return struct.unpack("<f", struct.pack("<I", bits))[0]


def rand_int(code):
    lo, hi = INT_RANGE[code]
    r = rng.random()
    if r < 0.25:
        return rng.choice([lo, hi, 0, -1 if lo < 0 else 1])
    if r < 0.5:
        return rng.randint(max(lo, -300), min(hi, 300))
    return rng.randint(lo, hi)


def rand_text(count):
    n = rng.choice([0, 1, count, rng.randint(0, count)])
    return bytes(rng.choice(TEXT_BYTES) if rng.random() < 0.5 else rng.randint(1, 255)
                 for _ in range(n))


def value(f, mode):
    """A value for field f: mode "zero", "max", "min", "special" (index
    into the special floats) or "random"."""
    if f.ctype == "char":
        if mode == "max":
            return b"\xff" * f.count
        if mode == "min":
            return b'say "hi" \\ caf\xc3\xa9'
        if mode == "zero":
            return b""
        return rand_text(f.count)

    def one(i):
        if f.code == "f":
            if mode == "zero":
                return 0.0
            if mode == "max":
                return FLT_MAX
            if mode == "min":
                return -FLT_MAX
            if isinstance(mode, int):
                return SPECIAL_FLOATS[(mode + i) % len(SPECIAL_FLOATS)]
            return rand_float()
        lo, hi = INT_RANGE[f.code]
        if mode == "zero":
            return 0
        if mode == "max":
            return hi
        if mode == "min":
            return lo
        if isinstance(mode, int):
            return [lo, hi, 0, 1, lo + 1, hi - 1][(mode + i) % 6]
        return rand_int(f.code)
    if f.count:
        return [one(i) for i in range(f.count)]
    return one(0)


def value_sets(m):
    modes = ["zero", "max", "min"] + list(range(len(SPECIAL_FLOATS))) + ["random"] * RANDOM_CASES
    for mode in modes:
        yield {f.name: value(f, mode) for f in m.fields}


def arg(f, v):
    """The command-line text of a value for vigil-mav encode."""
    if f.ctype == "char":
        return v
    if f.code == "f":
        txt = [mavpy.fmt_float(x) for x in (v if f.count else [v])]
    else:
        txt = [str(x) for x in (v if f.count else [v])]
    return ",".join(txt).encode()


def same_wire(m, a, b, v1=False):
    """a and b are the same values once on the wire (NaNs compared by bits)."""
    pa, pb = m.pack(a), m.pack(b)
    if v1:
        pa, pb = pa[:m.min_len], pb[:m.min_len]
    return pa == pb


def wire_values(m, values, v1=False):
    return m.unpack(m.pack(values), v1)


# ---- (a) vigil-mav encode -> mavpy ------------------------------------------------
def check_encode():
    frames = truncated = 0
    ts = 10**9
    for m in mavpy.TABLE:
        for values in value_sets(m):
            sysid, comp, seq = rng.randint(0, 255), rng.randint(0, 255), rng.randint(0, 255)
            link = rng.randint(0, 255)
            ts += rng.randint(1, 10**6)
            # a field whose wire bytes are all zero may be left out
            fargs = [f.name.encode() + b"=" + arg(f, values[f.name]) for f in m.fields
                     if m.pack({f.name: values[f.name]}) != m.pack({}) or rng.random() < 0.5]
            hdr = ["--sys", str(sysid), "--comp", str(comp), "--seq", str(seq)]
            for kind in ("v2", "signed", "v1"):
                opts = list(hdr)
                kw = dict(sysid=sysid, comp=comp, seq=seq)
                if kind == "v1":
                    opts.append("--v1")
                    kw["v1"] = True
                if kind == "signed":
                    opts += ["--key", KEY.hex(), "--link", str(link), "--timestamp", str(ts)]
                    kw.update(key=KEY, link=link, timestamp=ts)
                rc, out, err = run(["encode"] + opts + [m.name] + fargs)
                frames += 1
                what = "vigil-mav encode %s %s" % (kind, m.name)
                if rc != 0:
                    fail(what, "exit %d: %s (args %r)" % (rc, err.decode(errors="replace").splitlines()[:1], fargs))
                    continue
                want = mavpy.encode(m.name, values, **kw)
                if out != want:
                    fail(what, "frame %s, mavpy builds %s" % (out.hex(), want.hex()))
                got = mavpy.decode(out, KEY if kind == "signed" else None)
                if len(got) != 1 or not isinstance(got[0], dict):
                    fail(what, "mavpy decodes %r" % (got,))
                    continue
                g = got[0]
                if (g["name"], g["sys"], g["comp"], g["seq"], g["v1"]) != (m.name, sysid, comp, seq, kind == "v1") \
                        or not same_wire(m, g["values"], values, kind == "v1") \
                        or (kind == "signed" and (g["link"], g["timestamp"]) != (link, ts)):
                    fail(what, "mavpy decodes %r, given %r" % (g, values))
                if kind != "v1" and g["len"] < m.max_len:
                    truncated += 1
                if kind == "signed" and mavpy.decode(out, OTHER) != [("!", "bad-signature")]:
                    fail(what, "mavpy accepts the frame under another key")
    # the signature's extremes: link 255, the largest 48-bit timestamp
    ts = 2**48 - 1
    rc, out, _ = run(["encode", "--key", KEY.hex(), "--link", "255", "--timestamp", str(ts),
                      "HEARTBEAT", "type=6"])
    frames += 1
    got = mavpy.decode(out, KEY)
    if rc != 0 or out != mavpy.encode("HEARTBEAT", {"type": 6}, key=KEY, link=255, timestamp=ts) \
            or len(got) != 1 or got[0].get("timestamp") != ts:
        fail("vigil-mav encode signed", "link 255, timestamp 2^48-1: exit %d, %s" % (rc, out.hex()))
    return frames, truncated


# ---- (b) mavpy encode -> vigil-mav decode ---------------------------------------
def decode_stream(frames, key=None):
    """vigil-mav decode of the frames' bytes in one stream: its lines."""
    opts = ["--key", key.hex()] if key else []
    rc, out, err = run(["decode"] + opts, b"".join(frames))
    if rc != 0:
        fail("vigil-mav decode", "exit %d: %s" % (rc, err.decode(errors="replace").splitlines()[:1]))
    return out.decode("ascii", errors="replace").splitlines()


def check_decode():
    streams = {"v2": [], "full": [], "long": [], "v1": [], "signed": []}
    want = {k: [] for k in streams}
    ts = 5 * 10**11
    # a few signing streams (system, component, link): vigil-mav decode
    # keeps a table of 256
    pool = [(rng.randint(0, 255), rng.randint(0, 255), rng.randint(0, 255)) for _ in range(16)]
    for m in mavpy.TABLE:
        for values in value_sets(m):
            sysid, comp, link = rng.choice(pool)
            seq = rng.randint(0, 255)
            kw = dict(sysid=sysid, comp=comp, seq=seq)
            # text after its NUL: not printed
            tv = dict(values)
            for f in m.fields:
                if f.ctype == "char" and 0 < len(tv[f.name]) < f.count - 2:
                    tv[f.name] = tv[f.name] + b"\0x\0"
            line2 = mavpy.line(m.name, sysid, comp, seq, wire_values(m, tv))
            line1 = mavpy.line(m.name, sysid, comp, seq, wire_values(m, tv, True))
            full = m.pack(tv)
            ts += rng.randint(1, MINUTE)
            streams["v2"].append(mavpy.encode(m.name, tv, **kw))
            streams["full"].append(mavpy.encode(m.name, payload=full, **kw))
            # a sender with a later definition: bytes past the last extension
            extra = bytes(rng.randint(0, 255) for _ in range(rng.randint(1, 255 - m.max_len)))
            streams["long"].append(mavpy.encode(m.name, payload=full + extra, **kw))
            streams["v1"].append(mavpy.encode(m.name, tv, v1=True, **kw))
            streams["signed"].append(mavpy.encode(m.name, tv, key=KEY, link=link, timestamp=ts, **kw))
            for k in ("v2", "full", "long", "signed"):
                want[k].append(line2)
            want["v1"].append(line1)
    n = 0
    for k, frames in streams.items():
        got = decode_stream(frames, KEY if k == "signed" else None)
        n += len(frames)
        if len(got) != len(want[k]):
            fail("vigil-mav decode " + k, "%d lines for %d frames" % (len(got), len(frames)))
        for g, w in zip(got, want[k]):
            if g != w:
                fail("vigil-mav decode " + k, "printed\n      %s\n    mavpy predicts\n      %s" % (g, w))
    short = sum(1 for f in streams["v2"] if f[1] < mavpy.BY_ID[f[7]].max_len)
    return n, short


# ---- refusals -----------------------------------------------------------------
def check_refusals():
    """Each case: frames, the key for decode, the lines expected. A valid
    frame follows each spoiled one, then 280 zero bytes, so that whatever
    a start byte inside a refused frame claims has arrived. The parser
    rescans the bytes of a refused frame: when one holds a start byte
    after its first, the refusals of those header-like runs, or UNKNOWN
    lines for those of an id not in the table (whose CRC cannot be
    checked), may come between the lines expected and the last one."""
    cases = []
    good = mavpy.encode("HEARTBEAT", {"type": 2, "custom_mode": 7}, seq=99)
    good_line = mavpy.line("HEARTBEAT", 1, 1, 99, {"type": 2, "custom_mode": 7})
    sgood = mavpy.encode("HEARTBEAT", {"type": 2, "custom_mode": 7}, seq=99, key=KEY,
                         link=9, timestamp=2 * 10**11)
    for m in mavpy.TABLE:
        vals = {f.name: value(f, 2) for f in m.fields}  # fixed values, no text
        vals.update({f.name: b"ok" for f in m.fields if f.ctype == "char"})
        for v1 in (False, True):
            cases.append(("bad-crc %s%s" % (m.name, " v1" if v1 else ""),
                          [mavpy.encode(m.name, vals, v1=v1, bad_crc=True), good], None,
                          ["! bad-crc", good_line]))
        ts = 10**11 + m.id
        cases.append(("bad-signature (tag) " + m.name,
                      [mavpy.encode(m.name, vals, key=KEY, timestamp=ts, bad_tag=True), sgood], KEY,
                      ["! bad-signature", good_line]))
        cases.append(("bad-signature (another key) " + m.name,
                      [mavpy.encode(m.name, vals, key=OTHER, timestamp=ts), sgood], KEY,
                      ["! bad-signature", good_line]))
        for flag in (0x02, 0x04, 0x80):
            cases.append(("bad-incompat-flags 0x%02x %s" % (flag, m.name),
                          [mavpy.encode(m.name, vals, incompat=flag), good], None,
                          ["! bad-incompat-flags", good_line]))
        cases.append(("unsigned " + m.name, [mavpy.encode(m.name, vals), sgood], KEY,
                      ["! unsigned", good_line]))
        cases.append(("unsigned v1 " + m.name, [mavpy.encode(m.name, vals, v1=True), sgood], KEY,
                      ["! unsigned", good_line]))
        s = mavpy.encode(m.name, vals, key=KEY, timestamp=ts, link=3)
        line = mavpy.line(m.name, 1, 1, 0, wire_values(m, vals))
        cases.append(("replay " + m.name, [s, s, sgood], KEY, [line, "! replay", good_line]))
        late = mavpy.encode(m.name, vals, key=KEY, timestamp=ts - MINUTE - 1, link=4)
        at = mavpy.encode(m.name, vals, key=KEY, timestamp=ts - MINUTE, link=5)
        cases.append(("old-timestamp " + m.name, [s, late, at], KEY,
                      [line, "! old-timestamp", line]))
        cases.append(("too-short (empty MAVLink 2) " + m.name,
                      [mavpy.encode(m.name, payload=b""), good], None, ["! too-short", good_line]))
        full = m.pack(vals)
        cases.append(("too-short (MAVLink 1) " + m.name,
                      [mavpy.encode(m.name, payload=full[:m.min_len - 1], v1=True), good], None,
                      ["! too-short", good_line]))
        cases.append(("too-long (MAVLink 1) " + m.name,
                      [mavpy.encode(m.name, payload=full[:m.min_len] + b"\1", v1=True), good], None,
                      ["! too-long", good_line]))
    for msgid in (1, 257, 0x123456):
        u = mavpy.encode(str(msgid), payload=b"\1\2\3", seq=5, sysid=6, comp=7)
        cases.append(("unknown id %d" % msgid, [u, good], None,
                      ["%d UNKNOWN sys=6 comp=7 seq=5 len=3" % msgid, good_line]))
    for what, frames, key, want in cases:
        got = decode_stream(frames + [bytes(280)], key)
        loose = any(b in (0xFD, 0xFE) for f in frames for b in f[1:])
        k = len(want) - 1
        if loose and got[:k] == want[:k] and got[-1:] == want[-1:] and \
                all(g.startswith("! ") or " UNKNOWN " in g for g in got[k:-1]):
            got = want
        if got != want:
            fail("refusal", "%s: vigil-mav printed %r, want %r" % (what, got, want))
    return len(cases)


a_frames, a_trunc = check_encode()
ok_a = not any(k.startswith("vigil-mav encode") for k in counts)
b_frames, b_trunc = check_decode()
ok_b = not any(k.startswith("vigil-mav decode") for k in counts)
n_ref = check_refusals()
ok_r = "refusal" not in counts
for f in fails:
    print("  FAIL: " + f)
for k, c in sorted(counts.items()):
    if c > 5:
        print("  FAIL: %s: %d more" % (k, c - 5))
if ok_a:
    print("  ok: (a) %d vigil-mav frames (MAVLink 2, signed, MAVLink 1; %d of the MAVLink 2 ones "
          "truncated) are byte for byte mavpy's and decode to the values given" % (a_frames, a_trunc))
if ok_b:
    print("  ok: (b) %d mavpy frames (truncated, %d of them short of max_len; untruncated; longer "
          "than the message; MAVLink 1; signed) print the lines mavpy predicts" % (b_frames, b_trunc))
if ok_r:
    print("  ok: %d spoiled mavpy frames print their refusal word, and the valid frame after "
          "each is read" % n_ref)
sys.exit(1 if fails else 0)
