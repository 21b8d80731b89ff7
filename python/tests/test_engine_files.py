"""Engine textures (`generate --mips` into .ktx2 / .dds) read by readers that are not ours.

- KTX2: ktx-parse (the KTX2 parser of three.js and glTF-Transform, run with node; scripts/test.sh
  installs it in target/node) reads the header, the data format descriptor and every level.
  (Khronos' pyktx has no wheel for Linux and builds only against an installed libktx 4.4, which
  no Debian package provides; the Rust tests read every file back with libktx itself.)
- DDS: Pillow opens the file and decodes level 0 of the block-compressed formats.
- BC blocks of every level: texture2ddecoder (Perfare's Texture2DDecoder) decodes them.

The levels are checked against a chain derived here in numpy from the .npy map of the same
parameters (2x2 box, f32, in the order docs/design.md gives): the float formats bit for bit,
R16 within half a step, BC4/BC7 within half a palette step of their block (range / 14, 8
interpolants) plus two 8-bit steps, BC6H (on the decoder's 8-bit output) within a whole step
(range / 7) plus 2^-5 of the value (its endpoints' precision) plus two 8-bit steps. Needs the CLI in WANGNOISE_BIN.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
NODE_MODULES = Path(os.environ.get("WANGNOISE_NODE_MODULES", ROOT / "target" / "node" / "node_modules"))
READER = Path(__file__).parent / "js" / "ktx_read.mjs"

texture2ddecoder = pytest.importorskip("texture2ddecoder", reason="pip install texture2ddecoder (scripts/test.sh does)")
Image = pytest.importorskip("PIL.Image", reason="pip install pillow (scripts/test.sh does)")


def ktx_parse(paths: list[Path]) -> dict:
    if shutil.which("node") is None or not (NODE_MODULES / "ktx-parse").is_dir():
        pytest.skip(f"node and ktx-parse in {NODE_MODULES} (npm install --prefix target/node ktx-parse@2)")
    env = dict(os.environ, NODE_PATH=str(NODE_MODULES))
    # ESM ignores NODE_PATH: run the reader from a copy beside node_modules.
    reader = NODE_MODULES.parent / "ktx_read.mjs"
    shutil.copyfile(READER, reader)
    r = subprocess.run(["node", str(reader), *map(str, paths)], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def box_chain(a: np.ndarray, levels: int) -> list[np.ndarray]:
    out = [a.astype(np.float32)]
    for _ in range(levels - 1):
        x = out[-1]
        out.append(((x[0::2, 0::2] + x[0::2, 1::2]) + (x[1::2, 0::2] + x[1::2, 1::2])) * np.float32(0.25))
    return out


def block_range(t: np.ndarray) -> np.ndarray:
    """Per texel, the value range (max - min) of its 4x4 block (blocks padded by the edge)."""
    s = t.shape[0]
    p = -(-s // 4) * 4
    idx = np.minimum(np.arange(p), s - 1)
    t = t[idx][:, idx]
    b = t.reshape(p // 4, 4, p // 4, 4, *t.shape[2:])
    r = b.max(axis=(1, 3)) - b.min(axis=(1, 3))
    return np.repeat(np.repeat(r, 4, 0), 4, 1)[:s, :s]


def unit(v: np.ndarray, value: dict) -> np.ndarray:
    return np.clip((v - value["min"]) / (value["max"] - value["min"]), 0.0, 1.0)


def decode(fmt: str, data: bytes, s: int) -> np.ndarray:
    """Decoded texels of a level in [0, 1] (RGB, or grey for BC4), by texture2ddecoder (BGRA out)."""
    p = -(-s // 4) * 4
    fn = {"bc4": texture2ddecoder.decode_bc4, "bc7": texture2ddecoder.decode_bc7, "bc6h": texture2ddecoder.decode_bc6}
    bgra = np.frombuffer(fn[fmt](data, p, p), np.uint8).reshape(p, p, 4)[:s, :s]
    return (bgra[..., 2] if fmt == "bc4" else bgra[..., [2, 1, 0]]) / 255.0


# (noise args, texture format, vkFormat, DXGI format, channels)
CASES = [
    (["perlin", "--colors", "2"], "r16", 70, 56),
    (["perlin-xor", "--colors", "3", "--tile-size", "64", "--cell-size", "8"], "r32f", 100, 41),
    (["olano"], "bc4", 139, 80),
    (["better-gradient", "--colors", "3", "--tile-size", "64", "--cell-size", "8"], "bc4", 139, 80),
    (["worley"], "bc6h", 143, 95),
    (["gabor", "--impulses", "16"], "rgba8", 37, 28),
    (["--recipe", "marble"], "bc7", 145, 98),
]


def check_levels(fmt: str, levels: list[bytes], ref: list[np.ndarray], value: dict, what: str):
    for l, (data, t) in enumerate(zip(levels, ref)):
        s = t.shape[0]
        if fmt == "r32f":
            got = np.frombuffer(data, "<f4").reshape(t.shape)
            assert np.array_equal(got, t), f"{what} level {l}: R32 differs from the box reduction"
        elif fmt == "r16":
            got = np.frombuffer(data, "<u2").reshape(t.shape) / 65535.0
            err = np.abs(got - unit(t, value)).max()
            assert err <= 0.5 / 65535 + 1e-6, f"{what} level {l}: R16 off by {err * 65535:.2f} steps"
        elif fmt == "rgba8":
            got = np.frombuffer(data, np.uint8).reshape(s, s, 4)
            want = unit(t, value)
            want = np.repeat(want[..., None], 3, axis=2) if want.ndim == 2 else want
            assert np.abs(got[..., :3] / 255.0 - want).max() <= 0.5 / 255 + 1e-6, f"{what} level {l}"
            assert (got[..., 3] == 255).all()
        else:
            got = decode(fmt, data, s)
            want = unit(t, value)
            if fmt == "bc6h":
                # Raw values (unsigned half floats); the decoder's 8-bit output clamps to [0, 1].
                want = np.repeat(np.clip(t, 0.0, 1.0)[..., None], 3, axis=2)
                raw = np.repeat(t[..., None], 3, axis=2)
                # Endpoints keep 10 bits (or fewer) of the half-float bit pattern: about 2^-5
                # of the value; the two-region modes have 8 interpolants a region and the
                # encoder (fast settings) may pick the next one: a whole step, range / 7.
                bound = block_range(raw) / 7 + 2 / 255 + np.abs(raw) / 32
            else:
                if want.ndim == 3 and got.ndim == 2:
                    want = want[..., 0]
                bound = block_range(want) / 14 + 2 / 255
            err = np.abs(got - want)
            worst = (err - bound).max()
            assert worst <= 0, f"{what} level {l}: {fmt} error {err.max():.4f} exceeds its bound by {worst:.4f}"


@pytest.mark.parametrize("args,fmt,vk,dxgi", CASES, ids=[f"{c[0][0]}-{c[1]}" for c in CASES])
def test_engine_textures_load_in_outside_readers(cli, tmp_path, args, fmt, vk, dxgi):
    ref_npy = tmp_path / "ref.npy"
    cli.run("generate", *args, "-o", ref_npy)
    ref_side = json.loads(ref_npy.with_suffix(".json").read_text())
    tile = ref_side["tile_size"]
    levels = (tile & -tile).bit_length()  # trailing_zeros(S) + 1
    k2 = ref_side["colors"] ** 2
    ref = box_chain(np.load(ref_npy), levels)

    ktx, dds = tmp_path / "map.ktx2", tmp_path / "dds" / "map.dds"
    cli.run("generate", *args, "--mips", "--texture-format", fmt, "-o", ktx)
    cli.run("generate", *args, "--mips", "--texture-format", fmt, "-o", dds)
    for path, container in [(ktx, "ktx2"), (dds, "dds")]:
        side = json.loads(path.with_suffix(".json").read_text())
        assert side["mips"] == {"levels": levels, "filter": "box"}
        assert side["texture"]["container"] == container and side["texture"]["format"] == fmt
        assert side["texture"]["vk_format"] == vk and side["texture"]["dxgi_format"] == dxgi
        assert side["image"] == path.name and side["width"] == ref[0].shape[0]
    value = json.loads(ktx.with_suffix(".json").read_text())["value"]

    # KTX2, read by ktx-parse.
    k = ktx_parse([ktx])[str(ktx)]
    assert (k["vkFormat"], k["width"], k["height"]) == (vk, ref[0].shape[0], ref[0].shape[0])
    assert (k["layers"], k["faces"], k["supercompression"]) == (0, 1, 0)
    assert len(k["levels"]) == levels
    # The last level still holds a texel a tile: K^2 texels a side.
    assert ref[-1].shape[0] == k2 * (tile >> (levels - 1))
    check_levels(fmt, [base64.b64decode(b) for b in k["levels"]], ref, value, f"{args[0]} {fmt} ktx2")

    # DDS: the header (DX10), level 0 through Pillow, every level through the BC decoder.
    raw = dds.read_bytes()
    assert raw[:4] == b"DDS " and raw[84:88] == b"DX10"
    height, width = struct.unpack_from("<II", raw, 12)
    mips = struct.unpack_from("<I", raw, 28)[0]
    assert (width, height, mips) == (ref[0].shape[0], ref[0].shape[0], levels)
    assert struct.unpack_from("<I", raw, 128)[0] == dxgi
    body, chunks = raw[148:], []
    for t in ref:
        s = t.shape[0]
        blocks = ((s + 3) // 4) ** 2
        n = {"r16": s * s * 2, "r32f": s * s * 4, "rgba8": s * s * 4, "bc4": blocks * 8}.get(fmt, blocks * 16)
        chunks.append(body[:n])
        body = body[n:]
    assert body == b"", "bytes left after the last level"
    check_levels(fmt, chunks, ref, value, f"{args[0]} {fmt} dds")
    if fmt.startswith("bc"):
        im = Image.open(dds)
        im.load()
        assert im.size == (ref[0].shape[0],) * 2
        pil = np.asarray(im, dtype=np.float64) / 255.0
        mine = decode(fmt, chunks[0], ref[0].shape[0])
        pil = pil[..., :3] if pil.ndim == 3 else pil
        if mine.ndim == 3 and pil.ndim == 3:
            assert np.abs(pil - mine).max() <= 1 / 255 + 1e-9, "Pillow and texture2ddecoder disagree"
        elif mine.ndim == 2 and pil.ndim == 2:
            assert np.abs(pil - mine).max() <= 1 / 255 + 1e-9, "Pillow and texture2ddecoder disagree"


def test_refusals_name_the_value(cli, tmp_path):
    assert "needs a .ktx2 or .dds output" in cli.error("generate", "perlin", "--mips", "-o", tmp_path / "m.png")
    e = cli.error("generate", "perlin", "--mips", "--mip-levels", "9", "-o", tmp_path / "m.ktx2")
    assert "--mip-levels 9" in e and "1 to 8" in e
    e = cli.error("generate", "perlin", "--mips", "--texture-format", "bc6h", "-o", tmp_path / "m.ktx2")
    assert "bc6h" in e and "0 or more" in e
    e = cli.error("generate", "--recipe", "marble", "--texture-format", "bc4", "-o", tmp_path / "m.ktx2")
    assert "rgba8, bc7" in e
    assert not list(tmp_path.iterdir()), "a refused request left files"
