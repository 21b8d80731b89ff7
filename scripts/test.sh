#!/usr/bin/env bash
# Runs every test of the project on a bare machine: installs what the tests need, then runs them.
# Usage: ./scripts/test.sh
#
# Everything is built once, in the release profile: the tests, the demo's binary and the Python
# extension share target/release (build and test times: README.md).
set -euo pipefail
cd "$(dirname "$0")/.."

need() { command -v "$1" >/dev/null 2>&1; }
step() { echo "== [$((SECONDS / 60))m$((SECONDS % 60))s] $*"; }

# --- Prerequisites, all checked before anything is built ------------------------------------
# Toolchains must be there already (Rust, Python 3, a C compiler for linking); system packages
# are installed with apt-get, which needs root or sudo.
missing=()
need cargo || missing+=("cargo: install Rust >= 1.80 (https://rustup.rs)")
need cc || missing+=("cc: a C compiler and linker (e.g. apt-get install gcc)")
need python3 || missing+=("python3: Python >= 3.9")

apt_pkgs=()
dpkg -s mesa-vulkan-drivers libvulkan1 >/dev/null 2>&1 || apt_pkgs+=(mesa-vulkan-drivers libvulkan1 vulkan-tools)
# cmake and a C++ compiler build Khronos' libktx (KTX2 engine textures) from its bundled source.
need cmake || apt_pkgs+=(cmake)
need c++ || apt_pkgs+=(g++)
need glslangValidator || apt_pkgs+=(glslang-tools)
need spirv-val || apt_pkgs+=(spirv-tools)
# The browser tests (tests/browser: the engine snippets; web/tests: the viewer) drive apt's
# Chromium with Playwright; three.js, glsl-noise and ktx-parse come from npm.
need chromium || apt_pkgs+=(chromium)
need npm || apt_pkgs+=(npm)
# Debian's python3 comes without venv/ensurepip; python3-venv provides them.
if need python3 && ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
  apt_pkgs+=(python3-venv)
fi

sudo=()
if [ ${#apt_pkgs[@]} -gt 0 ]; then
  if ! need apt-get; then
    missing+=("apt-get, to install ${apt_pkgs[*]} (or install them by hand)")
  elif [ "$(id -u)" -ne 0 ]; then
    if need sudo && sudo -n true 2>/dev/null; then
      sudo=(sudo)
    else
      missing+=("root or passwordless sudo, to run: apt-get install ${apt_pkgs[*]}")
    fi
  fi
fi

# The viewer's wasm module (scripts/build-web.sh) needs Rust's wasm32 standard library.
if ! need rustup && ! [ -d "$(rustc --print target-libdir --target wasm32-unknown-unknown 2>/dev/null)" ]; then
  missing+=("the wasm32-unknown-unknown target of Rust (rustup target add wasm32-unknown-unknown)")
fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "error: ./scripts/test.sh needs:" >&2
  printf '  - %s\n' "${missing[@]}" >&2
  exit 1
fi

if [ ${#apt_pkgs[@]} -gt 0 ]; then
  # GPU tests (crates/wangnoise-gpu) run on Mesa's lavapipe (software Vulkan); shader exports
  # are checked with glslangValidator and spirv-val.
  step "installing ${apt_pkgs[*]}"
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${apt_pkgs[@]}" >/dev/null
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"

# --- Rust -------------------------------------------------------------------------------------
step "cargo fmt --check"
if need rustfmt; then cargo fmt --all -- --check; else echo "(rustfmt missing, skipped)"; fi

# The bench feature is on so `wangnoise bench` is tested; the CLI binary this builds in
# target/release is the one the demo and the Python tests run.
step "cargo test --release (workspace, CLI with --features bench)"
cargo test --release --locked --workspace --features wangnoise-cli/bench 2>&1

# The demo ran above, in the CLI's tests (tests/cli.rs, tests/cli_analysis.rs).

# The browser viewer's bundle: the core and the shader library compiled to WebAssembly.
step "browser viewer bundle (scripts/build-web.sh)"
./scripts/build-web.sh

# An embedder's build: the core alone, tests and examples included (metadata only, seconds).
step "cargo check: the core with default-features = false"
cargo check --release --locked -q -p wangnoise --no-default-features --all-targets

# --- Python -------------------------------------------------------------------------------------
# pip builds the package with maturin (fetched from the registry) in release, in the root's
# target dir, where the test run compiled the shared crates already. The CLI-equality tests run
# the CLI built above.
step "python package (pip install, pytest)"
python3 -m venv target/pyenv
# dask, distributed, zarr and xarray: the optional `wangnoise[dask]` extra (tests/test_dask.py).
# texture2ddecoder and pillow decode the engine textures' BC blocks and DDS files, and ktx-parse
# (node) reads their KTX2 containers (python/tests/test_engine_files.py): readers not our own.
# playwright drives apt's Chromium (tests/browser, web/tests); never `playwright install` (it
# downloads one).
CARGO_TARGET_DIR="$PWD/target" target/pyenv/bin/pip install -q "./python[dask]" numpy pytest texture2ddecoder pillow playwright
npm install --silent --no-audit --no-fund --prefix target/node ktx-parse@2 three@0.187 glsl-noise@0.0.0 >/dev/null
(cd python && WANGNOISE_BIN="$PWD/../target/release/wangnoise" ../target/pyenv/bin/python -m pytest -q tests)

# --- Browser ------------------------------------------------------------------------------------
# docs/shaders.md's three.js, WebGL2 and WebGPU snippets run as written in headless Chromium
# (SwiftShader); pixels are compared with `wangnoise plane`; the benchmark page runs once, small.
# Then the browser viewer (WebGL2 on SwiftShader, WebGPU on its fallback adapter), served by
# `wangnoise view`; its wasm maps against the CLI and the Python package.
step "browser tests (headless Chromium: tests/browser, web/tests)"
# Two runs: each suite starts its own Playwright (two sync instances cannot share a process).
WANGNOISE_BIN="$PWD/target/release/wangnoise" target/pyenv/bin/python -m pytest -q tests/browser
WANGNOISE_BIN="$PWD/target/release/wangnoise" target/pyenv/bin/python -m pytest -q web/tests
step "all tests passed"
