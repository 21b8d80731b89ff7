//! `wangnoise view`: serves the browser viewer (`web/`, docs/viewer.md) on localhost and opens
//! it in a browser when one is found. A small std-only HTTP/1.0 file server: GET and HEAD of
//! the bundle's files, nothing else.

use crate::CliError;
use clap::Args;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::process::{Command, Stdio};

/// The bundle of the source tree this command was built from.
const BUILT_FROM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../web");
/// What `scripts/build-web.sh` writes into the bundle.
pub const WASM: &str = "pkg/wangnoise_web.wasm";

#[derive(Debug, Args)]
#[command(after_help = "Examples:
  wangnoise view                          # serves http://127.0.0.1:8765/ and opens a browser
  wangnoise view --port 0 --no-open       # any free port; prints the URL only
The bundle is built by ./scripts/build-web.sh (the wasm module in web/pkg/). docs/viewer.md.")]
pub struct ViewArgs {
    /// Port on 127.0.0.1 (0: any free port).
    #[arg(long, default_value_t = 8765)]
    pub port: u16,
    /// Print the URL without opening a browser.
    #[arg(long)]
    pub no_open: bool,
    /// The viewer's folder [default: web/ of the source tree this command was built from].
    #[arg(long, value_name = "DIR")]
    pub dir: Option<PathBuf>,
}

/// The bundle folder, checked: its page and its built wasm module must be there.
pub fn bundle(dir: Option<&Path>) -> Result<PathBuf, CliError> {
    let dir = dir.map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from(BUILT_FROM));
    let dir = dir.canonicalize().map_err(|e| {
        CliError(format!("the viewer's folder {} cannot be read ({e}); give it with --dir DIR", dir.display()))
    })?;
    if !dir.join("index.html").is_file() {
        return Err(CliError(format!(
            "{} holds no viewer (index.html is missing); give it with --dir DIR",
            dir.display()
        )));
    }
    if !dir.join(WASM).is_file() {
        let root = dir.parent().unwrap_or(&dir);
        return Err(CliError(format!(
            "the viewer's bundle is not built: {} is missing; build it with `./scripts/build-web.sh` in {}",
            dir.join(WASM).display(),
            root.display()
        )));
    }
    Ok(dir)
}

pub fn run(a: &ViewArgs) -> Result<(), CliError> {
    let dir = bundle(a.dir.as_deref())?;
    let listener = TcpListener::bind(("127.0.0.1", a.port))
        .map_err(|e| CliError(format!("cannot listen on 127.0.0.1:{} ({e}); choose another --port", a.port)))?;
    let port = listener.local_addr().map_err(|e| CliError(format!("listening socket: {e}")))?.port();
    let url = format!("http://127.0.0.1:{port}/");
    say!("wangnoise viewer: {url} (serving {}; Ctrl-C stops it)", dir.display())?;
    if !a.no_open {
        match open_browser(&url) {
            Some(how) => say!("opened it with {how}")?,
            None => say!("no browser found to open it: open {url} yourself")?,
        }
    }
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let dir = dir.clone();
        std::thread::spawn(move || {
            let _ = serve(stream, &dir);
        });
    }
    Ok(())
}

/// Starts a browser on `url` without waiting for it: `$BROWSER`, then the desktop's opener.
/// Returns what was started, or None when nothing could be.
fn open_browser(url: &str) -> Option<String> {
    let mut tries: Vec<String> = std::env::var("BROWSER").ok().into_iter().filter(|b| !b.is_empty()).collect();
    tries.extend(["xdg-open", "open"].map(String::from));
    for t in tries {
        let spawned =
            Command::new(&t).arg(url).stdin(Stdio::null()).stdout(Stdio::null()).stderr(Stdio::null()).spawn();
        if spawned.is_ok() {
            return Some(t);
        }
    }
    None
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "wasm" => "application/wasm",
        "json" => "application/json",
        "png" => "image/png",
        _ => "application/octet-stream",
    }
}

/// The file a request path names inside `dir`, or None (outside it, or a hidden name).
pub fn resolve(dir: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next().unwrap_or("");
    let path = path.strip_prefix('/')?;
    let path = if path.is_empty() || path.ends_with('/') { format!("{path}index.html") } else { path.to_string() };
    let rel = Path::new(&path);
    let plain = rel.components().all(|c| matches!(c, Component::Normal(n) if !n.to_string_lossy().starts_with('.')));
    plain.then(|| dir.join(rel))
}

fn serve(stream: TcpStream, dir: &Path) -> std::io::Result<()> {
    stream.set_read_timeout(Some(std::time::Duration::from_secs(10)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut line = String::new();
    reader.by_ref().take(8192).read_line(&mut line)?;
    // Skip the headers.
    let mut header = String::new();
    let mut budget = 64 * 1024usize;
    while reader.by_ref().take(8192).read_line(&mut header)? > 2 && budget > header.len() {
        budget -= header.len();
        header.clear();
    }
    let mut parts = line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
    let mut out = stream;
    if method != "GET" && method != "HEAD" {
        return respond(&mut out, "405 Method Not Allowed", "text/plain", b"GET or HEAD only\n", true);
    }
    let file = resolve(dir, target).filter(|p| p.is_file());
    match file.and_then(|p| std::fs::read(&p).ok().map(|b| (p, b))) {
        Some((p, body)) => respond(&mut out, "200 OK", content_type(&p), &body, method == "GET"),
        None => respond(&mut out, "404 Not Found", "text/plain", b"not found\n", method == "GET"),
    }
}

fn respond(out: &mut TcpStream, status: &str, kind: &str, body: &[u8], with_body: bool) -> std::io::Result<()> {
    let head = format!(
        "HTTP/1.0 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
        body.len()
    );
    out.write_all(head.as_bytes())?;
    if with_body {
        out.write_all(body)?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_inside_the_bundle_only() {
        let d = Path::new("/b");
        assert_eq!(resolve(d, "/"), Some(PathBuf::from("/b/index.html")));
        assert_eq!(resolve(d, "/index.html?backend=webgl2"), Some(PathBuf::from("/b/index.html")));
        assert_eq!(resolve(d, "/js/main.js"), Some(PathBuf::from("/b/js/main.js")));
        assert_eq!(resolve(d, "/../etc/passwd"), None);
        assert_eq!(resolve(d, "/js/../../x"), None);
        assert_eq!(resolve(d, "/.git/config"), None);
        assert_eq!(resolve(d, "//etc/passwd"), None);
        assert_eq!(resolve(d, "relative"), None);
    }
}
