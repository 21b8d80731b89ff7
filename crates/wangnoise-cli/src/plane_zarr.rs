//! `wangnoise plane ... -o out.zarr`: a plane streamed chunk by chunk into a Zarr v3 store, in
//! memory bounded by the chunk size and the thread count rather than the plane's size.

use crate::output::{create_parent, refuse_inputs, spec_from_sidecar, RangeArg};
use crate::plane::{parse_pair, PlaneArgs};
use crate::{progress, CliError};
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use wangnoise::field::{Addressing, Field, RenderPath, TilingSpec};
use wangnoise::raster::{render_region_into, WangSampler};
use wangnoise_io::{PlaneRecord, ZarrWriter};

/// The zstd level of every chunk. A Wang plane is made of copies of its map's tiles, and level 3
/// finds the repeated tile rows in a chunk where level 1 does not: Perlin chunks of 1024^2 shrink
/// to about 32 % of raw at level 3 (70 % at level 1) at about the same speed (docs/formats.md).
pub const ZSTD_LEVEL: i32 = 3;

/// Whether an output names a Zarr store.
pub fn is_zarr(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("zarr"))
}

/// Bytes of memory a chunk in flight needs: its samples, the compressed copy (at most a little
/// more than the samples) and a padded copy for edge chunks; and per thread, zstd's context.
const BYTES_PER_CHUNK_SAMPLE: u64 = 12;
const BYTES_PER_THREAD: u64 = 4 << 20;

enum Source<'a> {
    Direct(Field),
    Map(WangSampler<'a>),
}

pub fn run(a: &PlaneArgs, (tw, th): (u32, u32), (ox, oy): (i32, i32)) -> Result<(), CliError> {
    if a.show_edges {
        return Err(CliError(format!(
            "--show-edges writes an RGB PNG, not a Zarr store ({}); choose a .png output",
            a.output.display()
        )));
    }
    if a.level > 0 {
        return Err(CliError(format!(
            "--level {} does not apply to a Zarr store ({}): a store holds the plane at full resolution; write the level to a .png, .exr or .npy",
            a.level,
            a.output.display()
        )));
    }
    if let Some(f) = a.format {
        return Err(CliError(format!(
            "--format {} does not apply to {}: a .zarr output is always a Zarr v3 store of float32",
            f.name(),
            a.output.display()
        )));
    }
    let (cw, ch): (u32, u32) = parse_pair(
        a.chunk.as_deref().unwrap_or("1024x1024"),
        'x',
        "--chunk",
        "expected WxH, two whole numbers of pixels from 1 to 65536, e.g. 1024x1024",
    )?;
    if !(1..=65536).contains(&cw) || !(1..=65536).contains(&ch) {
        return Err(CliError(format!(
            "invalid --chunk '{}': width and height must be from 1 to 65536 pixels",
            a.chunk.as_deref().unwrap_or_default()
        )));
    }
    wangnoise_io::check_store_output(&a.output)?;

    let threads = rayon::current_num_threads() as u64;
    let chunk_bytes = chunk_estimate(cw, ch, threads);
    let limit = a.limit.bytes();

    let (map, map_mapping);
    let (source, spec, tiling, band, mapping_name, mapping_seed, map_record) = match (&a.from, &a.noise) {
        (Some(from), _) => {
            crate::plane::refuse_noise_flags_with_from(a)?;
            map = crate::plane::read_map_plus(from, limit, |_| {
                (chunk_bytes, format!("streaming chunks of {cw}x{ch} pixels on {threads} threads"))
            })?;
            refuse_inputs(&[&a.output], &[&map.image_path, &map.sidecar_path])?;
            let s = &map.sidecar;
            if map.image.channels != 1 {
                return Err(CliError(format!(
                    "{}: plane reads single-channel maps; this one has {} channels",
                    from.display(),
                    map.image.channels
                )));
            }
            let spec = spec_from_sidecar(s, from)?;
            let tiling = s.tiling();
            let (mspec, mapping) = a.mapping.build(s.colors, s.seed)?;
            map_mapping = mapping;
            let seed = a.mapping.mapping_seed.unwrap_or(s.seed);
            let sampler = WangSampler::new(&map.image.data, 1, &tiling, &map_mapping)?;
            let record = serde_json::json!({
                "image": map.image_path.file_name().map(|n| n.to_string_lossy().into_owned()),
                "encoding": s.value.encoding,
                "min": s.value.min,
                "max": s.value.max,
            });
            (Source::Map(sampler), spec, tiling, s.band, mspec.to_string(), seed, Some(record))
        }
        (None, Some(noise)) => {
            let spec = a.noise_args.spec(noise)?;
            let tiling = a.tiling.spec()?;
            if chunk_bytes > limit {
                return Err(too_large(cw, ch, threads, limit));
            }
            let (mspec, mapping) = a.mapping.build(tiling.colors, spec.seed)?;
            let seed = a.mapping.mapping_seed.unwrap_or(spec.seed);
            let field = Field::new(&spec, &Addressing::WangPlane(tiling, mapping))?;
            let band = tiling.band.unwrap_or(spec.noise.reach().min_band());
            (Source::Direct(field), spec, tiling, band, mspec.to_string(), seed, None)
        }
        (None, None) => {
            return Err(CliError("plane needs a noise to evaluate (e.g. `plane perlin`) or --from MAP.json".into()))
        }
    };

    let t = tiling.tile_size as i64;
    let (x0, y0) = (ox as i64 * t, oy as i64 * t);
    let (w, h) = (tw as u64 * tiling.tile_size as u64, th as u64 * tiling.tile_size as u64);
    if let Source::Direct(field) = &source {
        wangnoise::raster::check_region(field, x0, y0, w as usize, h as usize)
            .map_err(|e| CliError(format!("--origin {} --tiles {}: {e}", a.origin, a.tiles)))?;
    }
    let (gr, gc) = (h.div_ceil(ch as u64), w.div_ceil(cw as u64));
    // The disk it needs, stated and checked before any work: every chunk is stored whole.
    let raw = (gr * ch as u64).saturating_mul(gc * cw as u64).saturating_mul(4);
    if let Some(free) = free_bytes(&a.output) {
        if raw > free {
            return Err(CliError(format!(
                "{} needs up to {} on disk (float32, before compression), more than the {} free there",
                a.output.display(),
                size(raw),
                size(free)
            )));
        }
    }

    create_parent(&a.output)?;
    let writer = ZarrWriter::create(&a.output, [h, w], [ch, cw], ZSTD_LEVEL)?;
    let n = gr * gc;
    let bar = progress::chunks(n, "plane");
    let written = AtomicU64::new(0);
    let range = Mutex::new((f64::INFINITY, f64::NEG_INFINITY));
    let result = (0..n).into_par_iter().try_for_each_init(
        || (Vec::<f32>::new(), Vec::<f32>::new(), Vec::<u8>::new()),
        |(valid, padded, scratch), k| -> Result<(), CliError> {
            let (r, c) = (k / gc, k % gc);
            let (cx, cy) = (c * cw as u64, r * ch as u64);
            let (vw, vh) = ((w - cx).min(cw as u64) as usize, (h - cy).min(ch as u64) as usize);
            let (px, py) = (x0 + cx as i64, y0 + cy as i64);
            valid.resize(vw * vh, 0.0);
            match &source {
                Source::Direct(field) => render_region_into(field, px, py, vw, valid, RenderPath::Optimized, None),
                Source::Map(sampler) => sampler.region_into(px, py, vw, valid),
            }
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for &v in valid.iter() {
                if !v.is_finite() {
                    return Err(CliError(format!(
                        "the plane has a non-finite value ({v}) in the chunk at pixel ({px}, {py}); nothing was written"
                    )));
                }
                lo = lo.min(v as f64);
                hi = hi.max(v as f64);
            }
            {
                let mut m = range.lock().unwrap_or_else(|e| e.into_inner());
                *m = (m.0.min(lo), m.1.max(hi));
            }
            let whole: &[f32] = if vw == cw as usize && vh == ch as usize {
                valid
            } else {
                padded.clear();
                padded.resize(cw as usize * ch as usize, 0.0);
                for (dst, src) in padded.chunks_mut(cw as usize).zip(valid.chunks(vw.max(1))) {
                    dst[..vw].copy_from_slice(src);
                }
                padded
            };
            written.fetch_add(writer.write_chunk(r, c, whole, scratch)?, Ordering::Relaxed);
            bar.inc(1);
            Ok(())
        },
    );
    bar.finish_and_clear();
    result?;

    let (lo, hi) = range.into_inner().unwrap_or_else(|e| e.into_inner());
    let value = match (a.range, &map_record) {
        (_, Some(m)) => (m["min"].as_f64().unwrap_or(lo), m["max"].as_f64().unwrap_or(hi), "map"),
        (RangeArg::Nominal, None) => {
            let (l, h) = spec.noise.nominal_range();
            (l as f64, h as f64, "nominal")
        }
        (RangeArg::Measured, None) => (lo, hi, "measured"),
    };
    let record = PlaneRecord {
        spec,
        addressing: "wang-plane".into(),
        tiling: Some(TilingSpec { band: Some(band), ..tiling }),
        mapping: Some((mapping_name, mapping_seed)),
        origin: (x0, y0),
        value,
        map: map_record,
    };
    writer.finish(&record.attributes())?;
    let stored = written.into_inner();
    say!(
        "wrote {} ({w}x{h} pixels, {tw}x{th} tiles, {n} chunks of {cw}x{ch}: {} on disk, {:.0}% of {} raw float32)",
        a.output.display(),
        size(stored),
        100.0 * stored as f64 / (w * h * 4).max(1) as f64,
        size(w * h * 4)
    )?;
    Ok(())
}

fn chunk_estimate(cw: u32, ch: u32, threads: u64) -> u64 {
    (cw as u64 * ch as u64)
        .saturating_mul(BYTES_PER_CHUNK_SAMPLE)
        .saturating_add(BYTES_PER_THREAD)
        .saturating_mul(threads)
}

fn too_large(cw: u32, ch: u32, threads: u64, limit: u64) -> CliError {
    let bytes = chunk_estimate(cw, ch, threads);
    wangnoise::Error::TooLarge {
        what: format!("streaming chunks of {cw}x{ch} pixels on {threads} threads"),
        bytes,
        limit,
    }
    .into()
}

fn size(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= (1u64 << 30) as f64 {
        format!("{:.2} GiB", b / (1u64 << 30) as f64)
    } else {
        format!("{:.1} MiB", b / (1u64 << 20) as f64)
    }
}

/// Free bytes on the file system the output goes to (its nearest existing folder).
fn free_bytes(output: &Path) -> Option<u64> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let mut dir = output.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        while !dir.is_dir() {
            dir = dir.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        }
        let c = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
        let mut s: libc::statvfs = unsafe { std::mem::zeroed() };
        // SAFETY: a valid path and a zeroed struct for the call to fill.
        if unsafe { libc::statvfs(c.as_ptr(), &mut s) } != 0 {
            return None;
        }
        Some(s.f_bavail as u64 * s.f_frsize as u64)
    }
    #[cfg(not(unix))]
    {
        let _ = output;
        None
    }
}
