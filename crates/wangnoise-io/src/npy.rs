//! NumPy `.npy`: raw little-endian float32, shape `(h, w)` or `(h, w, 3)`.
//!
//! Format (numpy.lib.format): magic `\x93NUMPY`, version bytes, header length (u16 LE for
//! version 1.0, u32 LE for 2.0 and 3.0), then an ASCII Python dict literal padded with spaces
//! and ending in `\n` so the data starts at a multiple of 64 bytes. We write 1.0 and read all.

use std::io::Write;
use std::path::Path;

use crate::error::{IoError, Result};
use crate::image::MapImage;
use crate::map::SizeCheck;

pub(crate) const MAGIC: &[u8; 6] = b"\x93NUMPY";
/// numpy aligns the data to this many bytes so it can be memory-mapped.
const ALIGN: usize = 64;

/// The complete header (magic to `\n`) of a float32 array of this shape.
pub(crate) fn header(height: usize, width: usize, channels: usize) -> Vec<u8> {
    header_of("<f4", height, width, channels)
}

/// A `height x width` uint32 array as a complete `.npy` file (the shader tables of
/// `wangnoise shader --tables-out`).
pub fn encode_u32(height: usize, width: usize, data: &[u32]) -> Vec<u8> {
    assert_eq!(data.len(), height * width, "uint32 array of {height} x {width}");
    let mut out = header_of("<u4", height, width, 1);
    out.extend(data.iter().flat_map(|v| v.to_le_bytes()));
    out
}

fn header_of(descr: &str, height: usize, width: usize, channels: usize) -> Vec<u8> {
    let shape = if channels == 1 { format!("({height}, {width})") } else { format!("({height}, {width}, {channels})") };
    header_with_shape(descr, &shape)
}

/// The complete header of an array of dtype `descr` and `shape` (a Python tuple literal).
pub(crate) fn header_with_shape(descr: &str, shape: &str) -> Vec<u8> {
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // 10 bytes of preamble, the dict, padding spaces and the final newline.
    let unpadded = 10 + dict.len() + 1;
    let padded = unpadded.div_ceil(ALIGN) * ALIGN;
    dict.push_str(&" ".repeat(padded - unpadded));
    dict.push('\n');
    let mut out = Vec::with_capacity(padded);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&[1, 0]);
    // A shape of three usize values keeps the dict far below 65535 bytes.
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

pub(crate) fn encode(mut w: impl Write, path: &Path, img: &MapImage) -> Result<()> {
    img.check()?;
    let io = |e| IoError::io(path, "write", e);
    w.write_all(&header(img.height, img.width, img.channels)).map_err(io)?;
    // In slices, not one copy of the whole image (docs/usage.md's memory estimate).
    let mut bytes = Vec::with_capacity(1 << 16);
    for chunk in img.data.chunks(1 << 14) {
        bytes.clear();
        bytes.extend(chunk.iter().flat_map(|v| v.to_le_bytes()));
        w.write_all(&bytes).map_err(io)?;
    }
    Ok(())
}

/// The header's dict and where the data starts, after the magic, version and length checks.
pub(crate) fn read_header(bytes: &[u8], path: &Path) -> Result<(Vec<(String, Lit)>, usize)> {
    let bad = |problem: String| IoError::bad_file(path, problem);
    if bytes.len() < 10 || &bytes[..6] != MAGIC {
        return Err(bad("not an NPY file (no \\x93NUMPY magic)".into()));
    }
    let (len, start) = match (bytes[6], bytes[7]) {
        (1, 0) => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10usize),
        (2, 0) | (3, 0) if bytes.len() >= 12 => {
            (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12)
        }
        (a, b) => return Err(bad(format!("NPY version {a}.{b}; accepted: 1.0, 2.0, 3.0"))),
    };
    let end = start
        .checked_add(len)
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| bad(format!("NPY header of {len} bytes runs past the end of the file")))?;
    let text = std::str::from_utf8(&bytes[start..end]).map_err(|_| bad("NPY header is not text".into()))?;
    let dict = parse_dict(text).ok_or_else(|| bad(format!("NPY header is not a dict: {text:?}")))?;
    Ok((dict, end))
}

pub(crate) fn decode(bytes: &[u8], size: &SizeCheck) -> Result<MapImage> {
    let path = size.path;
    let bad = |problem: String| IoError::bad_file(path, problem);
    let (dict, end) = read_header(bytes, path)?;
    let get = |key: &str| dict.iter().find(|(k, _)| k == key).map(|(_, v)| v);

    match get("descr") {
        Some(Lit::Str(d)) if d == "<f4" => {}
        other => return Err(bad(format!("NPY dtype {}; accepted: '<f4' (little-endian float32)", show(other)))),
    }
    match get("fortran_order") {
        Some(Lit::Bool(false)) => {}
        other => return Err(bad(format!("NPY fortran_order {}; accepted: False (row-major)", show(other)))),
    }
    let shape: Option<Vec<u64>> = match get("shape") {
        Some(Lit::Tuple(items)) => items
            .iter()
            .map(|i| match i {
                Lit::Int(n) => Some(*n),
                _ => None,
            })
            .collect(),
        _ => None,
    };
    let (h, w, c) = match shape.as_deref() {
        Some(&[h, w]) => (h, w, 1),
        Some(&[h, w, c]) if c == 1 || c == 3 => (h, w, c),
        _ => {
            return Err(bad(format!(
                "NPY shape {}; accepted: (height, width) or (height, width, 3)",
                show(get("shape"))
            )))
        }
    };
    let data = &bytes[end..];
    // Compare sizes before allocating, so a lying header cannot ask for huge memory.
    let want = h.checked_mul(w).and_then(|n| n.checked_mul(c)).and_then(|n| n.checked_mul(4));
    if want != Some(data.len() as u64) {
        return Err(bad(format!(
            "NPY shape ({h}, {w}, {c}) needs {} data bytes, the file holds {}",
            want.map_or("too many".to_string(), |n| n.to_string()),
            data.len()
        )));
    }
    size.check(w, h, c)?;
    let values = data.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
    MapImage::new(w as usize, h as usize, c as usize, values)
}

/// The Python literals an NPY header uses.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Lit {
    Str(String),
    Bool(bool),
    Int(u64),
    Tuple(Vec<Lit>),
}

pub(crate) fn show(v: Option<&Lit>) -> String {
    match v {
        None => "missing".into(),
        Some(Lit::Str(s)) => format!("'{s}'"),
        Some(Lit::Bool(b)) => if *b { "True" } else { "False" }.into(),
        Some(Lit::Int(n)) => n.to_string(),
        Some(Lit::Tuple(items)) => {
            let parts: Vec<String> = items.iter().map(|i| show(Some(i))).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// Parse `{'key': value, ...}` (trailing commas and whitespace allowed, as numpy writes them).
pub(crate) fn parse_dict(text: &str) -> Option<Vec<(String, Lit)>> {
    let mut p = Parser { s: text.as_bytes(), i: 0 };
    p.eat(b'{')?;
    let mut out = Vec::new();
    loop {
        if p.eat(b'}').is_some() {
            break;
        }
        let Lit::Str(key) = p.value()? else {
            return None;
        };
        p.eat(b':')?;
        out.push((key, p.value()?));
        if p.eat(b',').is_none() {
            p.eat(b'}')?;
            break;
        }
    }
    p.skip_ws();
    (p.i == p.s.len()).then_some(out)
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn skip_ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    /// Skip whitespace, then consume `c` if it is next.
    fn eat(&mut self, c: u8) -> Option<()> {
        self.skip_ws();
        (self.s.get(self.i) == Some(&c)).then(|| self.i += 1)
    }

    fn value(&mut self) -> Option<Lit> {
        self.skip_ws();
        let c = *self.s.get(self.i)?;
        match c {
            b'\'' | b'"' => {
                let start = self.i + 1;
                let len = self.s[start..].iter().position(|&b| b == c)?;
                self.i = start + len + 1;
                Some(Lit::Str(String::from_utf8(self.s[start..start + len].to_vec()).ok()?))
            }
            b'(' => {
                self.i += 1;
                let mut items = Vec::new();
                loop {
                    if self.eat(b')').is_some() {
                        break;
                    }
                    items.push(self.value()?);
                    if self.eat(b',').is_none() {
                        self.eat(b')')?;
                        break;
                    }
                }
                Some(Lit::Tuple(items))
            }
            b'0'..=b'9' => {
                let start = self.i;
                while self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
                    self.i += 1;
                }
                std::str::from_utf8(&self.s[start..self.i]).ok()?.parse().ok().map(Lit::Int)
            }
            _ => {
                for (word, b) in [("True", true), ("False", false)] {
                    if self.s[self.i..].starts_with(word.as_bytes()) {
                        self.i += word.len();
                        return Some(Lit::Bool(b));
                    }
                }
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_follows_the_format_rules() {
        for (h, w, c) in [(512, 512, 1), (7, 1000000, 3), (1, 1, 1)] {
            let hdr = header(h, w, c);
            assert_eq!(&hdr[..6], MAGIC);
            assert_eq!(&hdr[6..8], &[1, 0], "version 1.0");
            let len = u16::from_le_bytes([hdr[8], hdr[9]]) as usize;
            assert_eq!(hdr.len(), 10 + len);
            assert_eq!(hdr.len() % 64, 0, "data must start at a multiple of 64");
            assert_eq!(*hdr.last().unwrap(), b'\n');
            let text = std::str::from_utf8(&hdr[10..]).unwrap();
            assert!(text.is_ascii());
            let shape = if c == 1 { format!("({h}, {w})") } else { format!("({h}, {w}, {c})") };
            assert!(text.starts_with(&format!("{{'descr': '<f4', 'fortran_order': False, 'shape': {shape}, }}")));
            let dict = parse_dict(text).unwrap();
            assert_eq!(dict[0], ("descr".into(), Lit::Str("<f4".into())));
            assert_eq!(dict[1], ("fortran_order".into(), Lit::Bool(false)));
        }
    }

    #[test]
    fn parses_numpy_variants() {
        // numpy's own spelling of a 1-tuple and a version-2 style dict without trailing comma.
        let d = parse_dict("{'descr': '<f4', 'fortran_order': False, 'shape': (3,)}").unwrap();
        assert_eq!(d[2].1, Lit::Tuple(vec![Lit::Int(3)]));
        assert!(parse_dict("{'a': 1} junk").is_none());
        assert!(parse_dict("{'a' 1}").is_none());
        assert!(parse_dict("{'shape': (2, x)}").is_none());
    }

    #[test]
    fn rejects_other_dtypes_orders_and_lengths() {
        let p = &SizeCheck { path: Path::new("t.npy"), file_len: 0, limit: u64::MAX, expect: None };
        let with = |dict: &str, data: usize| {
            let mut b = MAGIC.to_vec();
            b.extend_from_slice(&[1, 0]);
            b.extend_from_slice(&(dict.len() as u16).to_le_bytes());
            b.extend_from_slice(dict.as_bytes());
            b.resize(b.len() + data, 0);
            decode(&b, p).map(|_| ()).map_err(|e| e.to_string())
        };
        let ok = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }\n";
        assert!(with(ok, 24).is_ok());
        let e = with(ok, 20).unwrap_err();
        assert!(e.contains("needs 24") && e.contains("holds 20"), "{e}");
        let e = with(&ok.replace("<f4", "<f8"), 24).unwrap_err();
        assert!(e.contains("'<f8'") && e.contains("float32"), "{e}");
        let e = with(&ok.replace("False", "True"), 24).unwrap_err();
        assert!(e.contains("fortran_order True"), "{e}");
        let e = with(&ok.replace("(2, 3)", "(2, 3, 4)"), 96).unwrap_err();
        assert!(e.contains("(2, 3, 4)"), "{e}");
        let e = decode(b"\x89PNG\r\n\x1a\n....", p).unwrap_err().to_string();
        assert!(e.contains("t.npy") && e.contains("magic"), "{e}");
        // A header claiming an enormous shape fails on length, without allocating.
        let huge = ok.replace("(2, 3)", "(4000000000, 4000000000, 3)");
        assert!(with(&huge, 24).is_err());
    }
}
