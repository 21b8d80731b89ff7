//! `wangnoise view`: serves the viewer's bundle on localhost (the page, its modules, the wasm
//! module with the type browsers require), refuses paths outside it, and says which command
//! builds a missing bundle. The browser tests of the page itself are in web/tests/.

mod common;

use common::*;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Stdio};

/// A fake bundle: a page, a script and a "wasm module" (the server only serves bytes).
fn bundle(name: &str) -> std::path::PathBuf {
    let d = tmp(name);
    std::fs::create_dir_all(d.join("pkg")).unwrap();
    std::fs::create_dir_all(d.join("js")).unwrap();
    std::fs::write(d.join("index.html"), "<!doctype html><title>viewer</title>").unwrap();
    std::fs::write(d.join("js/main.js"), "export const x = 1;").unwrap();
    std::fs::write(d.join("pkg/wangnoise_web.wasm"), b"\0asm\x01\0\0\0").unwrap();
    std::fs::write(d.join(".secret"), "no").unwrap();
    d
}

struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts `wangnoise view` on a free port; returns it with the port from its first line.
fn start(dir: &std::path::Path) -> (Server, u16) {
    let mut child = bin()
        .args(["view", "--port", "0", "--no-open", "--dir", dir.to_str().unwrap()])
        .stdout(Stdio::piped())
        .spawn()
        .expect("start wangnoise view");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let server = Server(child);
    let url = line.split_whitespace().find(|w| w.starts_with("http://127.0.0.1:")).expect("URL line");
    let port = url.trim_start_matches("http://127.0.0.1:").trim_end_matches('/').parse().unwrap();
    (server, port)
}

/// (status line, headers, body) of a request.
fn get(port: u16, method: &str, path: &str) -> (String, String, Vec<u8>) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(s, "{method} {path} HTTP/1.1\r\nHost: localhost\r\n\r\n").unwrap();
    let mut all = Vec::new();
    s.read_to_end(&mut all).unwrap();
    let split = all.windows(4).position(|w| w == b"\r\n\r\n").expect("header end");
    let head = String::from_utf8(all[..split].to_vec()).unwrap();
    let (status, headers) = head.split_once("\r\n").unwrap_or((&head, ""));
    (status.to_string(), headers.to_string(), all[split + 4..].to_vec())
}

#[test]
fn serves_the_bundle_and_nothing_else() {
    let d = bundle("view-serve");
    let (_server, port) = start(&d);
    let (status, headers, body) = get(port, "GET", "/");
    assert_eq!(status, "HTTP/1.0 200 OK");
    assert!(headers.contains("Content-Type: text/html"), "{headers}");
    assert_eq!(body, b"<!doctype html><title>viewer</title>");
    let (status, headers, body) = get(port, "GET", "/pkg/wangnoise_web.wasm?v=2");
    assert_eq!(status, "HTTP/1.0 200 OK");
    assert!(headers.contains("Content-Type: application/wasm"), "{headers}");
    assert_eq!(body, b"\0asm\x01\0\0\0");
    let (_, headers, _) = get(port, "GET", "/js/main.js");
    assert!(headers.contains("Content-Type: text/javascript"), "{headers}");
    let (status, _, body) = get(port, "HEAD", "/index.html");
    assert_eq!((status.as_str(), body.len()), ("HTTP/1.0 200 OK", 0));
    for bad in ["/../view-serve/index.html", "/js/../../etc/passwd", "/.secret", "/missing.js"] {
        assert_eq!(get(port, "GET", bad).0, "HTTP/1.0 404 Not Found", "{bad}");
    }
    assert_eq!(get(port, "POST", "/").0, "HTTP/1.0 405 Method Not Allowed");
}

#[test]
fn a_missing_bundle_names_the_command_that_builds_it() {
    let d = bundle("view-unbuilt");
    std::fs::remove_file(d.join("pkg/wangnoise_web.wasm")).unwrap();
    refused(
        &["view", "--no-open", "--dir", d.to_str().unwrap()],
        &["the viewer's bundle is not built", "pkg/wangnoise_web.wasm is missing", "./scripts/build-web.sh"],
    );
    refused(&["view", "--no-open", "--dir", "/nonexistent/web"], &["/nonexistent/web", "--dir"]);
    let empty = tmp("view-empty");
    refused(&["view", "--no-open", "--dir", empty.to_str().unwrap()], &["index.html is missing"]);
}
