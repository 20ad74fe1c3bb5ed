"""scanray.explain: the same traces as `scanray explain --format json`, as dicts that show
their replay page in a notebook; errors as ValueError."""

import json
import subprocess

import pytest

from scanray import explain


def cli_json(cli, *args):
    out = subprocess.run([cli, "explain", *args, "--format", "json"], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def test_traces_equal_the_cli_json(scanray_cli):
    cli = scanray_cli
    assert explain.line(0, 0, 7, 3) == cli_json(cli, "line", "0", "0", "7", "3")
    assert explain.line(5, -2, -9, 4) == cli_json(cli, "line", "5", "-2", "-9", "4")
    assert explain.circle(6, 2, 3) == cli_json(cli, "circle", "6", "2", "3")
    assert explain.ellipse(7, 3) == cli_json(cli, "ellipse", "7", "3")
    square = [(0.5, 0.5), (6.25, 1.0), (4.0, 5.5), (1.0, 4.0)]
    spec = " ".join(f"{x},{y}" for x, y in square)
    assert explain.polygon(square, rule="evenodd") == cli_json(
        cli, "polygon", spec, "--rule", "evenodd")


def test_lecture_polygon_tables():
    lecture = [(6, 1), (2, 1), (0, 6), (2, 12), (4, 7), (4, 13), (8, 10), (10, 6), (14, 8),
               (11, 0), (8, 4)]
    t = explain.polygon(lecture, lecture=True)
    text = json.dumps(t)
    assert t["schema"].startswith("scanray-explain/")
    # e10 (x 11, top 4, 1/m -3/4) is in the first bucket of the table as built.
    assert "-3/4" in text and "e10" in text and "e11" in text


def test_notebook_display_and_saving(tmp_path):
    t = explain.line(0, 0, 4, 2)
    page = t._repr_html_()
    assert page.startswith("<iframe") and "srcdoc=" in page and "<script" not in page
    assert "<script" in t.html  # the page itself is self-contained, inside srcdoc
    out = tmp_path / "line.html"
    t.save_html(out)
    assert out.read_text(encoding="utf-8") == t.html


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="3 vertices|three"):
        explain.polygon([(0, 0), (1, 1)])
    with pytest.raises(ValueError):
        explain.polygon([(0, 0), (4, 0), (float("nan"), 3)])
    with pytest.raises(ValueError, match="rule"):
        explain.polygon([(0, 0), (4, 0), (2, 3)], rule="winding")
    with pytest.raises(ValueError):
        explain.line(0, 0, 10**6, 0)
    with pytest.raises(OverflowError):
        explain.circle(-1)


def test_docs_explain_md_python_block_runs(root):
    import re

    text = (root / "docs" / "explain.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1
    env = {}
    exec(compile(blocks[0], "docs/explain.md", "exec"), env)
    assert env["t"]["pixels"][:3] == [[0, 0], [1, 0], [2, 1]]
