//! Standard output that reports its errors (a full disk, a closed pipe) instead of panicking as
//! `println!` does.

use crate::CliError;
use std::io::Write;

/// Write `text` to standard output and flush it.
pub fn text(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| CliError(format!("writing to standard output: {e}")))
}

/// `println!` that returns the error: `say!("wrote {}", path)?`.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::out::text(&format!("{}\n", format_args!($($arg)*)))
    };
}
