#!/usr/bin/env bash
# Builds the browser viewer's bundle: the core, the shader library and naga compiled to
# WebAssembly (crates/wangnoise-web) into web/pkg/wangnoise_web.wasm, beside the page's own
# files in web/. Serve it with `wangnoise view` (docs/viewer.md).
# Usage: ./scripts/build-web.sh
set -euo pipefail
cd "$(dirname "$0")/.."

target=wasm32-unknown-unknown
if command -v rustup >/dev/null 2>&1; then
  if ! rustup target list --installed | grep -qx "$target"; then
    rustup target add "$target"
  fi
elif ! rustc --print target-libdir --target "$target" >/dev/null 2>&1 ||
  [ ! -d "$(rustc --print target-libdir --target "$target")" ]; then
  echo "error: the Rust standard library for $target is missing: install it (rustup target add $target)" >&2
  exit 1
fi

# The `web` profile: release without debug info (docs/viewer.md, "Building").
cargo build --locked --profile web --target "$target" -p wangnoise-web
mkdir -p web/pkg
cp "target/$target/web/wangnoise_web.wasm" web/pkg/wangnoise_web.wasm
echo "built web/pkg/wangnoise_web.wasm ($(wc -c < web/pkg/wangnoise_web.wasm) bytes); serve it with: wangnoise view"
