"""The README's Python examples run as written, and CI runs the README's two commands."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_readme_python_blocks_run(tmp_path, monkeypatch):
    # the blocks build on each other (the kernel example uses the quickstart's trim)
    pytest.importorskip("pygame")
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for block in re.findall(r"```python\n(.*?)```", README, re.S):
        exec(compile(block, "README.md", "exec"), namespace)


def test_ci_runs_the_readme_commands():
    first = re.search(r"```bash\n(.*?)```", README, re.S).group(1).strip().splitlines()
    assert len(first) == 2  # exactly two set-up commands at the top
    ci = (ROOT / ".ci" / "run").read_text()
    assert "main_cmd=$(sed -n '/^```bash/{n;p;q}' README.md)" in ci
    assert "test_cmd=$(sed -n '/^```bash/{n;n;p;q}' README.md)" in ci
