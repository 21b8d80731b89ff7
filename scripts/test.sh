#!/usr/bin/env bash
# Runs every test of the project on a bare machine: installs what the tests need, then runs them.
# Usage: ./scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

need() { command -v "$1" >/dev/null 2>&1; }

# Rust toolchain: present on CI machines (rustup); formatting check needs rustfmt.
if ! need cargo; then
  echo "error: cargo not found; install Rust (https://rustup.rs) first" >&2
  exit 1
fi

echo "== cargo fmt --check"
if need rustfmt; then cargo fmt --all -- --check; else echo "(rustfmt missing, skipped)"; fi

echo "== cargo test (workspace)"
cargo test --workspace --locked 2>&1

echo "== demo smoke run"
cargo run --release --locked -q -p wangnoise-cli -- demo -o target/demo-ci
test -s target/demo-ci/index.html
echo "all tests passed"
