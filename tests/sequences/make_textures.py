#!/usr/bin/python3
"""Writes procedural texture images for fw_synth --texture, unlike fw_synth's own
ground and facades, so a fixture can show the system a look it was not
developed on (issue #18: another renderer's textures).

  make_textures.py OUT_DIR [SEED]

writes OUT_DIR/orchard.png (rows of dark tree crowns on pale soil),
OUT_DIR/blocks.png (a town seen from above: roofs, streets, courtyards) and
OUT_DIR/mottled.png (low-contrast blotches with little fine detail).
Plain numpy and zlib, no imaging library: the fixtures need nothing the build
does not already install.
"""

import os
import struct
import sys
import zlib

import numpy as np

SIZE = 512  # Pixels per side of every texture.


def write_png(path, rgb):
    """Writes an HxWx3 uint8 array as an 8-bit RGB PNG."""
    height, width, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(height))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6)) +
                  chunk(b"IEND", b""))


def smooth_noise(rng, cells):
    """Value noise in [-1, 1] on a SIZE x SIZE grid from a cells x cells lattice (bilinear)."""
    lattice = rng.uniform(-1, 1, (cells + 1, cells + 1))
    u = np.linspace(0, cells, SIZE, endpoint=False)
    i = u.astype(int)
    f = u - i
    f = f * f * (3 - 2 * f)
    rows = lattice[i][:, i] * (1 - f)[None, :] + lattice[i][:, i + 1] * f[None, :]
    rows_next = lattice[i + 1][:, i] * (1 - f)[None, :] + lattice[i + 1][:, i + 1] * f[None, :]
    return rows * (1 - f)[:, None] + rows_next * f[:, None]


def orchard(rng):
    soil = np.array([196, 178, 140], float)
    image = soil + 18 * smooth_noise(rng, 6)[..., None] + rng.normal(0, 4, (SIZE, SIZE, 1))
    yy, xx = np.mgrid[0:SIZE, 0:SIZE]
    spacing = 26
    for row in range(SIZE // spacing + 1):
        for col in range(SIZE // spacing + 1):
            cy = row * spacing + rng.uniform(-5, 5)
            cx = col * spacing + (spacing / 2) * (row % 2) + rng.uniform(-5, 5)
            radius = rng.uniform(6, 10)
            crown = (yy - cy) ** 2 + (xx - cx) ** 2 < radius ** 2
            image[crown] = np.array([50, 85, 40]) * rng.uniform(0.8, 1.2)
    return image


def blocks(rng):
    image = np.empty((SIZE, SIZE, 3))
    image[:] = (92, 92, 96)  # Asphalt.
    y = 0
    while y < SIZE:
        block_h = int(rng.uniform(50, 110))
        x = 0
        while x < SIZE:
            block_w = int(rng.uniform(40, 120))
            roof = rng.choice([(160, 70, 55), (120, 120, 125), (200, 195, 180), (80, 60, 50)])
            y0, x0 = y + 6, x + 6
            image[y0:y + block_h - 6, x0:x + block_w - 6] = np.array(roof) * rng.uniform(0.85, 1.15)
            if block_w > 60 and block_h > 60:  # A courtyard.
                image[y0 + 18:y + block_h - 24, x0 + 18:x + block_w - 24] = (70, 120, 60)
            x += block_w
        y += block_h
    return image + rng.normal(0, 3, (SIZE, SIZE, 1))


def mottled(rng):
    base = np.array([120, 135, 100], float)
    return (base + 30 * smooth_noise(rng, 12)[..., None] + 14 * smooth_noise(rng, 40)[..., None] +
            rng.normal(0, 2, (SIZE, SIZE, 1)))


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    out = sys.argv[1]
    seed = int(sys.argv[2]) if len(sys.argv) == 3 else 7
    os.makedirs(out, exist_ok=True)
    rng = np.random.default_rng(seed)
    for name, make in (("orchard", orchard), ("blocks", blocks), ("mottled", mottled)):
        write_png(os.path.join(out, name + ".png"), np.clip(make(rng), 0, 255).astype(np.uint8))


if __name__ == "__main__":
    main()
