"""Every Python block in README.md and docs/*.md runs as written.

A block that cannot run here (it needs a cluster, a network service or a file the
page describes but does not create) is marked on the line just before its fence:

    <!-- no-run: why -->

and is skipped with that reason. Each block runs in a fresh namespace in an empty
temporary folder; blocks do not share state.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
#: Blocks that need context their page does not give yet (issue 13): strict xfail, so
#: that fixing one fails this list until it is removed from it.
KNOWN_FAILING: set[str] = set()
FENCE = re.compile(r"(?:<!-- no-run: (?P<reason>[^>]*?) -->\n)?```python\n(?P<code>.*?)```", re.DOTALL)


def blocks():
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for i, match in enumerate(FENCE.finditer(text)):
            line = text.count("\n", 0, match.start("code")) + 1
            name = f"{page.name}:{line}"
            marks = [pytest.mark.xfail(strict=True, reason="needs context")] if name in KNOWN_FAILING else []
            yield pytest.param(page, line, match["code"], match["reason"], id=name, marks=marks)
            del i


@pytest.mark.parametrize(("page", "line", "code", "reason"), list(blocks()))
def test_python_block_runs(tmp_path, monkeypatch, page, line, code, reason):
    if reason:
        pytest.skip(reason)
    pytest.importorskip("matplotlib")
    if "../shared/" in code:  # reads the reference data beside the repository, as the page says
        if not (ROOT.parent / "shared").is_dir():
            pytest.skip("the shared reference data is not beside the repository")
        monkeypatch.chdir(ROOT)  # such blocks only read files
    else:
        monkeypatch.chdir(tmp_path)
    exec(compile("\n" * (line - 1) + code, str(page), "exec"), {"__name__": "__docs__"})
