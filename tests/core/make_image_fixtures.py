#!/usr/bin/env python3
"""Writes tests/core/image_fixtures.hpp: PNG files encoded here by hand (zlib and CRC-32 from
Python's standard library, every chunk spelled out per the PNG specification), and JPEG files
from oiiotool, each with the pixels it stores. The codec tests decode them with Tessera's
readers, so the expected values come from this independent encoder, not from Tessera.

Run from the repository root: python3 tests/core/make_image_fixtures.py
"""
import os, struct, subprocess, tempfile, zlib

def chunk(kind, data):
    return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data))

def png(w, h, depth, ctype, scanlines, extra=b'', interlace=0):
    ihdr = struct.pack('>IIBBBBB', w, h, depth, ctype, 0, 0, interlace)
    return (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + extra +
            chunk(b'IDAT', zlib.compress(b''.join(scanlines))) + chunk(b'IEND', b''))

def unfiltered(rows):
    return [b'\x00' + bytes(r) for r in rows]

def sub_filtered(rows, bpp):  # filter type 1: each byte minus the one bpp to its left
    return [b'\x01' + bytes((r[i] - (r[i - bpp] if i >= bpp else 0)) & 255 for i in range(len(r)))
            for r in rows]

fixtures = []  # (name, file bytes, width, height, bits, expected RGBA values)

# 8-bit RGBA, Sub filter.
px = [[(10, 20, 30, 255), (200, 100, 0, 128), (255, 255, 255, 0)],
      [(0, 0, 0, 255), (1, 2, 3, 4), (250, 128, 64, 32)]]
rows = [[c for p in r for c in p] for r in px]
fixtures.append(('kPngRgba8', png(3, 2, 8, 6, sub_filtered(rows, 4)), 3, 2, 8,
                 [c for r in px for p in r for c in p]))

# 16-bit RGB (no alpha: opaque), big-endian samples.
v16 = [[(0, 128, 129), (65535, 257, 32896)], [(4660, 43981, 65280), (1, 65534, 32767)]]
rows = [[b for p in r for c in p for b in struct.pack('>H', c)] for r in v16]
f16 = png(2, 2, 16, 2, unfiltered(rows))
fixtures.append(('kPngRgb16', f16, 2, 2, 16, [x for r in v16 for p in r for x in (*p, 65535)]))
# The same file at 8 bits: each value v / 257 rounded to nearest.
fixtures.append(('kPngRgb16As8', f16, 2, 2, 8,
                 [x for r in v16 for p in r for x in (*[(c * 2 + 257) // 514 for c in p], 255)]))

# 8-bit palette with a tRNS chunk (entry 2 has no alpha: opaque).
pal = [(255, 0, 0), (0, 255, 0), (0, 0, 255)]
alpha = [0, 128]
idx = [[0, 1], [2, 1]]
extra = chunk(b'PLTE', bytes(c for p in pal for c in p)) + chunk(b'tRNS', bytes(alpha))
fixtures.append(('kPngPalette', png(2, 2, 8, 3, unfiltered(idx), extra), 2, 2, 8,
                 [x for r in idx for i in r for x in (*pal[i], alpha[i] if i < len(alpha) else 255)]))

# 2-bit grey: 0..3 widen to 0, 85, 170, 255.
fixtures.append(('kPngGrey2', png(4, 1, 2, 0, [b'\x00' + bytes([0b00011011])]), 4, 1, 8,
                 [x for g in (0, 85, 170, 255) for x in (g, g, g, 255)]))

# 8-bit grey + alpha.
ga = [(7, 200), (99, 0)]
fixtures.append(('kPngGreyAlpha', png(2, 1, 8, 4, unfiltered([[c for p in ga for c in p]])), 2, 1,
                 8, [x for g, a in ga for x in (g, g, g, a)]))

# 8-bit RGB, Adam7 interlaced: seven passes, each its own filtered sub-image.
W = H = 9
pix = lambda x, y: (x * 20, y * 25, (x + y) * 10)
passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
          (0, 1, 1, 2)]
lines = []
for x0, y0, dx, dy in passes:
    xs, ys = range(x0, W, dx), range(y0, H, dy)
    if len(xs) and len(ys):
        lines += unfiltered([[c for x in xs for c in pix(x, y)] for y in ys])
fixtures.append(('kPngAdam7', png(W, H, 8, 2, lines, interlace=1), W, H, 8,
                 [c for y in range(H) for x in range(W) for c in (*pix(x, y), 255)]))

# Files that must be refused.
bad = {
    'kPngTruncated': fixtures[0][1][:60],
    'kPngHuge': png(20000, 1, 8, 0, [b'\x00' * 20001]),
}
corrupt = bytearray(fixtures[0][1])
corrupt[30] ^= 0x40  # IHDR's CRC (bytes 29-32) no longer matches
bad['kPngBadCrc'] = bytes(corrupt)
corrupt = bytearray(fixtures[0][1])
corrupt[-20] ^= 0x40  # the zlib stream's Adler-32 (the IDAT data's last 4 bytes)
bad['kPngBadData'] = bytes(corrupt)

# JPEG from oiiotool: four 8x8 blocks of one colour each (4:4:4, so each block is one MCU),
# baseline at quality 100 and progressive at 95, and a greyscale one.
jpegs = {}
with tempfile.TemporaryDirectory() as tmp:
    q = os.path.join(tmp, 'q.ppm')
    cols = [(200, 30, 40), (20, 180, 60), (40, 60, 220), (250, 250, 10)]
    with open(q, 'wb') as f:
        f.write(b'P6 16 16 255\n' + bytes(c for y in range(16) for x in range(16)
                                          for c in cols[(y // 8) * 2 + x // 8]))
    g = os.path.join(tmp, 'g.pgm')
    greys = [16, 96, 160, 235]
    with open(g, 'wb') as f:
        f.write(b'P5 16 16 255\n' + bytes(greys[(y // 8) * 2 + x // 8] for y in range(16)
                                          for x in range(16)))
    for name, src, args in [('kJpegBaseline', q, ['--compression', 'jpeg:100']),
                            ('kJpegProgressive', q, ['--attrib', 'jpeg:progressive', '1',
                                                     '--compression', 'jpeg:95']),
                            ('kJpegGrey', g, ['--compression', 'jpeg:100'])]:
        out = name + '.jpg'  # relative names, and no command line in the metadata: reproducible
        subprocess.run(['oiiotool', '--nosoftwareattrib', os.path.basename(src), '--attrib',
                        'jpeg:subsampling', '4:4:4', *args, '-o', out], check=True, cwd=tmp)
        jpegs[name] = open(os.path.join(tmp, out), 'rb').read()

def array(name, data, kind='uint8_t'):
    body = ', '.join(str(b) for b in data)
    return f'inline constexpr {kind} {name}[] = {{{body}}};\n'

with open('tests/core/image_fixtures.hpp', 'w') as f:
    f.write('// Generated by tests/core/make_image_fixtures.py (do not edit): image files from an\n'
            '// independent encoder and the pixels they hold.\n#pragma once\n// clang-format off\n#include <cstdint>\n\n'
            'namespace fixtures {\n')
    for name, data, w, h, bits, want in fixtures:
        f.write(f'// {w}x{h}, expected RGBA at {bits} bits\n')
        f.write(array(name + 'File', data))
        f.write(array(name + 'Pixels', want, 'uint16_t'))
    for name, data in bad.items():
        f.write(array(name, data))
    f.write('// 16x16: blocks (200,30,40) (20,180,60) / (40,60,220) (250,250,10); grey 16 96 / 160 235\n')
    for name, data in jpegs.items():
        f.write(array(name, data))
    f.write('// clang-format on\n} // namespace fixtures\n')
