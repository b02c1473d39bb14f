"""Copy LEADERBOARD.md's suite sections into the README and the docs: one command, one source.

    .venv/bin/python docs/generated_tables.py           # rewrite the generated sections
    .venv/bin/python docs/generated_tables.py --check   # exit 1 if any generated section differs

LEADERBOARD.md is written by ``fti leaderboard`` (``make leaderboard``); a document holds a copy of a suite's
section only between the markers ``<!-- generated: leaderboard suite NAME -->`` and
``<!-- end generated -->``, which this script fills. Image links are rewritten relative to the document's
folder. Text outside the markers is never touched.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "LEADERBOARD.md"
DOCUMENTS = (ROOT / "README.md", ROOT / "docs" / "baselines.md")
_HEADING = re.compile(r"^### Suite `([^`]+)`", re.M)
_BLOCK = re.compile(r"(<!-- generated: leaderboard suite ([^ ]+) -->\n)(.*?)(<!-- end generated -->)", re.S)
_IMAGE = re.compile(r"(!\[[^\]]*\]\()([^)/][^)]*)(\))")


def suite_sections(markdown: str) -> dict[str, str]:
    """{suite: its section of LEADERBOARD.md, from its heading to the next suite's heading or the end}."""
    starts = [(m.start(), m.group(1)) for m in _HEADING.finditer(markdown)]
    ends = [s for s, _ in starts[1:]] + [len(markdown)]
    return {name: markdown[start:end].strip() + "\n" for (start, name), end in zip(starts, ends)}


def _relative_images(section: str, document: Path) -> str:
    """Image links of LEADERBOARD.md (relative to the project root) as seen from ``document``'s folder."""
    prefix = os.path.relpath(ROOT, document.parent)
    if prefix == ".":
        return section
    return _IMAGE.sub(lambda m: f"{m.group(1)}{prefix}/{m.group(2)}{m.group(3)}", section)


def refreshed(document: Path, sections: dict[str, str]) -> str:
    """``document``'s text with every generated block refilled; a block naming a suite LEADERBOARD.md does not
    have is an error."""
    text = document.read_text(encoding="utf-8")

    def fill(m: re.Match) -> str:
        suite = m.group(2)
        if suite not in sections:
            raise SystemExit(f"{document}: a generated block names suite {suite!r}, which {SOURCE.name} does not "
                             f"have (it has {sorted(sections)})")
        return m.group(1) + _relative_images(sections[suite], document) + m.group(4)

    return _BLOCK.sub(fill, text)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="report documents whose generated sections differ")
    args = ap.parse_args(argv)
    sections = suite_sections(SOURCE.read_text(encoding="utf-8"))
    stale = []
    for doc in DOCUMENTS:
        new = refreshed(doc, sections)
        if new != doc.read_text(encoding="utf-8"):
            stale.append(doc)
            if not args.check:
                doc.write_text(new, encoding="utf-8")
    for doc in stale:
        print(f"{doc.relative_to(ROOT)}: {'differs from' if args.check else 'refreshed from'} {SOURCE.name}")
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
