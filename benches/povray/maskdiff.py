#!/usr/bin/env python3
"""Counts the pixels where two hit masks (PNG, white = hit) disagree.

Usage: maskdiff.py A.png B.png [DIFF.png]
Prints the count; with DIFF.png also writes a picture of the differences
(red: only A hits, green: only B hits, grey: both). Pure Python (zlib), so
the race needs no imaging package.
"""
import struct
import sys
import zlib


def read_png(path):
    """(width, height, rows of 0/1 hit flags): a pixel is a hit if its
    brightest channel is >= 128."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, hdr = 8, [], None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            hdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    w, h, depth, ctype, _, _, interlace = hdr
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(ctype)
    if channels is None or depth not in (8, 16) or interlace:
        raise SystemExit(f"{path}: unsupported PNG (type {ctype}, depth {depth}, interlace {interlace})")
    bpp = channels * depth // 8
    color = 3 if channels >= 3 else 1
    raw = zlib.decompress(b"".join(idat))
    stride = w * bpp
    prev = bytearray(stride)
    rows = []
    for y in range(h):
        base = y * (stride + 1)
        ft = raw[base]
        line = bytearray(raw[base + 1:base + 1 + stride])
        if ft == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif ft == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif ft == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif ft == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        prev = line
        step = depth // 8
        rows.append(bytes(
            1 if max(line[x * bpp + c * step] for c in range(color)) >= 128 else 0
            for x in range(w)))
    return w, h, rows


def write_png(path, w, h, pixels):
    raw = b"".join(b"\x00" + bytes(r) for r in pixels)
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def main():
    if len(sys.argv) not in (3, 4):
        raise SystemExit(__doc__)
    wa, ha, a = read_png(sys.argv[1])
    wb, hb, b = read_png(sys.argv[2])
    if (wa, ha) != (wb, hb):
        raise SystemExit(f"sizes differ: {wa}x{ha} and {wb}x{hb}")
    diff = sum(x != y for ra, rb in zip(a, b) for x, y in zip(ra, rb))
    print(diff)
    if len(sys.argv) == 4:
        colors = {(0, 0): (0, 0, 0), (1, 1): (90, 90, 90), (1, 0): (255, 40, 40), (0, 1): (40, 255, 40)}
        out = []
        for ra, rb in zip(a, b):
            row = []
            for x, y in zip(ra, rb):
                row.extend(colors[(x, y)])
            out.append(row)
        write_png(sys.argv[3], wa, ha, out)


if __name__ == "__main__":
    main()
