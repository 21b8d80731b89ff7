//! # wangnoise-web
//!
//! The WebAssembly module of the browser viewer (`web/`, docs/viewer.md). The page sends one
//! JSON request (noise, tile set, mapping: [`request`]) and gets back what it draws: the Wang
//! map with its mip chain, the periodic texture of equal memory ([`maps`]) and the matching
//! WGSL and GLSL ES includes ([`shaders`]), all made by the core and the shader library.
//!
//! The interface is a plain C ABI over linear memory (no wasm-bindgen: docs/viewer.md says
//! why): the page copies the request in with [`wn_alloc`], calls [`wn_request`], and reads the
//! results through [`wn_out_ptr`] / [`wn_out_len`] until the next call.

pub mod maps;
pub mod request;
pub mod shaders;

use std::cell::RefCell;

/// Result slots, valid until the next [`wn_request`].
pub const SLOT_JSON: u32 = 0;
pub const SLOT_WANG: u32 = 1;
pub const SLOT_PERIODIC: u32 = 2;
pub const SLOT_WGSL: u32 = 3;
pub const SLOT_GLSL_ES: u32 = 4;
/// The table texture's texels (uint32, rows of 1024).
pub const SLOT_TABLES: u32 = 5;
const SLOTS: usize = 6;

/// Jobs of [`wn_request`].
pub const JOB_CATALOG: u32 = 0;
pub const JOB_MAPS: u32 = 1;
pub const JOB_SHADERS: u32 = 2;

enum Out {
    Bytes(Vec<u8>),
    Floats(Vec<f32>),
}

impl Out {
    fn as_bytes(&self) -> (*const u8, usize) {
        match self {
            Out::Bytes(b) => (b.as_ptr(), b.len()),
            Out::Floats(f) => (f.as_ptr() as *const u8, f.len() * 4),
        }
    }
}

thread_local! {
    static OUT: RefCell<Vec<Out>> = RefCell::new((0..SLOTS).map(|_| Out::Bytes(Vec::new())).collect());
}

fn set(slot: u32, v: Out) {
    OUT.with(|o| o.borrow_mut()[slot as usize] = v);
}

fn set_json(v: serde_json::Value) {
    set(SLOT_JSON, Out::Bytes(v.to_string().into_bytes()));
}

/// Runs `job` on the request text; the results go to the slots. `Err` is the message.
pub fn run(job: u32, request: &str) -> Result<(), String> {
    for s in 0..SLOTS as u32 {
        set(s, Out::Bytes(Vec::new()));
    }
    match job {
        JOB_CATALOG => set_json(request::catalog()),
        JOB_MAPS => {
            let plan = request::parse(request)?;
            let m = maps::build(&plan)?;
            let (lo, hi) = plan.spec.noise.nominal_range();
            set_json(serde_json::json!({
                "side": m.side,
                "levels": m.levels,
                "range": [m.range.0, m.range.1],
                "nominal": [lo, hi],
                "colors": plan.tiling.colors,
                "tile_size": plan.tiling.tile_size,
                "band": plan.tiling.band.unwrap_or(plan.spec.noise.reach().min_band()),
                "mapping": plan.mapping_name,
                "mapping_seed": plan.mapping.seed,
                "texture_bytes": m.wang.len() * 4,
            }));
            set(SLOT_WANG, Out::Floats(m.wang));
            set(SLOT_PERIODIC, Out::Floats(m.periodic));
        }
        JOB_SHADERS => {
            let plan = request::parse(request)?;
            let wgsl = shaders::include(&plan, wangnoise_shaders::Lang::Wgsl)?;
            let glsl = shaders::include(&plan, wangnoise_shaders::Lang::GlslEs)?;
            let (texels, rows) = shaders::tables(&plan)?;
            set_json(serde_json::json!({
                "wgsl_lines": wgsl.lines().count(),
                "glsl_es_lines": glsl.lines().count(),
                "table_rows": rows,
                "table_width": wangnoise_shaders::TABLE_WIDTH,
            }));
            set(SLOT_WGSL, Out::Bytes(wgsl.into_bytes()));
            set(SLOT_GLSL_ES, Out::Bytes(glsl.into_bytes()));
            set(SLOT_TABLES, Out::Bytes(texels.iter().flat_map(|w| w.to_le_bytes()).collect()));
        }
        _ => return Err(format!("unknown job {job}: 0 catalog, 1 maps, 2 shaders")),
    }
    Ok(())
}

/// `len` bytes for the page to write a request into (freed with [`wn_free`]).
#[no_mangle]
pub extern "C" fn wn_alloc(len: usize) -> *mut u8 {
    let mut v = Vec::<u8>::with_capacity(len.max(1));
    let p = v.as_mut_ptr();
    std::mem::forget(v);
    p
}

/// Frees what [`wn_alloc`] gave.
///
/// # Safety
/// `ptr` and `len` are one earlier [`wn_alloc`]'s pointer and length, freed once.
#[no_mangle]
pub unsafe extern "C" fn wn_free(ptr: *mut u8, len: usize) {
    drop(Vec::from_raw_parts(ptr, 0, len.max(1)));
}

/// Runs a job on the UTF-8 request at `ptr..ptr+len`: 0 when done (results in the slots), 1
/// when refused (slot 0 holds `{"error": message}`).
///
/// # Safety
/// `ptr..ptr+len` is readable memory (from [`wn_alloc`]).
#[no_mangle]
pub unsafe extern "C" fn wn_request(job: u32, ptr: *const u8, len: usize) -> u32 {
    let bytes = if len == 0 { &[][..] } else { std::slice::from_raw_parts(ptr, len) };
    let result = std::str::from_utf8(bytes).map_err(|e| format!("request: not UTF-8 ({e})")).and_then(|r| run(job, r));
    match result {
        Ok(()) => 0,
        Err(e) => {
            set_json(serde_json::json!({ "error": e }));
            1
        }
    }
}

/// Where slot `slot`'s bytes start (valid until the next request).
#[no_mangle]
pub extern "C" fn wn_out_ptr(slot: u32) -> *const u8 {
    OUT.with(|o| o.borrow().get(slot as usize).map_or(std::ptr::null(), |v| v.as_bytes().0))
}

/// How many bytes slot `slot` holds.
#[no_mangle]
pub extern "C" fn wn_out_len(slot: u32) -> usize {
    OUT.with(|o| o.borrow().get(slot as usize).map_or(0, |v| v.as_bytes().1))
}

#[cfg(test)]
mod tests {
    use super::*;

    const PERLIN: &str = r#"{"noise": {"kind": "perlin", "table": "seeded", "gradients": "isotropic",
        "fractal": {"mode": "fbm", "octaves": 2, "lacunarity": 2, "gain": 0.5}},
        "cell_size": 8, "seed": 3, "colors": 2, "tile_size": 32, "mapping": "md5"}"#;

    fn floats(slot: u32) -> Vec<f32> {
        let (p, n) = (wn_out_ptr(slot), wn_out_len(slot));
        unsafe { std::slice::from_raw_parts(p as *const f32, n / 4) }.to_vec()
    }

    fn json() -> serde_json::Value {
        let (p, n) = (wn_out_ptr(SLOT_JSON), wn_out_len(SLOT_JSON));
        serde_json::from_slice(unsafe { std::slice::from_raw_parts(p, n) }).unwrap()
    }

    #[test]
    fn maps_are_the_cores_chain_and_the_periodic_texture_of_equal_size() {
        run(JOB_MAPS, PERLIN).unwrap();
        let info = json();
        assert_eq!((info["side"].as_u64(), info["levels"].as_u64()), (Some(128), Some(6)));
        let (wang, periodic) = (floats(SLOT_WANG), floats(SLOT_PERIODIC));
        assert_eq!(wang.len(), periodic.len());
        let plan = request::parse(PERLIN).unwrap();
        let map = maps::wang_map(&plan).unwrap();
        assert_eq!(&wang[..map.len()], &map[..]);
        assert_ne!(&periodic[..map.len()], &map[..]);
        assert_eq!(info["texture_bytes"].as_u64(), Some(wang.len() as u64 * 4));
    }

    #[test]
    fn shaders_bake_the_requested_mapping() {
        run(JOB_SHADERS, PERLIN).unwrap();
        let wgsl = String::from_utf8(
            unsafe { std::slice::from_raw_parts(wn_out_ptr(SLOT_WGSL), wn_out_len(SLOT_WGSL)) }.to_vec(),
        )
        .unwrap();
        assert!(wgsl.contains("tile mapping md5, seed 3"), "{}", &wgsl[..600]);
        assert!(wn_out_len(SLOT_GLSL_ES) > 0);
    }

    #[test]
    fn refusals_name_what_is_wrong() {
        let bad = |req: &str, needle: &str| {
            let b = req.as_bytes();
            assert_eq!(unsafe { wn_request(JOB_MAPS, b.as_ptr(), b.len()) }, 1, "{req}");
            let e = json()["error"].as_str().unwrap().to_string();
            assert!(e.contains(needle), "{req}: {e}");
        };
        bad("{", "request:");
        bad(&PERLIN.replace("\"perlin\"", "\"fractal-dust\""), "a known noise");
        bad(&PERLIN.replace("\"md5\"", "\"nonsense\""), "tile mapping");
        bad(&PERLIN.replace("\"colors\": 2, \"tile_size\": 32", "\"colors\": 5, \"tile_size\": 256"), "4096");
        bad(&PERLIN.replace("\"cell_size\": 8", "\"cell_size\": 48"), "multiple of the cell size");
        bad(&PERLIN.replace("\"seed\": 3", "\"seed\": 3, \"extra\": 1"), "unknown field");
        assert!(run(7, "").unwrap_err().contains("unknown job"));
    }

    #[test]
    fn the_catalog_lists_every_noise_with_its_defaults() {
        run(JOB_CATALOG, "").unwrap();
        let c = json();
        for name in wangnoise::NoiseKind::NAMES {
            assert_eq!(c["noises"][name]["kind"].as_str(), Some(*name));
        }
    }
}
