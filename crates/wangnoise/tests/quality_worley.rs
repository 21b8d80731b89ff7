//! Worley noise has no cuts. `F1` and `F2` are 1-Lipschitz in their metric (`F2 - F1`
//! 2-Lipschitz), so two neighbouring pixels differ by at most the metric length of the pixel
//! step in cell units (1/16 at 16 px cells; a diagonal step: Euclidean sqrt 2 / 16, Manhattan
//! 2 / 16, Chebyshev 1 / 16), plus f32 rounding. Checked for seeds 0..63 and a few large
//! ones, every density the CLI accepts (Poisson means from the minimum 0.01 to 64, fixed
//! counts), every metric, under unbounded, periodic and Wang-plane addressing, on the map fast
//! path (`fill_rows`; the other paths equal it bit for bit, tested in `noise::worley`). The old
//! 3x3 search, kept here as a reference, fails the same check.

use wangnoise::address::{Address2, Periodic, PlaneColors, Reach, Unbounded, Wang};
use wangnoise::noise::{Grid, Noise2, WorleyMetric, WorleyNoise, WorleyOutput};
use wangnoise::tiling::{MappingSpec, TileMapping};

/// f32 rounding of distances up to the largest reach (33 cells) and of the pixel offsets.
const TOL: f64 = 1e-4;

fn seeds() -> Vec<u32> {
    (0..64).chain([1000, 65_537, 2_000_000_011, u32::MAX]).collect()
}

/// One density and how it is drawn.
#[derive(Clone, Copy)]
struct Density {
    points: f64,
    poisson: bool,
    /// Cell size in pixels: features 4 to 40 px apart, so that a pixel step is small beside
    /// them.
    cell: u32,
    /// Side of the rendered region in pixels: fewer where a pixel costs more (sparse points
    /// search more rings, dense ones compare more points).
    side: usize,
}

const fn d(points: f64, poisson: bool, cell: u32, side: usize) -> Density {
    Density { points, poisson, cell, side }
}

/// Every density the CLI accepts, from the least Poisson mean to the most, and fixed counts.
const DENSITIES: [Density; 11] = [
    d(0.01, true, 4, 32),
    d(0.05, true, 8, 48),
    d(0.5, true, 16, 96),
    d(1.0, true, 16, 96),
    d(2.0, true, 16, 96),
    d(9.0, true, 16, 64),
    d(64.0, true, 32, 48),
    d(1.0, false, 16, 96),
    d(2.0, false, 16, 96),
    d(3.0, false, 16, 96),
    d(9.0, false, 16, 64),
];

const METRICS: [WorleyMetric; 3] = [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev];

/// The outputs checked, with their Lipschitz constant.
const OUTPUTS: [(WorleyOutput, f64); 3] =
    [(WorleyOutput::F1, 1.0), (WorleyOutput::F2, 1.0), (WorleyOutput::F2MinusF1, 2.0)];

/// The `side x side` pixels from `(x0, y0)` on the map fast path, in blocks of 32 rows.
fn render<N: Noise2, A: Address2>(noise: &N, addr: &A, d: Density, x0: i64, y0: i64) -> Vec<f32> {
    let mut out = vec![0.0f32; d.side * d.side];
    for (b, rows) in out.chunks_mut(d.side * 32).enumerate() {
        let y = y0 + (b * 32) as i64;
        noise.fill_rows(addr, &Grid { x0, y0: y, width: d.side, cell: d.cell }, y, rows);
    }
    out
}

/// The largest neighbour jump (horizontal, vertical, both diagonals) divided by its bound,
/// `lipschitz` times the metric length of the step in cell units, plus [`TOL`]; and where.
fn worst_ratio(img: &[f32], d: Density, metric: WorleyMetric, lipschitz: f64) -> (f64, usize) {
    let side = d.side as i64;
    let mut worst = (0.0f64, 0);
    for (dx, dy) in [(1i64, 0i64), (0, 1), (1, 1), (1, -1)] {
        let (ax, ay) = (dx.abs() as f64, dy.abs() as f64);
        let len = match metric {
            WorleyMetric::Euclidean => ax.hypot(ay),
            WorleyMetric::Manhattan => ax + ay,
            WorleyMetric::Chebyshev => ax.max(ay),
        } / d.cell as f64;
        let bound = lipschitz * len + TOL;
        for y in 0..side {
            for x in 0..side {
                let (x2, y2) = (x + dx, y + dy);
                if !(0..side).contains(&x2) || !(0..side).contains(&y2) {
                    continue;
                }
                let (a, b) = (img[(y * side + x) as usize], img[(y2 * side + x2) as usize]);
                let r = (a as f64 - b as f64).abs() / bound;
                if r > worst.0 {
                    worst = (r, (y * side + x) as usize);
                }
            }
        }
    }
    worst
}

/// The addressings of the check (each region straddles period or tile borders).
enum Addr {
    Unbounded,
    Periodic,
    WangPlane,
}

/// The worst jump over its bound of one density, metric and output over all seeds.
struct Worst {
    density: Density,
    output: WorleyOutput,
    ratio: f64,
    /// Density, metric, output, ratio and where.
    line: String,
}

/// Checks every seed, density, metric and output under one addressing; `make` builds the
/// noise that is checked (the real one, or the reference 3x3 search).
fn check<N: Noise2>(
    addr: Addr,
    make: impl Fn(&WorleyNoise, WorleyMetric, WorleyOutput) -> N,
    seeds: &[u32],
) -> Vec<Worst> {
    let mut report = Vec::new();
    for d in DENSITIES {
        let (points, poisson, side) = (d.points, d.poisson, d.side as i64);
        for metric in METRICS {
            for (output, lipschitz) in OUTPUTS {
                let mut worst = (0.0f64, String::new());
                for &seed in seeds {
                    let w = WorleyNoise::new(points, poisson, metric, output, seed).unwrap();
                    let noise = make(&w, metric, output);
                    let r = w.reach_cells();
                    // A start that moves with the seed, negative and positive.
                    let off = (seed as i64 % 97) * 37 - 1800;
                    let (ratio, at, x0, y0) = match addr {
                        Addr::Unbounded => {
                            let (x0, y0) = (off * 7, -off * 3);
                            let (ratio, at) = worst_ratio(&render(&noise, &Unbounded, d, x0, y0), d, metric, lipschitz);
                            (ratio, at, x0, y0)
                        }
                        Addr::Periodic => {
                            // 5 cells: several periods in the region and in the search window.
                            let p = Periodic::new(5).unwrap();
                            let (ratio, at) = worst_ratio(&render(&noise, &p, d, off, off), d, metric, lipschitz);
                            (ratio, at, off, off)
                        }
                        Addr::WangPlane => {
                            let c = 2 * r + 2;
                            let m = TileMapping::new(&MappingSpec::Pcg, 2, seed).unwrap();
                            let wang = Wang::new(PlaneColors::new(m), c, r, Reach::Cells { cells: r }).unwrap();
                            // Around a tile corner that moves with the seed.
                            let tile = (c * d.cell) as i64;
                            let corner = (off.rem_euclid(5) + 1) * tile;
                            let (x0, y0) = (corner - side / 2, -corner - side / 2);
                            let (ratio, at) = worst_ratio(&render(&noise, &wang, d, x0, y0), d, metric, lipschitz);
                            (ratio, at, x0, y0)
                        }
                    };
                    if ratio > worst.0 {
                        let (px, py) = (x0 + at as i64 % side, y0 + at as i64 / side);
                        worst = (ratio, format!("seed {seed}, R {r}, near pixel ({px}, {py})"));
                    }
                }
                let name = format!("{} {points} {metric:?} {output:?}", if poisson { "poisson" } else { "fixed" });
                let line = format!("{name:32} worst jump / bound {:.3} ({})", worst.0, worst.1);
                report.push(Worst { density: d, output, ratio: worst.0, line });
            }
        }
    }
    report
}

fn assert_continuous(addr: Addr) {
    let report = check(addr, |w, _, _| w.clone(), &seeds());
    eprintln!("{}", report.iter().map(|r| r.line.as_str()).collect::<Vec<_>>().join("\n"));
    let bad: Vec<&str> = report.iter().filter(|r| r.ratio > 1.0).map(|r| r.line.as_str()).collect();
    assert!(bad.is_empty(), "neighbour jumps above the Lipschitz bound:\n{}", bad.join("\n"));
}

#[test]
fn unbounded_worley_is_lipschitz() {
    assert_continuous(Addr::Unbounded);
}

#[test]
fn periodic_worley_is_lipschitz() {
    assert_continuous(Addr::Periodic);
}

#[test]
fn wang_plane_worley_is_lipschitz() {
    assert_continuous(Addr::WangPlane);
}

/// The search this crate used before: the 3x3 cells around the point only, `F_n` missing
/// there taken as the largest distance the 3x3 cells hold. A reference, to show the check
/// catches the cuts it makes.
struct Plain3x3 {
    points: WorleyNoise,
    metric: WorleyMetric,
    output: WorleyOutput,
}

impl Noise2 for Plain3x3 {
    fn reach(&self) -> Reach {
        Reach::Cells { cells: 1 }
    }

    fn eval<A: Address2>(&self, addr: &A, cell: [i32; 2], frac: [f32; 2]) -> f32 {
        let limit = match self.metric {
            WorleyMetric::Euclidean => 8f32.sqrt(),
            WorleyMetric::Manhattan => 4.0,
            WorleyMetric::Chebyshev => 2.0,
        };
        let mut d = [limit; 4];
        for dj in -1..=1 {
            for di in -1..=1 {
                for p in self.points.cell_points(addr.key(cell[0] + di, cell[1] + dj)) {
                    let (x, y) = ((frac[0] - di as f32) - p[0], (frac[1] - dj as f32) - p[1]);
                    let dist = match self.metric {
                        WorleyMetric::Euclidean => (x * x + y * y).sqrt(),
                        WorleyMetric::Manhattan => x.abs() + y.abs(),
                        WorleyMetric::Chebyshev => x.abs().max(y.abs()),
                    };
                    if dist < d[3] {
                        d[3] = dist;
                        d.sort_by(f32::total_cmp);
                    }
                }
            }
        }
        match self.output {
            WorleyOutput::F1 => d[0],
            WorleyOutput::F2 => d[1],
            WorleyOutput::F2MinusF1 => d[1] - d[0],
            o => unreachable!("{o:?}"),
        }
    }
}

/// The mutant fails: at every Poisson mean up to 1, for every metric and output, the old 3x3
/// search jumps past the bound (1.5x to 48x) for some of 16 seeds; at the default mean 2 its
/// F2 and F2 - F1 do in every metric (its F1 misses need emptier neighbourhoods, which these
/// seeds do not hold for every metric).
#[test]
fn the_old_3x3_search_fails_the_check() {
    let seeds: Vec<u32> = (0..16).collect();
    let report = check(Addr::Unbounded, |w, metric, output| Plain3x3 { points: w.clone(), metric, output }, &seeds);
    eprintln!("{}", report.iter().map(|r| r.line.as_str()).collect::<Vec<_>>().join("\n"));
    for r in &report {
        let (p, poisson) = (r.density.points, r.density.poisson);
        let must_fail = poisson && (p <= 1.0 || (p == 2.0 && r.output != WorleyOutput::F1));
        if must_fail {
            assert!(r.ratio > 1.0, "the 3x3 search passed: {}", r.line);
        }
    }
}
