"""Reads 8-bit PNG files (what Qt writes: grey, RGB, RGBA, palette; not interlaced) with
the standard library only, for the tests that check pictures are not blank."""
import struct
import zlib


def read_png(path):
    """Returns (width, height, rows): rows[y][x] is the luminance in 0..1."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG" % path)
    pos, idat, palette = 8, [], None
    width = height = depth = ctype = interlace = None
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
        elif kind == b"PLTE":
            palette = [tuple(body[i:i + 3]) for i in range(0, len(body), 3)]
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    if depth != 8 or interlace != 0 or ctype not in (0, 2, 3, 4, 6):
        raise ValueError("%s: unsupported PNG (depth %s, colour type %s, interlace %s)" % (path, depth, ctype, interlace))
    bpp = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[ctype]
    raw = zlib.decompress(b"".join(idat))
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        filt = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):  # undo the row filter (PNG spec, section 9)
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if filt == 1:
                line[i] = (line[i] + a) & 255
            elif filt == 2:
                line[i] = (line[i] + b) & 255
            elif filt == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif filt == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        prev = line
        lum = []
        for x in range(width):
            px = line[x * bpp:(x + 1) * bpp]
            if ctype == 3:
                px = palette[px[0]]
            if ctype in (0, 4):
                lum.append(px[0] / 255.0)
            else:
                lum.append((0.3 * px[0] + 0.59 * px[1] + 0.11 * px[2]) / 255.0)
        rows.append(lum)
    return width, height, rows


def luminance_variance(rows, step=3):
    """The variance of the luminance over a grid of every step-th pixel (as TestMSSView does)."""
    vals = [v for row in rows[::step] for v in row[::step]]
    mean = sum(vals) / len(vals)
    return sum((v - mean) ** 2 for v in vals) / len(vals)
