#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes tests/support/mav_vectors.h: known-answer MAVLink frames for every
message of include/vigil/mavlink.h, computed here from the XML definitions
alone (Python's struct packing, its own CRC-16/MCRF4XX, hashlib's SHA-256),
so that tests/core/test_mavlink.c checks the C codec against a second
implementation of the same facts rather than against itself.

    tools/scripts/mav-vectors.py MAVLINK_CHECKOUT > tests/support/mav_vectors.h

MAVLINK_CHECKOUT is a checkout of github.com/mavlink/mavlink; the messages
are read from message_definitions/v1.0/common.xml and the files it
includes. Field values follow the formula of value() below, which the C
test repeats (fill_pattern in test_mavlink.c).
"""
import hashlib
import os
import re
import struct
import sys
import xml.etree.ElementTree as ET

IDS = [0, 2, 32, 33, 39, 40, 43, 44, 45, 47, 51, 73, 76, 77, 84, 85, 242, 245, 253]
FMT = {'uint8_t': 'B', 'int8_t': 'b', 'char': 'B', 'uint16_t': 'H', 'int16_t': 'h',
       'uint32_t': 'I', 'int32_t': 'i', 'float': 'f', 'uint64_t': 'Q', 'int64_t': 'q'}
KEY = bytes(range(32))
LINK = 7


def load(path, seen, out):
    if path in seen:
        return
    seen.add(path)
    root = ET.parse(path).getroot()
    for inc in root.findall('include'):
        load(os.path.join(os.path.dirname(path), inc.text.strip()), seen, out)
    for m in root.iter('message'):
        fields, ext = [], False
        for c in m:
            if c.tag == 'extensions':
                ext = True
            elif c.tag == 'field':
                t = c.get('type').replace('_mavlink_version', '')
                a = re.match(r'(\w+)\[(\d+)\]$', t)
                n = int(a.group(2)) if a else 0
                fields.append((a.group(1) if a else t, c.get('name'), n, ext))
        out[int(m.get('id'))] = (m.get('name'), fields)


def crc16(data, crc=0xFFFF):
    for b in data:
        t = (b ^ crc) & 0xFF
        t = (t ^ (t << 4)) & 0xFF
        crc = ((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4)) & 0xFFFF
    return crc


def wire_order(fields):
    base = [f for f in fields if not f[3]]
    return sorted(base, key=lambda f: -struct.calcsize(FMT[f[0]])) + [f for f in fields if f[3]]


def crc_extra(name, fields):
    s = (name + ' ').encode()
    for t, n, cnt, ext in wire_order(fields):
        if ext:
            continue
        s += (t + ' ' + n + ' ').encode() + (bytes([cnt]) if cnt else b'')
    c = crc16(s)
    return (c & 0xFF) ^ (c >> 8)


def value(msgid, i, k, t):
    """Element k of field i (definition order) of message msgid."""
    if t == 'float':
        v = float(msgid + i) + 0.5 * (k + 1)
        return -v if i % 2 else v
    if t == 'char':
        return ord('a') + (i + k) % 26
    bits = 8 * struct.calcsize(FMT[t])
    v = (msgid * 31 + i * 7 + k * 3 + 1) * 0x01010101 & ((1 << bits) - 1)
    if t.startswith('int'):
        v &= (1 << (bits - 1)) - 1
        return -v if i % 2 else v
    return v


def payload(msgid, fields, with_ext):
    idx = {f[1]: i for i, f in enumerate(fields)}
    out = b''
    for t, n, cnt, ext in wire_order(fields):
        if ext and not with_ext:
            continue
        i = idx[n]
        for k in range(max(cnt, 1)):
            out += struct.pack('<' + FMT[t], value(msgid, i, k, t))
    return out


def frame(msgid, extra, pl, v1, seq, signed):
    if v1:
        body = bytes([len(pl), seq, 1, 1, msgid]) + pl
        c = crc16(bytes([extra]), crc16(body))
        return b'\xfe' + body + struct.pack('<H', c)
    while len(pl) > 1 and pl[-1] == 0:
        pl = pl[:-1]
    body = bytes([len(pl), 1 if signed else 0, 0, seq, 1, 1]) + struct.pack('<I', msgid)[:3] + pl
    c = crc16(bytes([extra]), crc16(body))
    f = b'\xfd' + body + struct.pack('<H', c)
    if signed:
        ts = 1000000 + msgid
        f += bytes([LINK]) + struct.pack('<Q', ts)[:6]
        f += hashlib.sha256(KEY + f).digest()[:6]
    return f


def c_bytes(b):
    rows = [', '.join('0x%02x' % x for x in b[i:i + 12]) for i in range(0, len(b), 12)]
    return '\n    ' + ',\n    '.join(rows) + '\n'


def main():
    msgs = {}
    load(os.path.join(sys.argv[1], 'message_definitions', 'v1.0', 'common.xml'), set(), msgs)
    print('/* SPDX-License-Identifier: BSD-3-Clause */')
    print('/* Written by tools/scripts/mav-vectors.py from the mavlink/mavlink')
    print(' * definitions: for each message, the MAVLink 2 frame, the same frame')
    print(' * signed (key 0x00..0x1f, link %d, timestamp 1000000 + id) and the' % LINK)
    print(' * MAVLink 1 frame of the fill_pattern values, sys 1, comp 1, seq = index. */')
    print('#ifndef VIGIL_MAV_VECTORS_H')
    print('#define VIGIL_MAV_VECTORS_H')
    print('#include <stdint.h>')
    print('struct mav_vector { uint32_t id; uint8_t crc_extra; uint16_t n2, ns, n1;')
    print('                    const uint8_t *v2, *sig, *v1; };')
    rows = []
    for seq, i in enumerate(IDS):
        name, fields = msgs[i]
        extra = crc_extra(name, fields)
        f2 = frame(i, extra, payload(i, fields, True), False, seq, False)
        fs = frame(i, extra, payload(i, fields, True), False, seq, True)
        f1 = frame(i, extra, payload(i, fields, False), True, seq, False)
        low = name.lower()
        for tag, f in (('v2', f2), ('sig', fs), ('v1', f1)):
            print('static const uint8_t mv_%s_%s[%d] = {%s};' % (low, tag, len(f), c_bytes(f)))
        rows.append('    {%d, %d, %d, %d, %d, mv_%s_v2, mv_%s_sig, mv_%s_v1},' %
                    (i, extra, len(f2), len(fs), len(f1), low, low, low))
    print('static const struct mav_vector mav_vectors[%d] = {' % len(rows))
    print('\n'.join(rows))
    print('};')
    print('#endif')


if __name__ == '__main__':
    main()
