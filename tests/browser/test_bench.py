"""The benchmark page runs (small): every program compiles and draws finite values. No timing is
asserted; scripts/browser_bench.py reports the full-size numbers (docs/PERFORMANCE.md)."""

import math

from pages import run_bench


def test_bench_page_runs_every_case(page, server, site):
    r = run_bench(page, server, site, 64, 32, 1)
    names = [c["name"] for c in r["results"]]
    assert len(names) == 12 and any("cnoise" in n for n in names) and any("perlin-hash" in n for n in names), names
    for c in r["results"]:
        assert math.isfinite(c["sample"]) and c["frame"] >= 0, c
    # The tile block reads the same texels: bit for bit the plain sampler's sum.
    by = {c["name"]: c["sample"] for c in r["results"]}
    assert by["Wang sampler through one tile block, 16 reads"] == by["Wang sampler wn_texture_grad, 16 reads"]
    assert [c["name"] for c in r["webgpu"]] == [f"WGSL export, {n} direct" for n in ("perlin", "gabor", "worley")]
