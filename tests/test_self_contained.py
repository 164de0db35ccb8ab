"""The repository stands alone: no tracked file outside the docs reads a sibling ../shared folder or names a
path of the machine it was written on (a user's clone has neither)."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PATTERN = re.compile(r"\.\./shared|parent\s*/\s*\"shared\"|/work/main|/work/shared")


def test_no_tracked_file_refers_outside_the_repository():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    bad = []
    for name in files:
        if name.endswith(".md") or name == Path(__file__).relative_to(ROOT).as_posix():
            continue
        p = ROOT / name
        try:
            text = p.read_text()
        except (UnicodeDecodeError, OSError):
            continue
        for i, line in enumerate(text.splitlines(), 1):
            if PATTERN.search(line):
                bad.append(f"{name}:{i}: {line.strip()[:100]}")
    assert not bad, "\n".join(bad)
