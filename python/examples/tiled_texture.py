"""A non-repeating noise texture from a small Wang map, shown with matplotlib.

    python examples/tiled_texture.py                 # opens a window
    python examples/tiled_texture.py --out tex.png   # writes a picture instead

Left: the Wang map, all 16 tiles of two edge colors in Wei's layout (512 x 512 pixels).
Middle: 16 x 8 tiles of the infinite plane laid from that map by a hash, never repeating, with
each tile's edge colors drawn along its edges. Right: the same noise as an ordinary periodic
texture of the map's size, tiled the same way: its repetition is plain to see.
"""

from __future__ import annotations

import argparse

import numpy as np

import wangnoise

NOISE = dict(fractal="fbm", octaves=4, cell_size=32, seed=7)
TILES = (16, 8)


def make_textures():
    """The map, the plane laid from it, its tiles' edge colors, and a periodic texture."""
    tiles, meta = wangnoise.generate("perlin", **NOISE)  # 512 x 512 map, 128 px tiles
    plane = wangnoise.plane(tiles, meta, tiles=TILES, mapping="md5")
    edges = wangnoise.tile_edges(meta, tiles=TILES, mapping="md5")
    periodic = wangnoise.render("perlin", (512, 512), addressing="periodic:512", **NOISE)
    periodic = np.tile(periodic, (TILES[1] // 4, TILES[0] // 4))
    return tiles, meta, plane, edges, periodic


def edge_overlay(edges: np.ndarray, tile: int, strip: int = 3) -> np.ndarray:
    """An RGBA image with each tile's W, E, N, S colors as strips inside its edges."""
    palette = np.array([[0.9, 0.3, 0.15, 0.6], [0.15, 0.65, 0.9, 0.6]])
    th, tw, _ = edges.shape
    out = np.zeros((th * tile, tw * tile, 4))
    for ty in range(th):
        for tx in range(tw):
            w, e, n, s = edges[ty, tx]
            y0, x0 = ty * tile, tx * tile
            out[y0 : y0 + tile, x0 : x0 + strip] = palette[w]
            out[y0 : y0 + tile, x0 + tile - strip : x0 + tile] = palette[e]
            out[y0 : y0 + strip, x0 : x0 + tile] = palette[n]
            out[y0 + tile - strip : y0 + tile, x0 : x0 + tile] = palette[s]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", help="write the figure to this file instead of showing it")
    args = ap.parse_args()

    import matplotlib

    if args.out:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tiles, meta, plane, edges, periodic = make_textures()
    fig, ax = plt.subplots(1, 3, figsize=(18, 4.6), gridspec_kw=dict(width_ratios=[1, 4, 4]))
    lo, hi = meta["value"]["min"], meta["value"]["max"]
    ax[0].imshow(tiles, cmap="gray", vmin=lo, vmax=hi)
    for k in range(1, 4):
        ax[0].axhline(k * 128 - 0.5, color="w", lw=0.6)
        ax[0].axvline(k * 128 - 0.5, color="w", lw=0.6)
    ax[0].set_title("Wang map: 16 tiles, 512 px")
    ax[1].imshow(plane, cmap="gray", vmin=lo, vmax=hi)
    ax[1].imshow(edge_overlay(edges, meta["tile_size"]))
    ax[1].set_title("plane from the map (md5 tile mapping): no repetition; strips = edge colors")
    ax[2].imshow(periodic, cmap="gray", vmin=lo, vmax=hi)
    ax[2].set_title("the same noise as a periodic 512 px texture: repeats")
    for a in ax:
        a.set_axis_off()
    fig.tight_layout()
    if args.out:
        fig.savefig(args.out, dpi=80)
        print(f"wrote {args.out}")
    else:
        plt.show()


if __name__ == "__main__":
    main()
