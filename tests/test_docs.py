"""The tutorial builds: scripts/make_docs.py makes every picture the two tutorials show, the
commands they show parse, and the explain output they quote is what fflight prints."""

import importlib.util
import re
import shlex
from pathlib import Path

import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
TUTORIALS = [DOCS / "tutorial.md", DOCS / "tutorial.ko.md"]


def _pictures(md: Path) -> set[str]:
    return set(re.findall(r"\]\(images/([\w.-]+\.png)\)", md.read_text("utf-8")))


def _make_docs():
    spec = importlib.util.spec_from_file_location("make_docs", ROOT / "scripts" / "make_docs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_both_tutorials_show_the_same_pictures_and_they_are_committed():
    en, ko = (_pictures(md) for md in TUTORIALS)
    assert en == ko and len(en) >= 10
    for name in en:
        assert (DOCS / "images" / name).is_file(), name
    total = sum((DOCS / "images" / name).stat().st_size for name in en)
    assert total < 800_000, f"the docs pictures take {total // 1024} KB"


def test_make_docs_makes_every_picture(tmp_path, capsys):
    make_docs = _make_docs()
    assert make_docs.main(["--size", "48", "--out", str(tmp_path)]) == 0
    made = {p.name for p in tmp_path.glob("*.png")}
    wanted = set().union(*(_pictures(md) for md in TUTORIALS))
    assert wanted <= made, wanted - made
    demo = Image.open(tmp_path / "demo.png")
    assert demo.format == "PNG" and demo.size == (48, 36)
    for name in wanted:
        with Image.open(tmp_path / name) as im:
            assert im.width >= 48 and im.height >= 36


def _blocks(md: Path):
    text = md.read_text("utf-8")
    return re.findall(r"<!-- explain: (.+?) -->\n```text\n(.*?)```", text, re.S)


@pytest.mark.parametrize("md", TUTORIALS, ids=lambda p: p.name)
def test_quoted_explain_output_is_current(md, capsys, monkeypatch):
    from fflight.cli import main
    blocks = _blocks(md)
    assert blocks
    monkeypatch.chdir(ROOT)
    for args, quoted in blocks:
        assert main(shlex.split(args)) == 0
        assert capsys.readouterr().out == quoted, f"re-quote `fflight {args}` in {md.name}"


@pytest.mark.parametrize("md", TUTORIALS, ids=lambda p: p.name)
def test_shown_commands_parse(md):
    from fflight.cli import _parser
    lines = [line.split("#")[0].strip() for line in md.read_text("utf-8").splitlines()]
    commands = [line for line in lines if line.startswith("fflight ")]
    assert len(commands) >= 6
    for line in commands:
        args = _parser().parse_args(shlex.split(line)[1:])
        assert args.command
