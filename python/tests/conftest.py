"""Shared fixtures: the CLI binary (for equality tests) and seam statistics (invariant 2)."""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest

import wangnoise

CLI_SKIP = (
    "WANGNOISE_BIN is not set: build the CLI (cargo build --release -p wangnoise-cli) and set "
    "WANGNOISE_BIN=target/release/wangnoise to compare the Python package with the CLI"
)


class Cli:
    """Runs the `wangnoise` binary; Python keyword arguments become its flags."""

    def __init__(self, path: str):
        self.path = path
        self._help: dict[str, str] = {}

    def run(self, *args, stdin: str | None = None, check: bool = True) -> subprocess.CompletedProcess:
        r = subprocess.run(
            [self.path, *map(str, args)], input=stdin, capture_output=True, text=True, timeout=120
        )
        if check and r.returncode != 0:
            raise AssertionError(f"wangnoise {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
        return r

    def error(self, *args) -> str:
        """The message of a refused command, without the `error: ` prefix."""
        r = self.run(*args, check=False)
        assert r.returncode == 2, (args, r.returncode, r.stdout, r.stderr)
        line = r.stderr.strip().splitlines()[0]
        assert line.startswith("error: "), r.stderr
        return line[len("error: "):]

    def supports(self, command: str, flag: str) -> bool:
        if command not in self._help:
            self._help[command] = self.run(command, "--help").stdout
        return flag in self._help[command]


def flags(params: dict) -> list[str]:
    """Python keyword arguments as CLI flags (Worley's `output` is `--worley-output` there)."""
    out = []
    for key, value in params.items():
        if value is None:
            continue
        name = "worley-output" if key == "output" else key.replace("_", "-")
        if isinstance(value, bool):
            value = "true" if value else "false"
        elif isinstance(value, tuple):
            value = "x".join(map(str, value)) if key == "tiles" else ",".join(map(str, value))
        out += [f"--{name}", str(value)]
    return out


@pytest.fixture(scope="session")
def cli() -> Cli:
    path = os.environ.get("WANGNOISE_BIN")
    if not path:
        pytest.skip(CLI_SKIP)
    if not os.path.isfile(path):
        pytest.fail(f"WANGNOISE_BIN={path} is not a file")
    return Cli(path)


@pytest.fixture(autouse=True)
def _all_threads():
    yield
    wangnoise.set_num_threads(None)


def seam_stats(img: np.ndarray, tile: int) -> dict:
    """Neighbour jumps across tile seams and inside tiles (as the Rust tests measure them)."""
    img = img.astype(np.float64)
    dx = np.abs(np.diff(img, axis=1))
    dy = np.abs(np.diff(img, axis=0))
    seam_x = (np.arange(1, img.shape[1]) % tile) == 0
    seam_y = (np.arange(1, img.shape[0]) % tile) == 0
    seam = np.concatenate([dx[:, seam_x].ravel(), dy[seam_y, :].ravel()])
    inner = np.concatenate([dx[:, ~seam_x].ravel(), dy[~seam_y, :].ravel()])
    return dict(seam_mean=seam.mean(), seam_max=seam.max(), inner_mean=inner.mean(), inner_max=inner.max())


def seamless(s: dict) -> bool:
    return s["seam_mean"] <= 1.5 * s["inner_mean"] and s["seam_max"] <= 1.5 * s["inner_max"]
