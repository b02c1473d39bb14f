"""The README's and the docs' leaderboard tables are LEADERBOARD.md's sections, filled by docs/generated_tables.py."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _module():
    spec = importlib.util.spec_from_file_location("generated_tables", ROOT / "docs" / "generated_tables.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_committed_copies_equal_leaderboard_md():
    mod = _module()
    sections = mod.suite_sections((ROOT / "LEADERBOARD.md").read_text(encoding="utf-8"))
    assert {"paper", "dev", "test"} <= set(sections)
    for doc in mod.DOCUMENTS:
        text = doc.read_text(encoding="utf-8")
        assert "<!-- generated: leaderboard suite" in text, doc
        assert mod.refreshed(doc, sections) == text, f"{doc.name}: run docs/generated_tables.py"


def test_a_block_is_refilled_and_its_image_links_follow_the_document(tmp_path, monkeypatch):
    mod = _module()
    monkeypatch.setattr(mod, "ROOT", tmp_path)
    board = "# board\n\n### Suite `a`\n\n| 1 |\n\n![p](P_a.png)\n\n### Suite `b`\n\n| 2 |\n"
    sections = mod.suite_sections(board)
    assert sections == {"a": "### Suite `a`\n\n| 1 |\n\n![p](P_a.png)\n", "b": "### Suite `b`\n\n| 2 |\n"}
    (tmp_path / "docs").mkdir()
    doc = tmp_path / "docs" / "x.md"
    doc.write_text("intro\n<!-- generated: leaderboard suite a -->\nstale\n<!-- end generated -->\nafter\n")
    assert mod.refreshed(doc, sections) == ("intro\n<!-- generated: leaderboard suite a -->\n### Suite `a`\n\n"
                                           "| 1 |\n\n![p](../P_a.png)\n<!-- end generated -->\nafter\n")
    doc.write_text("<!-- generated: leaderboard suite zz -->\n<!-- end generated -->\n")
    with pytest.raises(SystemExit, match="zz"):
        mod.refreshed(doc, sections)
