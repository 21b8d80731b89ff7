//! The expression language of recipes: arithmetic on named maps, evaluated pixel by pixel.
//!
//! ```text
//! expr  := term (('+' | '-') term)*
//! term  := unary (('*' | '/') unary)*
//! unary := '-' unary | atom
//! atom  := NUMBER | '#rrggbb' | NAME | NAME '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//!
//! A value is a scalar or a color (three channels); arithmetic between a scalar and a color
//! applies the scalar to every channel. Functions: `sin cos abs sqrt floor fract` (per
//! channel), `min max pow` (two arguments), `clamp(x, lo, hi)`, `mix(a, b, t)`,
//! `smoothstep(e0, e1, x)`, `rgb(r, g, b)`, `luma(color)`, and every color ramp of the
//! recipe, called with a scalar. Every function is pointwise: no expression can read another
//! pixel or the pixel's position, which is why a recipe's result keeps the Wang map's layout.

use crate::error::{Error, Result};

/// A parsed expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A number.
    Num(f32),
    /// A color `#rrggbb`, each channel in `[0, 1]`.
    Color([f32; 3]),
    /// A map, value or pattern by name.
    Name(String),
    /// `-e`.
    Neg(Box<Expr>),
    /// `a op b`.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// `f(args...)`: a built-in function ([`FUNCTIONS`]) or a color ramp.
    Call(String, Vec<Expr>),
}

/// An arithmetic operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`.
    Div,
}

/// The built-in functions and their argument counts.
pub const FUNCTIONS: &[(&str, usize)] = &[
    ("sin", 1),
    ("cos", 1),
    ("abs", 1),
    ("sqrt", 1),
    ("floor", 1),
    ("fract", 1),
    ("min", 2),
    ("max", 2),
    ("pow", 2),
    ("clamp", 3),
    ("mix", 3),
    ("smoothstep", 3),
    ("rgb", 3),
    ("luma", 1),
];

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f32),
    Color([f32; 3]),
    Name(String),
    Op(char),
}

/// Deepest expression tree accepted (a flat sum of n terms is n levels deep).
pub const MAX_DEPTH: usize = 128;
/// Most tokens in one expression.
pub const MAX_TOKENS: usize = 4096;
/// Longest expression source, in bytes.
pub const MAX_LEN: usize = 16384;

fn bad(src: &str, what: impl Into<String>) -> Error {
    // Long sources are cut in the message; the problem is said after it.
    let shown = match src.char_indices().nth(120) {
        Some((at, _)) => format!("\"{}...\" ({} bytes)", &src[..at], src.len()),
        None => format!("\"{src}\""),
    };
    Error::invalid("recipe expression", shown, what)
}

fn too_deep(src: &str) -> Error {
    bad(src, format!("is nested more than {MAX_DEPTH} levels deep (parentheses, calls, signs, and one level per term of a sum or product); split it into named values"))
}

fn lex(src: &str) -> Result<Vec<Tok>> {
    if src.len() > MAX_LEN {
        return Err(bad(src, format!("is longer than {MAX_LEN} bytes; split it into named values")));
    }
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if out.len() > MAX_TOKENS {
            return Err(bad(src, format!("has more than {MAX_TOKENS} tokens; split it into named values")));
        }
        let c = b[i] as char;
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let s = i;
            while i < b.len() && ((b[i] as char).is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                i += 1;
                if i < b.len() && (b[i] == b'-' || b[i] == b'+') {
                    i += 1;
                }
                while i < b.len() && (b[i] as char).is_ascii_digit() {
                    i += 1;
                }
            }
            let t = &src[s..i];
            let v: f32 = t.parse().map_err(|_| bad(src, format!("'{t}' is not a number")))?;
            if !v.is_finite() {
                return Err(bad(src, format!("{t} is beyond the range of 32-bit floats (about 3.4e38)")));
            }
            out.push(Tok::Num(v));
        } else if c == '#' {
            let hex = src.get(i + 1..i + 7).unwrap_or("");
            out.push(Tok::Color(
                parse_hex(hex).ok_or_else(|| bad(src, "a color is # and six hex digits, e.g. #ff8800"))?,
            ));
            i += 7;
        } else if c.is_ascii_alphabetic() || c == '_' {
            let s = i;
            while i < b.len() && ((b[i] as char).is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(Tok::Name(src[s..i].to_string()));
        } else if "+-*/(),".contains(c) {
            out.push(Tok::Op(c));
            i += 1;
        } else {
            // The whole character, not its first byte.
            let ch = src[i..].chars().next().unwrap_or('?');
            let hint = match ch {
                '×' | '·' | '∙' => ": use * to multiply",
                '÷' => ": use / to divide",
                '−' | '–' => ": use - to subtract",
                _ => "",
            };
            return Err(bad(src, format!("unexpected character '{ch}' (U+{:04X}){hint}", ch as u32)));
        }
    }
    Ok(out)
}

/// `rrggbb` (no '#') as channel values in `[0, 1]`.
pub fn parse_hex(hex: &str) -> Option<[f32; 3]> {
    if hex.len() != 6 || !hex.bytes().all(|c| c.is_ascii_hexdigit()) {
        return None;
    }
    let ch = |k: usize| u8::from_str_radix(&hex[2 * k..2 * k + 2], 16).ok().map(|v| v as f32 / 255.0);
    Some([ch(0)?, ch(1)?, ch(2)?])
}

struct Parser<'a> {
    src: &'a str,
    toks: Vec<Tok>,
    pos: usize,
    /// Recursion depth of the parser right now (bounded before the stack is).
    nest: usize,
}

/// An expression and the depth of its tree.
type Deep = (Expr, usize);

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }
    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(&Tok::Op(c)) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    /// `one` nested one level deeper, refused past [`MAX_DEPTH`].
    fn nested<T>(&mut self, one: impl FnOnce(&mut Self) -> Result<T>) -> Result<T> {
        if self.nest >= MAX_DEPTH {
            return Err(too_deep(self.src));
        }
        self.nest += 1;
        let r = one(self);
        self.nest -= 1;
        r
    }
    fn checked(&self, e: Expr, d: usize) -> Result<Deep> {
        if d > MAX_DEPTH {
            return Err(too_deep(self.src));
        }
        Ok((e, d))
    }
    fn expr(&mut self) -> Result<Deep> {
        let (mut e, mut d) = self.term()?;
        loop {
            let op = if self.eat('+') {
                BinOp::Add
            } else if self.eat('-') {
                BinOp::Sub
            } else {
                return Ok((e, d));
            };
            let (t, dt) = self.term()?;
            (e, d) = self.checked(Expr::Bin(op, Box::new(e), Box::new(t)), 1 + d.max(dt))?;
        }
    }
    fn term(&mut self) -> Result<Deep> {
        let (mut e, mut d) = self.unary()?;
        loop {
            let op = if self.eat('*') {
                BinOp::Mul
            } else if self.eat('/') {
                BinOp::Div
            } else {
                return Ok((e, d));
            };
            let (u, du) = self.unary()?;
            (e, d) = self.checked(Expr::Bin(op, Box::new(e), Box::new(u)), 1 + d.max(du))?;
        }
    }
    fn unary(&mut self) -> Result<Deep> {
        if self.eat('-') {
            let (e, d) = self.nested(Self::unary)?;
            return self.checked(Expr::Neg(Box::new(e)), d + 1);
        }
        self.atom()
    }
    fn atom(&mut self) -> Result<Deep> {
        let t = self.peek().cloned().ok_or_else(|| bad(self.src, "ends where a value was expected"))?;
        self.pos += 1;
        match t {
            Tok::Num(v) => Ok((Expr::Num(v), 1)),
            Tok::Color(c) => Ok((Expr::Color(c), 1)),
            Tok::Op('(') => {
                let e = self.nested(Self::expr)?;
                if !self.eat(')') {
                    return Err(bad(self.src, "a '(' is not closed"));
                }
                Ok(e)
            }
            Tok::Name(n) => {
                if !self.eat('(') {
                    return Ok((Expr::Name(n), 1));
                }
                let (first, mut d) = self.nested(Self::expr)?;
                let mut args = vec![first];
                while self.eat(',') {
                    let (a, da) = self.nested(Self::expr)?;
                    d = d.max(da);
                    args.push(a);
                }
                if !self.eat(')') {
                    return Err(bad(self.src, format!("the call of {n}( is not closed")));
                }
                self.checked(Expr::Call(n, args), d + 1)
            }
            Tok::Op(c) => Err(bad(self.src, format!("unexpected '{c}'"))),
        }
    }
}

impl Expr {
    /// Parses `src`; refuses bad syntax and expressions too long or too deep ([`MAX_LEN`],
    /// [`MAX_TOKENS`], [`MAX_DEPTH`]).
    pub fn parse(src: &str) -> Result<Expr> {
        let mut p = Parser { src, toks: lex(src)?, pos: 0, nest: 0 };
        let (e, _) = p.expr()?;
        if p.pos != p.toks.len() {
            return Err(bad(src, "has text left over after a complete expression (a missing operator?)"));
        }
        Ok(e)
    }

    /// Every name the expression reads (maps, values) and calls (functions, ramps).
    pub fn names(&self, out: &mut Vec<String>) {
        match self {
            Expr::Num(_) | Expr::Color(_) => {}
            Expr::Name(n) => out.push(n.clone()),
            Expr::Neg(e) => e.names(out),
            Expr::Bin(_, a, b) => {
                a.names(out);
                b.names(out);
            }
            Expr::Call(f, args) => {
                out.push(f.clone());
                for a in args {
                    a.names(out);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_with_precedence() {
        let e = Expr::parse("1 + 2 * -x").unwrap();
        let want = Expr::Bin(
            BinOp::Add,
            Box::new(Expr::Num(1.0)),
            Box::new(Expr::Bin(
                BinOp::Mul,
                Box::new(Expr::Num(2.0)),
                Box::new(Expr::Neg(Box::new(Expr::Name("x".into())))),
            )),
        );
        assert_eq!(e, want);
        let e = Expr::parse("mix(#ff0000, #0000ff, abs(sin(3 + 1e1 * t)))").unwrap();
        let mut n = vec![];
        e.names(&mut n);
        assert_eq!(n, vec!["mix", "abs", "sin", "t"]);
    }

    #[test]
    fn depth_length_and_characters_are_bounded() {
        let deep = |n: usize, open: &str, close: &str| format!("{}x{}", open.repeat(n), close.repeat(n));
        for src in [
            deep(10_000, "(", ")"),
            deep(20_000, "sin(", ")"),
            deep(MAX_DEPTH + 1, "(", ")"),
            "-".repeat(5000) + "x",
            vec!["x"; 20_000].join("+"),
            vec!["x"; MAX_DEPTH + 2].join("*"),
        ] {
            let e = Expr::parse(&src).unwrap_err().to_string();
            assert!(e.contains("levels deep") || e.contains("tokens") || e.contains("longer"), "{e}");
            assert!(e.len() < 600, "the message quotes the whole source: {} bytes", e.len());
        }
        // Just inside the bounds parses.
        assert!(Expr::parse(&deep(MAX_DEPTH - 1, "(", ")")).is_ok());
        assert!(Expr::parse(&vec!["x"; MAX_DEPTH].join("+")).is_ok());
        let e = Expr::parse("a × b").unwrap_err().to_string();
        assert!(e.contains("'×'") && e.contains("use *"), "{e}");
        let e = Expr::parse("1e99 * t").unwrap_err().to_string();
        assert!(e.contains("1e99") && e.contains("32-bit"), "{e}");
    }

    #[test]
    fn errors_name_the_expression() {
        for (src, needle) in
            [("1 +", "ends"), ("(1", "not closed"), ("1 2", "left over"), ("#12", "six hex"), ("a $ b", "'$'")]
        {
            let e = Expr::parse(src).unwrap_err().to_string();
            assert!(e.contains(src) && e.contains(needle), "{src}: {e}");
        }
    }
}
