//! Invariant 8 (docs/design.md), integers: the shaders compute the CPU's hashes bit for bit, over at
//! least a million inputs each (random words plus the edge cases).

mod common;
use common::{gpu, Rng};
use wangnoise::field::{NoiseKind, NoiseSpec};
use wangnoise::hash::{bbs, md5_words, pcg2d, pcg3d, wrap};
use wangnoise::tiling::mapping::hash_color;
use wangnoise::tiling::{MappingSpec, TileMapping, WeiLayout};
use wangnoise_gpu::{build_blob, GpuAddressing, HashMode, MappingParams};

const N: usize = 1 << 20;

/// Random words, with 0, 1, 2^31, u32::MAX and their neighbours mixed in.
fn words(seed: u64, n: usize) -> Vec<[u32; 4]> {
    let special = [0u32, 1, 2, 0x7fff_ffff, 0x8000_0000, 0x8000_0001, u32::MAX, u32::MAX - 1];
    let mut r = Rng::new(seed);
    (0..n)
        .map(|i| {
            let mut w = [r.u32(), r.u32(), r.u32(), r.u32()];
            if i % 97 == 0 {
                w[(i / 97) % 4] = special[(i / 388) % special.len()];
            }
            w
        })
        .collect()
}

fn blob(mapping: MappingParams) -> Vec<u32> {
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 16, 0);
    build_blob(&spec, &GpuAddressing::Unbounded, &mapping).unwrap()
}

fn first_mismatch<T: PartialEq + std::fmt::Debug>(what: &str, inputs: &[[u32; 4]], got: &[T], want: &[T]) {
    assert_eq!(got.len(), want.len());
    if let Some(i) = (0..got.len()).find(|&i| got[i] != want[i]) {
        let bad = (0..got.len()).filter(|&i| got[i] != want[i]).count();
        panic!(
            "{what}: {bad} of {} differ; first at input {:?}: GPU {:?}, CPU {:?}",
            got.len(),
            inputs[i],
            got[i],
            want[i]
        );
    }
}

#[test]
fn pcg3d_and_pcg2d_bit_exact() {
    let Some(g) = gpu() else { return };
    let input = words(1, N);
    let b = blob(MappingParams::new(MappingSpec::Pcg, 2, 0));
    let got: Vec<[u32; 3]> = g.hash(HashMode::Pcg3d, &input, &b).iter().map(|o| [o[0], o[1], o[2]]).collect();
    let want: Vec<[u32; 3]> = input.iter().map(|w| pcg3d([w[0], w[1], w[2]])).collect();
    first_mismatch("pcg3d", &input, &got, &want);
    let got: Vec<[u32; 2]> = g.hash(HashMode::Pcg2d, &input, &b).iter().map(|o| [o[0], o[1]]).collect();
    let want: Vec<[u32; 2]> = input.iter().map(|w| pcg2d([w[0], w[1]])).collect();
    first_mismatch("pcg2d", &input, &got, &want);
}

#[test]
fn md5_bit_exact() {
    let Some(g) = gpu() else { return };
    let input = words(2, N);
    let b = blob(MappingParams::new(MappingSpec::Pcg, 2, 0));
    let got = g.hash(HashMode::Md5, &input, &b);
    let want: Vec<[u32; 4]> = input.iter().map(|&w| md5_words(w)).collect();
    first_mismatch("md5", &input, &got, &want);
}

#[test]
fn bbs_wrap_and_color_bit_exact() {
    let Some(g) = gpu() else { return };
    let mut r = Rng::new(3);
    // bbs moduli below 2^16; wrap moduli up to 2^24 (periods) and small ones; colors 2..=16.
    let input: Vec<[u32; 4]> = words(3, N)
        .into_iter()
        .map(|w| {
            let m = 2 + r.below(65534);
            let n = match r.below(3) {
                0 => 1 + r.below(16),
                1 => 1 + r.below(1 << 16),
                _ => 1 + r.below(1 << 24),
            };
            [w[0], m, w[2], n]
        })
        .collect();
    let b = blob(MappingParams::new(MappingSpec::Pcg, 2, 0));
    let got = g.hash(HashMode::BbsWrapColor, &input, &b);
    // Colors are compared where n is a color count the CPU accepts (2..=16).
    let got: Vec<[u32; 3]> =
        got.iter().zip(&input).map(|(o, w)| [o[0], o[1], if (2..=16).contains(&w[3]) { o[2] } else { 0 }]).collect();
    let want: Vec<[u32; 3]> = input
        .iter()
        .map(|w| {
            let c = if (2..=16).contains(&w[3]) { hash_color(w[0], w[3]) } else { 0 };
            [bbs(w[0], w[1]), wrap(w[2] as i32, w[3]), c]
        })
        .collect();
    first_mismatch("bbs / wrap / hash_color", &input, &got, &want);
}

#[test]
fn exact_f64_products_for_poisson_counts() {
    let Some(g) = gpu() else { return };
    let input = words(4, N);
    let b = blob(MappingParams::new(MappingSpec::Pcg, 2, 0));
    let got = g.hash(HashMode::F64, &input, &b);
    let want: Vec<[u32; 4]> = input
        .iter()
        .map(|w| {
            let u = |x: u32| x as f64 / 4294967296.0;
            // A product of up to a few factors, as Knuth's loop forms it.
            let p = (u(w[0]) * u(w[1])).to_bits();
            let z = u(w[2]).to_bits();
            [(p >> 32) as u32, p as u32, (z >> 32) as u32, z as u32]
        })
        .collect();
    first_mismatch("f64 product", &input, &got, &want);
}

/// Knuth's Poisson counts: Gabor's (f64, the Lagae reference's), which the shader decides in f32
/// where that cannot differ from f64 and redoes in exact f64 otherwise, and Worley's (f32
/// throughout, exact as it stands): the CPU's counts (written out here from the generators'
/// definitions, docs/noises.md) and final states, over a million states a mean, from means
/// whose f32 products are safe to one whose threshold is too small for them (Gabor's); the
/// near ties that take Gabor's exact path are counted and must occur.
#[test]
fn poisson_counts_equal_the_cpus() {
    let Some(g) = gpu() else { return };
    let b = blob(MappingParams::new(MappingSpec::Pcg, 2, 0));
    let gabor_next = |s: &mut u32| {
        *s = s.wrapping_mul(3039177861);
        *s
    };
    let worley_next = |s: &mut u32| {
        *s = s.wrapping_mul(747796405).wrapping_add(2891336453);
        let word = ((*s >> ((*s >> 28) + 4)) ^ *s).wrapping_mul(277803737);
        (word >> 22) ^ word
    };
    let mut near_ties = 0;
    for mean in [0.5f64, 2.0, 7.0, 25.0, 64.0, 80.0] {
        let e = (-mean).exp();
        let (bits, bits32) = (e.to_bits(), (e as f32).to_bits());
        // Worley's means are at most 64 (worley::MAX_POINTS).
        let input: Vec<[u32; 4]> = words(5, N)
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let worley = (i % 2 == 1 && mean <= 64.0) as u32;
                if worley == 1 {
                    [w[0], bits32, 0, 1]
                } else {
                    [w[0], (bits >> 32) as u32, bits as u32, 0]
                }
            })
            .collect();
        let got = g.hash(HashMode::Poisson, &input, &b);
        let want: Vec<[u32; 4]> = input
            .iter()
            .map(|w| {
                if w[3] == 1 {
                    let (mut s, mut n, e32) = (w[0], 0, f32::from_bits(w[1]));
                    let unit = |s: &mut u32| (worley_next(s) >> 8) as f32 / 16777216.0;
                    let mut t = unit(&mut s);
                    while t > e32 && n < 1024 {
                        n += 1;
                        t *= unit(&mut s);
                    }
                    return [n, s, 0, 0];
                }
                let (mut s, cap) = (w[0], 4096);
                let next = |s: &mut u32| gabor_next(s) as f64;
                let (mut n, mut t) = (0, next(&mut s) / 4294967296.0);
                let mut t32 = t as f32;
                // The shaders' f32 test is undecided within (n + 3) 2^-21 of exp(-mean): a near tie.
                let mut tie = false;
                let near = |t32: f32, n: u32| ((t32 as f64) / e - 1.0).abs() <= (n + 3) as f64 / 2097152.0 + 1e-7;
                while t > e && n < cap {
                    tie |= near(t32, n);
                    n += 1;
                    let u = next(&mut s) / 4294967296.0;
                    t *= u;
                    t32 *= u as f32;
                }
                tie |= near(t32, n);
                near_ties += (tie && mean < 69.0) as u32;
                [n, s, 0, 0]
            })
            .collect();
        first_mismatch(&format!("Poisson counts, mean {mean}"), &input, &got, &want);
    }
    assert!(near_ties >= 10, "only {near_ties} near ties: the exact path was hardly taken");
    println!("{near_ties} near ties took the exact path");
}

#[test]
fn wei_pairs_match() {
    let Some(g) = gpu() else { return };
    let mut input = Vec::new();
    for k in 2..=16u32 {
        for a in 0..k {
            for b in 0..k {
                input.push([a, b, a * k + b, k]);
            }
        }
    }
    let b = blob(MappingParams::new(MappingSpec::Pcg, 2, 0));
    let got = g.hash(HashMode::Pairs, &input, &b);
    let want: Vec<[u32; 4]> = input
        .iter()
        .map(|w| {
            let l = WeiLayout::new(w[3]).unwrap();
            let (a, b) = l.pair_at(w[2]);
            [l.pair_index(w[0], w[1]), a, b, 0]
        })
        .collect();
    first_mismatch("Wei pairs", &input, &got, &want);
}

/// Every mapping: edge colors, tiles, Wei positions and tile variants over a million tile
/// coordinates (random over the whole i32 range, and a dense block around the origin).
#[test]
fn tile_mappings_bit_exact() {
    let Some(g) = gpu() else { return };
    let cases = [
        (MappingSpec::Pcg, 2, 7),
        (MappingSpec::Md5, 3, 11),
        (MappingSpec::Perm { n: 64 }, 2, 5),
        (MappingSpec::Perm { n: 999 }, 3, 1),
        (MappingSpec::Bbs { offset: 3, modulus: 201 }, 2, 9),
        (MappingSpec::Bbs { offset: 70000, modulus: 65535 }, 4, u32::MAX),
        (MappingSpec::Stochastic { width: 37, height: 19 }, 2, 3),
        (MappingSpec::Pcg, 16, 1),
    ];
    for (i, (spec, k, seed)) in cases.into_iter().enumerate() {
        // A million for the two hashes the plane uses most; a quarter million for the others.
        let n = if i == 0 || i == 1 { N } else { N / 4 };
        let mut r = Rng::new(10 + i as u64);
        let input: Vec<[u32; 4]> = (0..n)
            .map(|j| {
                let (tx, ty) = if j % 2 == 0 {
                    (r.u32() as i32, r.u32() as i32)
                } else {
                    (r.range(-300, 300), r.range(-300, 300))
                };
                // Every fourth input asks for the tile's variant among 2 to 64.
                [tx as u32, ty as u32, r.below(2), if j % 4 == 3 { 2 + r.below(63) } else { 0 }]
            })
            .collect();
        let params = MappingParams::new(spec.clone(), k, seed);
        let m = TileMapping::new(&spec, k, seed).unwrap();
        let layout = WeiLayout::new(k).unwrap();
        let got = g.hash(HashMode::Tile, &input, &blob(params));
        let want: Vec<[u32; 4]> = input
            .iter()
            .map(|w| {
                let (tx, ty) = (w[0] as i32, w[1] as i32);
                let t = m.tile(tx, ty);
                let (col, row) = layout.position(t);
                let e = match (w[3], w[2]) {
                    (0, 0) => m.v(tx, ty),
                    (0, _) => m.h(tx, ty),
                    (v, _) => m.variant(tx, ty, v),
                };
                [t.w | t.e << 8 | t.n << 16 | t.s << 24, col, row, e]
            })
            .collect();
        first_mismatch(&format!("mapping {spec} K={k}"), &input, &got, &want);
    }
}
