"""The code in docs/python.md and the docstring examples run as written."""

import doctest
import os
import re

import pytest

import scanray
import scanray.draw
import scanray.explain
import scanray.svg
import scanray.trace


def python_blocks(path):
    text = open(path, encoding="utf-8").read()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_docs_python_md_code_blocks_run(root, monkeypatch):
    blocks = python_blocks(root / "docs" / "python.md")
    assert len(blocks) >= 3
    monkeypatch.chdir(root)
    env = {}
    for code in blocks:
        exec(compile(code, "docs/python.md", "exec"), env)
    assert env["img"].shape == (64, 64, 3)


def test_readme_python_block_runs(root, monkeypatch):
    blocks = python_blocks(root / "README.md")
    assert len(blocks) == 1
    monkeypatch.chdir(root)
    env = {}
    exec(compile(blocks[0], "README.md", "exec"), env)
    assert env["img"].shape == (120, 160, 3)
    assert env["rr"].size > 0 and abs(env["cov"].sum() - 19.5) < 1e-6
    assert env["prim"].shape == (1,)


@pytest.mark.parametrize("mod", [scanray.draw, scanray.svg, scanray.trace, scanray.explain])
def test_docstring_examples(mod):
    res = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert res.attempted > 0
    assert res.failed == 0


def test_every_public_function_has_a_numpy_style_docstring():
    for mod in (scanray.draw, scanray.svg, scanray.trace, scanray.explain):
        for name in mod.__all__:
            obj = getattr(mod, name)
            if isinstance(obj, type):
                continue
            doc = obj.__doc__ or ""
            assert "Parameters\n" in doc and "Returns\n" in doc, f"{mod.__name__}.{name}"
    assert "Parameters" in scanray.draw.line.__doc__


def test_canvas_docstrings():
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    tests = finder.find(scanray.Canvas.__doc__, "Canvas", globs={})
    assert sum(len(t.examples) for t in tests) > 0
    for t in tests:
        runner.run(t)
    assert runner.failures == 0
    for name in ("fill_polygon", "stroke", "line", "circle", "draw_svg", "to_png"):
        doc = getattr(scanray.Canvas, name).__doc__
        assert "Parameters" in doc and "Returns" in doc, name
