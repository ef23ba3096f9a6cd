#!/usr/bin/env python3
# fbx_add_sentinels.py IN.fbx OUT.fbx: writes IN, a binary FBX 7.5 from assimp 5.2's writer,
# with the 25 zero bytes that must close every record's list of children (the "nested block
# sentinel"). Assimp 5.2.5 writes none (FBXExportNode.cpp passes its all-zero NULL_RECORD
# array to PutString as a C string, which is empty; fixed in assimp 5.3.0), so neither Blender
# nor assimp itself can read its binary FBX. Everything else stays as assimp wrote it; only
# the records' end offsets move. Used by assimp_fbx_check.sh to see what Blender makes of the
# rest of the file.
import struct
import sys

SENTINEL = b"\0" * 25  # FBX 7.5: three uint64 (end offset, property count, length) and a byte


def parse(data, pos, end):
    """Records from pos up to end (or a null record); each (head, name, props, children)."""
    records = []
    while pos < end:
        end_offset, count, length = struct.unpack_from("<QQQ", data, pos)
        if end_offset == 0:  # the null record that closes the top level
            break
        name_length = data[pos + 24]
        name = data[pos + 25:pos + 25 + name_length]
        props_start = pos + 25 + name_length
        props = data[props_start:props_start + length]
        children_end = end_offset
        if data[end_offset - 25:end_offset] == SENTINEL and end_offset - 25 >= props_start + length:
            children_end = end_offset - 25  # already closed (a fixed writer)
        children = parse(data, props_start + length, children_end)
        records.append((count, name, props, children))
        pos = end_offset
    return records


def write(records, start):
    out = bytearray()
    for count, name, props, children in records:
        head = start + len(out)
        body = bytes([len(name)]) + name + props
        inner = write(children, head + 24 + len(body)) + (SENTINEL if children else b"")
        end = head + 24 + len(body) + len(inner)
        out += struct.pack("<QQQ", end, count, len(props)) + body + inner
    return bytes(out)


def main():
    data = open(sys.argv[1], "rb").read()
    if not data.startswith(b"Kaydara FBX Binary  \0"):
        raise SystemExit(f"{sys.argv[1]}: not a binary FBX")
    version = struct.unpack_from("<I", data, 23)[0]
    if version < 7500:
        raise SystemExit(f"{sys.argv[1]}: FBX {version}; only 7500 and later (64-bit records)")
    # The top level runs to the footer's null record.
    footer = data.rfind(SENTINEL + b"\xfa\xbc\xab\x09")  # the null record, then the footer id
    if footer < 0:
        footer = len(data)
    records = parse(data, 27, footer)
    body = write(records, 27)
    # The footer: the null record, a 16-byte id, zeros to the next multiple of 16 (re-padded
    # for the new length), then the rest as written.
    head = data[footer:footer + 25 + 16]
    old_pad = 16 - (footer + 25 + 16) % 16
    new_pad = 16 - (27 + len(body) + 25 + 16) % 16
    rest = head + b"\0" * new_pad + data[footer + 25 + 16 + old_pad:]
    open(sys.argv[2], "wb").write(data[:27] + body + rest)
    print(f"{sys.argv[2]}: {len(records)} top-level records, sentinels added")


main()
