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

# GPU tests (crates/wangnoise-gpu) run on Mesa's lavapipe (software Vulkan); shader exports are
# checked with glslangValidator. Installed when missing (CI runs as root).
if ! dpkg -s mesa-vulkan-drivers libvulkan1 >/dev/null 2>&1 || ! need glslangValidator || ! need spirv-val; then
  echo "== installing lavapipe, glslang, spirv-tools"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
    mesa-vulkan-drivers libvulkan1 vulkan-tools glslang-tools spirv-tools >/dev/null
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"

echo "== cargo fmt --check"
if need rustfmt; then cargo fmt --all -- --check; else echo "(rustfmt missing, skipped)"; fi

echo "== cargo test (workspace)"
cargo test --workspace --locked 2>&1

echo "== demo smoke run"
cargo run --release --locked -q -p wangnoise-cli -- demo -o target/demo-ci
test -s target/demo-ci/index.html

echo "== python package (pytest)"
# pip builds the package with maturin (from the registry) over the same core, in release, in the
# root's target dir (it reuses most of the CLI's compiled crates). The CLI-equality tests run the
# CLI built above.
if ! need python3; then
  echo "error: python3 not found; install Python >= 3.9 (with venv) first" >&2
  exit 1
fi
cargo build --release --locked -q -p wangnoise-cli
python3 -m venv target/pyenv
CARGO_TARGET_DIR="$PWD/target" target/pyenv/bin/pip install -q ./python numpy pytest
(cd python && WANGNOISE_BIN="$PWD/../target/release/wangnoise" ../target/pyenv/bin/python -m pytest -q tests)
echo "all tests passed"
