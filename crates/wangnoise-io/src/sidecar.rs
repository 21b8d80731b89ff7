//! The JSON sidecar (docs/formats.md): everything a consumer needs to use a map without this
//! program. The field names are fixed by the design; callers may add fields through `extra`.

use std::fmt;
use std::io;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use wangnoise::field::TilingSpec;
use wangnoise::tiling::{CornerLayout, TileKind, WeiLayout, MAX_COLORS};

use crate::error::{IoError, Result};
use crate::format::Format;
use crate::value::ValueRange;

/// `format` of every sidecar.
pub const SIDECAR_FORMAT: &str = "wangnoise-map";
/// The one `version` this crate writes and reads. Version 2: seeds enter every hash through a
/// mixer and the Perlin family names its 2D gradient set, so a version-1 sidecar's parameters
/// no longer reproduce its image.
pub const SIDECAR_VERSION: u32 = 2;

/// What a reader accepts as `version`, for messages.
const VERSION_ACCEPTED: &str = "2, the only version this program knows (a version-1 map was made by an \
     older wangnoise whose noise values for the same seed differ: generate it again)";
/// `layout` of every map: Wei's (2004) arrangement of the complete tile set.
pub const LAYOUT_WEI2004: &str = "wei2004";
/// `layout` of a map of corner tiles: the de Bruijn torus of vertex colors
/// (`wangnoise::tiling::corner`).
pub const LAYOUT_CORNER_TORUS: &str = "corner-torus";
/// The fields the design fixes (and `image`, `image_crc32`); `extra` must not repeat them.
pub const STANDARD_FIELDS: [&str; 17] = [
    "format",
    "version",
    "image",
    "image_crc32",
    "noise",
    "seed",
    "colors",
    "tile_size",
    "cell_size",
    "band",
    "layout",
    "width",
    "height",
    "value",
    "tiles",
    "tile_kind",
    "variants",
];

/// How stored numbers map back to noise values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValueInfo {
    /// "png8", "png16" (quantised over `[min, max]`), "exr-f32" or "npy-f32" (identity).
    pub encoding: String,
    /// For PNG the range quantised; for float formats informative (the range of the values).
    pub min: f64,
    pub max: f64,
}

/// `value.encoding` of engine textures (`.ktx2`, `.dds`, written with the `engine` feature):
/// the texel format's (docs/formats.md, "Engine textures").
pub const TEXTURE_ENCODINGS: [&str; 6] =
    ["r16-unorm", "r32-float", "rgba8-unorm", "bc4-unorm", "bc6h-ufloat", "bc7-unorm"];

impl ValueInfo {
    pub fn format(&self) -> Result<Format> {
        if TEXTURE_ENCODINGS.contains(&self.encoding.as_str()) {
            return Err(IoError::field(
                "value.encoding",
                format!("{:?}", self.encoding),
                "an image this program reads (png8, png16, exr-f32, npy-f32): this map is an engine texture \
                 (KTX2/DDS) for a renderer; use a map written as .png, .exr or .npy (`wangnoise generate` \
                 makes both from the same parameters)",
            ));
        }
        Format::from_encoding(&self.encoding)
    }

    pub fn range(&self) -> Result<ValueRange> {
        ValueRange::new(self.min, self.max)
    }
}

/// One tile of the map: its place (column, row) and its edge colors; for corner tiles also
/// its corner colors, and then an edge's color is the pair of its corners `a K + b` (north to
/// south, west to east), as the addressing keys it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TileEntry {
    pub col: u32,
    pub row: u32,
    pub w: u32,
    pub e: u32,
    pub n: u32,
    pub s: u32,
    #[serde(flatten, default, skip_serializing_if = "Option::is_none")]
    pub corners: Option<CornerColors>,
    /// With tile variants, which copy of the tile set holds this entry (absent: 0); `col`
    /// counts across all copies.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub variant: u32,
}

fn is_zero(v: &u32) -> bool {
    *v == 0
}

fn is_one(v: &u32) -> bool {
    *v == 1
}

fn one() -> u32 {
    1
}

/// `entries` (one copy's, row by row) for `variants` copies side by side: row by row across
/// the copies, each entry's `col` moved to its copy.
pub fn variant_entries(entries: &[TileEntry], side: u32, variants: u32) -> Vec<TileEntry> {
    entries
        .chunks(side as usize)
        .flat_map(|row| {
            (0..variants)
                .flat_map(move |v| row.iter().map(move |t| TileEntry { col: t.col + v * side, variant: v, ..*t }))
        })
        .collect()
}

/// The four corner colors of a corner tile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CornerColors {
    pub nw: u32,
    pub ne: u32,
    pub sw: u32,
    pub se: u32,
}

impl fmt::Display for TileEntry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{{col {}, row {}, w {}, e {}, n {}, s {}", self.col, self.row, self.w, self.e, self.n, self.s)?;
        if let Some(c) = self.corners {
            write!(f, ", nw {}, ne {}, sw {}, se {}", c.nw, c.ne, c.sw, c.se)?;
        }
        if self.variant > 0 {
            write!(f, ", variant {}", self.variant)?;
        }
        f.write_str("}")
    }
}

/// Every tile of the complete set at its place in Wei's layout, row by row.
pub fn tile_entries(layout: &WeiLayout) -> Vec<TileEntry> {
    layout
        .tiles()
        .into_iter()
        .map(|(col, row, t)| TileEntry { col, row, w: t.w, e: t.e, n: t.n, s: t.s, corners: None, variant: 0 })
        .collect()
}

/// Every corner tile at its place in the corner layout, row by row.
pub fn corner_tile_entries(layout: &CornerLayout) -> Vec<TileEntry> {
    let (k, side) = (layout.colors(), layout.side());
    (0..side)
        .flat_map(|row| (0..side).map(move |col| (col, row)))
        .map(|(col, row)| {
            let t = layout.tile_at(col, row);
            let corners = Some(CornerColors { nw: t.nw, ne: t.ne, sw: t.sw, se: t.se });
            let (w, e, n, s) = (t.nw * k + t.sw, t.ne * k + t.se, t.nw * k + t.ne, t.sw * k + t.se);
            TileEntry { col, row, w, e, n, s, corners, variant: 0 }
        })
        .collect()
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    pub format: String,
    pub version: u32,
    /// The image file's name, relative to the sidecar; absent means "same stem".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<String>,
    /// CRC-32 (IEEE) of the image file's bytes, written by [`crate::write_map`]: a reader
    /// refuses an image that is not the one this sidecar was written with (a pair broken by a
    /// writer killed between its two renames, or an image replaced by hand).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image_crc32: Option<u32>,
    /// Every parameter that shaped the values (an object, filled by the caller).
    pub noise: Value,
    pub seed: u32,
    pub colors: u32,
    pub tile_size: u32,
    pub cell_size: u32,
    pub band: u32,
    pub layout: String,
    /// Edge tiles (absent) or corner tiles (`"corner"`).
    #[serde(default, skip_serializing_if = "is_edge")]
    pub tile_kind: TileKind,
    /// Tile variants `V` (absent: 1): the map holds `V` copies of the tile set side by side,
    /// `width = V K^2 S`.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub variants: u32,
    pub width: u32,
    pub height: u32,
    pub value: ValueInfo,
    /// Other fields callers add ("fractal", "octaves", "channels"...); written before `tiles`
    /// so the long list comes last.
    #[serde(flatten)]
    pub extra: Map<String, Value>,
    pub tiles: Vec<TileEntry>,
}

impl Sidecar {
    /// A sidecar for a map with these parameters; fills `tiles`, `layout`, `format` and
    /// `version`, and validates the result.
    #[allow(clippy::too_many_arguments)] // the design's fields, one by one
    pub fn new(
        noise: Value,
        seed: u32,
        colors: u32,
        tile_size: u32,
        cell_size: u32,
        band: u32,
        width: u32,
        height: u32,
        encoding: Format,
        range: ValueRange,
    ) -> Result<Sidecar> {
        let layout = wei_layout(colors)?;
        let sidecar = Sidecar {
            format: SIDECAR_FORMAT.into(),
            version: SIDECAR_VERSION,
            image: None,
            image_crc32: None,
            noise,
            seed,
            colors,
            tile_size,
            cell_size,
            band,
            layout: LAYOUT_WEI2004.into(),
            tile_kind: TileKind::Edge,
            variants: 1,
            width,
            height,
            value: ValueInfo { encoding: encoding.encoding().into(), min: range.min(), max: range.max() },
            extra: Map::new(),
            tiles: tile_entries(&layout),
        };
        sidecar.validate()?;
        Ok(sidecar)
    }

    /// The same sidecar for a map of `kind` tiles: its layout, tile kind and tile list.
    pub fn with_tile_kind(mut self, kind: TileKind) -> Result<Sidecar> {
        self.tile_kind = kind;
        self.layout = match kind {
            TileKind::Edge => LAYOUT_WEI2004.into(),
            TileKind::Corner => LAYOUT_CORNER_TORUS.into(),
        };
        self.tiles = self.expected_tiles()?;
        self.validate()?;
        Ok(self)
    }

    /// The same sidecar for a map of `variants` copies of the tile set: its width and tiles.
    pub fn with_variants(mut self, variants: u32) -> Result<Sidecar> {
        self.variants = variants;
        self.width = variants.saturating_mul(self.height);
        self.tiles = self.expected_tiles()?;
        self.validate()?;
        Ok(self)
    }

    /// The entries of every tile of the map, row by row, for its kind and variants.
    fn expected_tiles(&self) -> Result<Vec<TileEntry>> {
        let layout = wei_layout(self.colors)?;
        wangnoise::tiling::check_variants(self.variants).map_err(|_| {
            IoError::field("variants", self.variants, format!("1 to {}", wangnoise::tiling::MAX_VARIANTS))
        })?;
        let one = match self.tile_kind {
            TileKind::Edge => tile_entries(&layout),
            TileKind::Corner => corner_tile_entries(&corner_layout(self.colors)?),
        };
        Ok(variant_entries(&one, layout.side(), self.variants))
    }

    /// The tiling the map was made with.
    pub fn tiling(&self) -> TilingSpec {
        TilingSpec {
            colors: self.colors,
            tile_size: self.tile_size,
            band: Some(self.band),
            kind: self.tile_kind,
            variants: self.variants,
        }
    }

    /// Check every fact a consumer relies on. Errors name the field, its value and what is
    /// expected.
    pub fn validate(&self) -> Result<()> {
        if self.format != SIDECAR_FORMAT {
            return Err(IoError::field("format", format!("{:?}", self.format), format!("{SIDECAR_FORMAT:?}")));
        }
        if self.version != SIDECAR_VERSION {
            return Err(IoError::field("version", self.version, VERSION_ACCEPTED));
        }
        let want = match self.tile_kind {
            TileKind::Edge => LAYOUT_WEI2004,
            TileKind::Corner => LAYOUT_CORNER_TORUS,
        };
        if self.layout != want {
            return Err(IoError::field(
                "layout",
                format!("{:?}", self.layout),
                format!("{want:?} for tile_kind {:?}", self.tile_kind.name()),
            ));
        }
        let layout = wei_layout(self.colors)?;
        let entries = self.expected_tiles()?;
        if !self.noise.is_object() {
            return Err(IoError::field(
                "noise",
                short_json(&self.noise),
                "an object of the parameters that shaped the values",
            ));
        }
        if self.tile_size == 0 {
            return Err(IoError::field("tile_size", 0, "at least 1 pixel"));
        }
        if self.tile_size.checked_rem(self.cell_size) != Some(0) {
            return Err(IoError::field(
                "cell_size",
                self.cell_size,
                format!("a divisor of tile_size {}", self.tile_size),
            ));
        }
        let cells = self.tile_size / self.cell_size;
        if self.band as u64 * 2 > cells as u64 {
            return Err(IoError::field(
                "band",
                self.band,
                format!(
                    "at most {} cells: the bands of opposite edges of a {cells}-cell tile must not overlap",
                    cells / 2
                ),
            ));
        }
        let side = self.colors as u64 * self.colors as u64 * self.tile_size as u64;
        let v = self.variants as u64;
        for (name, got, want, what) in [
            ("width", self.width, v * side, format!("variants * colors^2 * tile_size = {v} * ")),
            ("height", self.height, side, "colors^2 * tile_size = ".to_string()),
        ] {
            if got as u64 != want {
                return Err(IoError::field(
                    name,
                    got,
                    format!("{what}{}^2 * {} = {want}", self.colors, self.tile_size),
                ));
            }
        }
        if Format::from_encoding(&self.value.encoding).is_err()
            && !TEXTURE_ENCODINGS.contains(&self.value.encoding.as_str())
        {
            return Err(IoError::field(
                "value.encoding",
                format!("{:?}", self.value.encoding),
                format!("one of \"png8\", \"png16\", \"exr-f32\", \"npy-f32\" or a texture's {TEXTURE_ENCODINGS:?}"),
            ));
        }
        if let Some(mips) = self.extra.get("mips") {
            let most = self.tile_size.trailing_zeros() + 1;
            let levels = mips.get("levels").and_then(Value::as_u64);
            if !matches!(levels, Some(n) if n >= 1 && n <= most as u64) {
                return Err(IoError::field(
                    "mips.levels",
                    short_json(mips.get("levels").unwrap_or(&Value::Null)),
                    format!(
                        "1 to {most} for tile_size {} (a level keeps a whole number of texels a tile)",
                        self.tile_size
                    ),
                ));
            }
            if mips.get("filter").and_then(Value::as_str) != Some("box") {
                return Err(IoError::field(
                    "mips.filter",
                    short_json(mips.get("filter").unwrap_or(&Value::Null)),
                    "\"box\"",
                ));
            }
        }
        for (name, v) in [("value.min", self.value.min), ("value.max", self.value.max)] {
            if !v.is_finite() {
                return Err(IoError::field(name, v, "a finite number"));
            }
        }
        if self.value.min > self.value.max {
            return Err(IoError::field("value.max", self.value.max, format!("at least value.min {}", self.value.min)));
        }
        if let Some(name) = &self.image {
            // A plain name in the sidecar's own folder: `..` or a path could point anywhere.
            let mut parts = Path::new(name).components();
            let plain = matches!(parts.next(), Some(std::path::Component::Normal(_))) && parts.next().is_none();
            if !plain || name.contains(['/', '\\']) {
                return Err(IoError::field(
                    "image",
                    format!("{name:?}"),
                    "a plain file name relative to the sidecar, in its folder (no folders, no `..`)",
                ));
            }
        }
        if let Some(key) = self.extra.keys().find(|k| STANDARD_FIELDS.contains(&k.as_str())) {
            return Err(IoError::field(key.clone(), "given twice (also in `extra`)", "each standard field once"));
        }
        self.validate_tiles(layout.side(), &entries)
    }

    /// `want` holds the map's entries row by row (`V K^2` a row with variants).
    fn validate_tiles(&self, side: u32, want: &[TileEntry]) -> Result<()> {
        let columns = side * self.variants;
        let count = (columns * side) as usize;
        if self.tiles.len() != count {
            return Err(IoError::field(
                "tiles",
                format!("a list of {} entries", self.tiles.len()),
                format!(
                    "{count} entries, one per tile of {} copies of the complete set of {}^4",
                    self.variants, self.colors
                ),
            ));
        }
        let mut seen = vec![false; count];
        for (i, t) in self.tiles.iter().enumerate() {
            let name = format!("tiles[{i}]");
            if t.col >= columns || t.row >= side {
                return Err(IoError::field(
                    name,
                    t,
                    format!("col below {columns} and row below {side} (the map is {columns}x{side} tiles)"),
                ));
            }
            let want = &want[(t.row * columns + t.col) as usize];
            if t != want {
                let whose = match self.tile_kind {
                    TileKind::Edge => "Wei 2004",
                    TileKind::Corner => "the corner tiles' torus",
                };
                return Err(IoError::field(name, t, format!("{want} at col {} row {} ({whose})", t.col, t.row)));
            }
            let slot = &mut seen[(t.row * columns + t.col) as usize];
            if *slot {
                return Err(IoError::field(name, t, "each map place listed once"));
            }
            *slot = true;
        }
        Ok(())
    }

    /// The sidecar as JSON text: one top-level field per line, one tile per line.
    pub fn to_json_string(&self) -> Result<String> {
        let mut ser = serde_json::Serializer::with_formatter(Vec::new(), SidecarFormatter::default());
        self.serialize(&mut ser)
            .map_err(|e| IoError::invalid("sidecar", "(in memory)", format!("cannot be written as JSON: {e}")))?;
        let mut text = String::from_utf8(ser.into_inner())
            .map_err(|e| IoError::invalid("sidecar", "(in memory)", format!("not UTF-8: {e}")))?;
        text.push('\n');
        Ok(text)
    }

    /// Parse sidecar text. Checks the JSON shape field by field (so an error names the field)
    /// but not the facts; call [`validate`](Self::validate) for those.
    pub fn from_json_str(text: &str) -> Result<Sidecar> {
        let v: Value = serde_json::from_str(text)
            .map_err(|e| IoError::invalid("sidecar text", "(not JSON)", format!("expected JSON: {e}")))?;
        Sidecar::from_json_value(v)
    }

    pub fn from_json_value(v: Value) -> Result<Sidecar> {
        check_shape(&v)?;
        serde_json::from_value(v).map_err(|e| IoError::field("(sidecar)", e, "the fields of docs/formats.md"))
    }
}

fn is_edge(kind: &TileKind) -> bool {
    *kind == TileKind::Edge
}

fn corner_layout(colors: u32) -> Result<CornerLayout> {
    CornerLayout::new(colors).map_err(|_| {
        IoError::field("colors", colors, "2 or an odd count from 3 to 15 corner colors (tile_kind \"corner\")")
    })
}

fn wei_layout(colors: u32) -> Result<WeiLayout> {
    WeiLayout::new(colors).map_err(|_| IoError::field("colors", colors, format!("2 to {MAX_COLORS} edge colors")))
}

/// A JSON value, shortened for an error message.
fn short_json(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 60 {
        format!("{}...", s.chars().take(57).collect::<String>())
    } else {
        s
    }
}

#[derive(Clone, Copy)]
enum Kind {
    Str,
    U32,
    Num,
    Obj,
    Arr,
}

impl Kind {
    fn matches(self, v: &Value) -> bool {
        match self {
            Kind::Str => v.is_string(),
            Kind::U32 => v.as_u64().is_some_and(|n| n <= u32::MAX as u64),
            Kind::Num => v.is_number(),
            Kind::Obj => v.is_object(),
            Kind::Arr => v.is_array(),
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Kind::Str => "a string",
            Kind::U32 => "an integer from 0 to 4294967295",
            Kind::Num => "a number",
            Kind::Obj => "an object",
            Kind::Arr => "a list",
        }
    }
}

fn check_fields(obj: &Map<String, Value>, prefix: &str, fields: &[(&str, Kind)]) -> Result<()> {
    for &(name, kind) in fields {
        let full = format!("{prefix}{name}");
        match obj.get(name) {
            None => return Err(IoError::field(full, "missing", kind.describe())),
            Some(v) if !kind.matches(v) => return Err(IoError::field(full, short_json(v), kind.describe())),
            Some(_) => {}
        }
    }
    Ok(())
}

/// Field-by-field type check, so a wrong type is reported by field name (serde's own messages
/// give only a position).
fn check_shape(v: &Value) -> Result<()> {
    use Kind::*;
    let obj = v.as_object().ok_or_else(|| IoError::field("(top level)", short_json(v), "a JSON object"))?;
    // Format and version first: a file of another kind or version fails on that, not on
    // whatever field it happens to lack.
    check_fields(obj, "", &[("format", Str), ("version", U32)])?;
    if obj["format"] != SIDECAR_FORMAT {
        return Err(IoError::field("format", &obj["format"], format!("{SIDECAR_FORMAT:?}")));
    }
    if obj["version"] != SIDECAR_VERSION {
        return Err(IoError::field("version", &obj["version"], VERSION_ACCEPTED));
    }
    check_fields(
        obj,
        "",
        &[
            ("noise", Obj),
            ("seed", U32),
            ("colors", U32),
            ("tile_size", U32),
            ("cell_size", U32),
            ("band", U32),
            ("layout", Str),
            ("width", U32),
            ("height", U32),
            ("value", Obj),
            ("tiles", Arr),
        ],
    )?;
    if let Some(kind) = obj.get("tile_kind") {
        if !kind.as_str().is_some_and(|k| TileKind::NAMES.contains(&k)) {
            return Err(IoError::field("tile_kind", short_json(kind), "\"edge\" or \"corner\""));
        }
    }
    if let Some(img) = obj.get("image") {
        if !img.is_string() {
            return Err(IoError::field("image", short_json(img), Str.describe()));
        }
    }
    if let Some(crc) = obj.get("image_crc32") {
        if crc.as_u64().is_none_or(|c| c > u32::MAX as u64) {
            return Err(IoError::field("image_crc32", short_json(crc), U32.describe()));
        }
    }
    if let Some(value) = obj["value"].as_object() {
        check_fields(value, "value.", &[("encoding", Str), ("min", Num), ("max", Num)])?;
    }
    if let Some(tiles) = obj["tiles"].as_array() {
        for (i, t) in tiles.iter().enumerate() {
            let t =
                t.as_object().ok_or_else(|| IoError::field(format!("tiles[{i}]"), short_json(t), Obj.describe()))?;
            let fields = ["col", "row", "w", "e", "n", "s"].map(|f| (f, U32));
            check_fields(t, &format!("tiles[{i}]."), &fields)?;
            if obj.get("tile_kind").and_then(Value::as_str) == Some("corner") {
                check_fields(t, &format!("tiles[{i}]."), &["nw", "ne", "sw", "se"].map(|f| (f, U32)))?;
            }
        }
    }
    Ok(())
}

/// serde_json formatter that breaks lines only in the two outer levels: the top-level fields,
/// and the entries of `tiles`, `noise` and `value`. Deeper values stay on one line.
#[derive(Default)]
struct SidecarFormatter {
    depth: usize,
    has_value: bool,
}

const PRETTY_DEPTH: usize = 2;

impl SidecarFormatter {
    fn newline<W: ?Sized + io::Write>(&self, w: &mut W) -> io::Result<()> {
        w.write_all(b"\n")?;
        for _ in 0..self.depth {
            w.write_all(b"  ")?;
        }
        Ok(())
    }

    fn open<W: ?Sized + io::Write>(&mut self, w: &mut W, c: &[u8]) -> io::Result<()> {
        self.depth += 1;
        self.has_value = false;
        w.write_all(c)
    }

    fn close<W: ?Sized + io::Write>(&mut self, w: &mut W, c: &[u8]) -> io::Result<()> {
        let pretty = self.depth <= PRETTY_DEPTH;
        self.depth -= 1;
        if pretty && self.has_value {
            self.newline(w)?;
        }
        w.write_all(c)
    }

    fn item<W: ?Sized + io::Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if self.depth <= PRETTY_DEPTH {
            if !first {
                w.write_all(b",")?;
            }
            self.newline(w)
        } else if !first {
            w.write_all(b", ")
        } else {
            Ok(())
        }
    }
}

impl serde_json::ser::Formatter for SidecarFormatter {
    fn begin_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open(w, b"[")
    }
    fn end_array<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.close(w, b"]")
    }
    fn begin_array_value<W: ?Sized + io::Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.item(w, first)
    }
    fn end_array_value<W: ?Sized + io::Write>(&mut self, _w: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }
    fn begin_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open(w, b"{")
    }
    fn end_object<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.close(w, b"}")
    }
    fn begin_object_key<W: ?Sized + io::Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.item(w, first)
    }
    fn begin_object_value<W: ?Sized + io::Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }
    fn end_object_value<W: ?Sized + io::Write>(&mut self, _w: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn sample() -> Sidecar {
        Sidecar::new(
            json!({"kind": "perlin", "octaves": [1, 2]}),
            7,
            2,
            128,
            16,
            0,
            512,
            512,
            Format::Png16,
            ValueRange::new(-1.0, 1.0).unwrap(),
        )
        .unwrap()
    }

    #[test]
    fn json_round_trips_and_reads_well() {
        let mut s = sample();
        s.extra.insert("fractal".into(), json!("fbm"));
        let text = s.to_json_string().unwrap();
        assert_eq!(Sidecar::from_json_str(&text).unwrap(), s);
        // One field per line, tiles one per line, nested values on one line.
        assert!(text.starts_with("{\n  \"format\": \"wangnoise-map\",\n  \"version\": 2,\n"), "{text}");
        assert!(text.contains("\n    {\"col\": 0, \"row\": 0, \"w\": 0, \"e\": 0, \"n\": 0, \"s\": 0},\n"), "{text}");
        assert!(text.contains("\"octaves\": [1, 2]"), "{text}");
        assert!(text.contains("\"min\": -1.0"), "{text}");
        assert!(text.ends_with("\n  ]\n}\n"), "{text}");
        // The extra field comes before the long tile list.
        assert!(text.find("\"fractal\"").unwrap() < text.find("\"tiles\"").unwrap());
        // Empty containers stay compact.
        s.noise = json!({});
        let text = s.to_json_string().unwrap();
        assert!(text.contains("\"noise\": {},"), "{text}");
    }

    #[test]
    fn tiles_are_weis_layout() {
        let s = sample();
        assert_eq!(s.tiles.len(), 16);
        // K = 2: pair order 00, 01, 11, 10; column P(W, E), row P(N, S).
        assert_eq!(s.tiles[1], TileEntry { col: 1, row: 0, w: 0, e: 1, n: 0, s: 0, corners: None, variant: 0 });
        assert_eq!(s.tiles[4 * 3 + 2], TileEntry { col: 2, row: 3, w: 1, e: 1, n: 1, s: 0, corners: None, variant: 0 });
    }

    /// A sidecar of a map with tile variants lists every copy's tiles (the second copy's
    /// columns after the first's, each entry with its variant), round-trips, and refuses a
    /// width that is not `V K^2 S`, a missing variant and a variant count out of range.
    #[test]
    fn variants_list_every_copy() {
        let s = sample().with_tile_kind(TileKind::Corner).unwrap().with_variants(3).unwrap();
        assert_eq!((s.variants, s.width, s.height, s.tiles.len()), (3, 3 * 512, 512, 48));
        assert_eq!((s.tiles[5].col, s.tiles[5].variant), (5, 1));
        assert_eq!(s.tiles[5].corners, s.tiles[1].corners, "the copies hold the same tiles");
        let back = Sidecar::from_json_str(&s.to_json_string().unwrap()).unwrap();
        assert_eq!(back, s);
        let mut wide = s.clone();
        wide.width = 512;
        let e = wide.validate().unwrap_err().to_string();
        assert!(e.contains("width") && e.contains("variants * colors^2 * tile_size = 3 * 2^2 * 128 = 1536"), "{e}");
        let mut unmarked = s.clone();
        unmarked.tiles[5].variant = 0;
        assert!(unmarked.validate().unwrap_err().to_string().contains("tiles[5]"));
        let e = sample().with_variants(0).unwrap_err().to_string();
        assert!(e.contains("variants") && e.contains("1 to 64"), "{e}");
    }

    /// A corner-tile sidecar lists every corner tile once with its four corner colors, as the
    /// corner layout holds them, and its edges as corner pairs; it round-trips, and a wrong
    /// corner or a tile kind the layout does not match is refused by field.
    #[test]
    fn corner_tiles_are_the_corner_layout() {
        for k in [2u32, 3] {
            let side = k * k * 32;
            let s =
                Sidecar::new(json!({}), 1, k, 32, 8, 0, side, side, Format::Npy, ValueRange::new(-1.0, 1.0).unwrap())
                    .unwrap()
                    .with_tile_kind(TileKind::Corner)
                    .unwrap();
            assert_eq!((s.layout.as_str(), s.tiles.len()), (LAYOUT_CORNER_TORUS, k.pow(4) as usize));
            let layout = CornerLayout::new(k).unwrap();
            let mut seen = std::collections::HashSet::new();
            for t in &s.tiles {
                let c = t.corners.unwrap();
                let want = layout.tile_at(t.col, t.row);
                assert_eq!([c.nw, c.ne, c.sw, c.se], [want.nw, want.ne, want.sw, want.se]);
                assert_eq!([t.w, t.n], [c.nw * k + c.sw, c.nw * k + c.ne]);
                assert!(seen.insert([c.nw, c.ne, c.sw, c.se]), "K={k}: {t} twice");
            }
            let text = s.to_json_string().unwrap();
            assert!(text.contains("\"tile_kind\": \"corner\"") && text.contains("\"nw\": "), "{text}");
            assert_eq!(Sidecar::from_json_str(&text).unwrap(), s);
            assert_eq!(s.tiling().kind, TileKind::Corner);
            let mut bad = s.clone();
            bad.tiles[3].corners.as_mut().unwrap().se ^= 1;
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains("`tiles[3]`") && e.contains("corner tiles' torus"), "{e}");
            let mut bad = s.clone();
            bad.layout = LAYOUT_WEI2004.into();
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains("`layout`") && e.contains("corner-torus"), "{e}");
            let v: Value = serde_json::from_str(&text.replace("\"corner\"", "\"corners\"")).unwrap();
            let e = Sidecar::from_json_value(v).unwrap_err().to_string();
            assert!(e.contains("`tile_kind`") && e.contains("\"edge\" or \"corner\""), "{e}");
        }
        // Edge-tile sidecars carry neither the kind nor corner colors.
        let text = sample().to_json_string().unwrap();
        assert!(!text.contains("tile_kind") && !text.contains("\"nw\""), "{text}");
        let e = Sidecar::new(json!({}), 1, 4, 32, 8, 0, 512, 512, Format::Npy, ValueRange::new(-1.0, 1.0).unwrap())
            .unwrap()
            .with_tile_kind(TileKind::Corner)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`colors` is 4") && e.contains("2 or an odd count"), "{e}");
    }

    #[test]
    fn shape_errors_name_the_field() {
        let good: Value = serde_json::from_str(&sample().to_json_string().unwrap()).unwrap();
        let with = |f: &dyn Fn(&mut Value)| {
            let mut v = good.clone();
            f(&mut v);
            Sidecar::from_json_value(v).unwrap_err().to_string()
        };
        let e = with(&|v| v["seed"] = json!("7"));
        assert!(e.contains("`seed`") && e.contains("\"7\"") && e.contains("integer"), "{e}");
        let e = with(&|v| {
            v.as_object_mut().unwrap().remove("tiles");
        });
        assert!(e.contains("`tiles` is missing"), "{e}");
        let e = with(&|v| v["tiles"][3]["n"] = json!(-1));
        assert!(e.contains("`tiles[3].n` is -1"), "{e}");
        let e = with(&|v| v["value"]["min"] = json!("low"));
        assert!(e.contains("`value.min`"), "{e}");
        let e = with(&|v| v["version"] = json!(1));
        assert!(e.contains("`version` is 1") && e.contains("generate it again"), "{e}");
        let e = with(&|v| v["format"] = json!("png"));
        assert!(e.contains("`format`") && e.contains("wangnoise-map"), "{e}");
        let e = Sidecar::from_json_str("[1]").unwrap_err().to_string();
        assert!(e.contains("JSON object"), "{e}");
        let e = Sidecar::from_json_str("{nope").unwrap_err().to_string();
        assert!(e.contains("JSON"), "{e}");
    }
}
