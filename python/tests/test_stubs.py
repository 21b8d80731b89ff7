"""The type stubs describe the runtime: the same functions and the same keyword arguments."""

from __future__ import annotations

import ast
import pathlib

import numpy as np
import pytest

import wangnoise

STUB = pathlib.Path(wangnoise.__file__).with_name("__init__.pyi")


def stub_functions() -> dict[str, list[ast.FunctionDef]]:
    out: dict[str, list[ast.FunctionDef]] = {}
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, []).append(node)
    return out


def test_stub_lists_every_public_function():
    assert (STUB.parent / "py.typed").exists()
    funcs = stub_functions()
    public = {n for n in wangnoise.__all__ if callable(getattr(wangnoise, n))}
    assert set(funcs) == public
    for name in public:
        assert getattr(wangnoise, name).__doc__, name


def accepted(call) -> bool:
    """Whether the runtime knows a keyword (given a value it cannot use)."""
    try:
        call()
    except TypeError as e:
        return "unexpected keyword argument" not in str(e)
    except ValueError:
        return True
    return True


CALLS = {
    "generate": lambda kw: wangnoise.generate("perlin", **kw),
    "plane": lambda kw: wangnoise.plane("perlin", **kw),
    "render": lambda kw: wangnoise.render("perlin", 8, **kw),
    "sample": lambda kw: wangnoise.sample("perlin", [0.5, 0.5], **kw),
    "tile_edges": lambda kw: wangnoise.tile_edges(**kw),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_stub_keywords_are_the_runtime_keywords(name):
    (first, *_), call = stub_functions()[name], CALLS[name]
    keywords = [a.arg for a in first.args.kwonlyargs]
    assert keywords
    for kw in keywords:
        assert accepted(lambda: call({kw: object()})), f"{name}() does not take {kw}, but its stub says it does"
    # Every noise parameter of the core is in the stubs of the functions that take noises.
    if name != "tile_edges":
        for noise in wangnoise.NOISES:
            for param in wangnoise.noise_defaults(noise):
                assert param in keywords, f"stub of {name}() lacks {noise}'s parameter {param}"
    assert not accepted(lambda: call({"no_such_keyword": 1}))


def test_stub_noise_parameters_are_the_cores_table():
    """The marked blocks are what tools/stub_params.py writes from the core's table."""
    import importlib.util
    import json

    spec = importlib.util.spec_from_file_location("stub_params", pathlib.Path(__file__).parents[1] / "tools" / "stub_params.py")
    stub_params = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(stub_params)
    table = json.loads(wangnoise._wangnoise.param_table())
    text = STUB.read_text()
    # generate, render, plane, sample, volume, cube_map
    assert len(stub_params.PATTERN.findall(text)) == 6
    assert stub_params.render(text, table) == text, "run: python python/tools/stub_params.py"
    # The table names every parameter of every noise's sidecar object.
    for noise in wangnoise.NOISES:
        for key in wangnoise.noise_defaults(noise):
            assert any(e["key"] == key and (not e["noises"] or noise in e["noises"]) for e in table), (noise, key)


def test_stub_defaults_are_the_runtime_defaults():
    (gen,) = stub_functions()["generate"]
    defaults = {a.arg: d for a, d in zip(gen.args.kwonlyargs, gen.args.kw_defaults)}
    given = {}
    for noise in wangnoise.NOISES:
        for key, value in wangnoise.noise_defaults(noise).items():
            d = defaults[key]
            if not (isinstance(d, ast.Constant) and d.value is Ellipsis):
                assert ast.literal_eval(d) == value, (noise, key)
    # octaves, lacunarity and gain are refused without a fractal, as the CLI's flags are.
    for key in ("cell_size", "seed", "fractal", "colors", "tile_size", "band"):
        given[key] = ast.literal_eval(defaults[key])
    a, meta = wangnoise.generate("perlin", **given)
    b, meta_b = wangnoise.generate("perlin")
    np.testing.assert_array_equal(a, b)
    assert meta == meta_b


def test_dask_stub_matches_the_runtime():
    """wangnoise/dask.pyi names every public function of wangnoise.dask, with its signature."""
    import inspect

    wd = pytest.importorskip("wangnoise.dask", reason="wangnoise.dask needs dask: pip install 'wangnoise[dask]'")
    stub = {n.name: n for n in ast.parse(STUB.with_name("dask.pyi").read_text()).body if isinstance(n, ast.FunctionDef)}
    public = {n for n in wd.__all__ if callable(getattr(wd, n))}
    assert set(stub) == public
    for name in public:
        func = getattr(wd, name)
        assert func.__doc__, name
        params = inspect.signature(func).parameters
        node = stub[name]
        positional = [a.arg for a in node.args.args]
        keywords = [a.arg for a in node.args.kwonlyargs]
        assert positional == [p for p, v in params.items() if v.kind == v.POSITIONAL_OR_KEYWORD], name
        assert keywords == [p for p, v in params.items() if v.kind == v.KEYWORD_ONLY], name
        assert (node.args.kwarg is not None) == any(v.kind == v.VAR_KEYWORD for v in params.values()), name
        for a, d in zip(node.args.kwonlyargs, node.args.kw_defaults):
            assert ast.literal_eval(d) == params[a.arg].default, (name, a.arg)
    for const in ("DEFAULT_CHUNKS", "ZSTD_LEVEL"):
        assert const in STUB.with_name("dask.pyi").read_text() and hasattr(wd, const)
