"""README.md and docs/ hold together: every relative link points to a file of the
repository and every #anchor to a heading of its page (GitHub's anchors), the
README stays an entry page, and the pages speak about the project as it is."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README_MAX_LINES = 250

# [text](target) and ![alt](target); the target may be <...> and carry a "title".
LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*(<[^>]*>|[^)\s]+)(?:\s+\"[^\"]*\")?\s*\)")
FENCE = re.compile(r"^\s*(```|~~~)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
# Development history and the machine's load have no place in the user documentation.
FORBIDDEN = re.compile(
    r"issues? [0-9]+|(this|other|earlier|next) sessions?|sessions' |first pass|[0-9]+ before, [0-9]+ now",
    re.IGNORECASE,
)


def pages():
    """README.md and every Markdown page under docs/."""
    return [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def prose_lines(text):
    """(line number, line) outside fenced code blocks."""
    inside = False
    for number, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line):
            inside = not inside
            continue
        if not inside:
            yield number, line


def slug(heading):
    """GitHub's anchor of a heading: the rendered text in lower case, punctuation
    dropped (hyphens and underscores kept), each space a hyphen."""
    text = CODE_SPAN.sub(lambda m: m.group(2), heading)
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"<[^>]+>", "", text)
    return "".join("-" if c == " " else c for c in text.lower() if c.isalnum() or c in " -_")


def anchors(text):
    """Every heading anchor of a page, duplicates numbered as GitHub does (x, x-1, x-2)."""
    seen = {}
    found = set()
    for _, line in prose_lines(text):
        m = HEADING.match(line)
        if m:
            base = slug(m.group(2))
            count = seen.get(base, 0)
            found.add(base if count == 0 else f"{base}-{count}")
            seen[base] = count + 1
    return found


def links(text):
    """(line number, target) of every link outside code; a link's text may span lines."""
    lines = text.splitlines()
    kept = dict(prose_lines(text))
    prose = "\n".join(CODE_SPAN.sub("", kept[n]) if n in kept else "" for n in range(1, len(lines) + 1))
    for m in LINK.finditer(prose):
        yield prose.count("\n", 0, m.start(1)) + 1, m.group(1).strip("<>")


def broken_links(page, root=ROOT):
    """Every relative link of `page` whose file or heading does not exist, as 'page:line: target: why'."""
    text = page.read_text()
    broken = []
    for number, target in links(text):
        if "://" in target or target.startswith(("mailto:", "tel:")):
            continue
        path, _, fragment = target.partition("#")
        where = f"{page.relative_to(root)}:{number}: {target}"
        file = (page.parent / path).resolve() if path else page
        if path.startswith("/") or not file.is_relative_to(root.resolve()):
            broken.append(f"{where}: leaves the repository")
        elif not file.exists():
            broken.append(f"{where}: no file {path}")
        elif fragment and file.suffix == ".md" and fragment not in anchors(file.read_text()):
            broken.append(f"{where}: no heading #{fragment} in {file.relative_to(root.resolve())}")
    return broken


def test_there_are_pages_with_links():
    found = [target for page in pages() for _, target in links(page.read_text())]
    # Measured: 19 pages (the README, 10 of the guide, 8 model pages) with 203 links.
    assert len(pages()) >= 15 and len(found) > 150, (len(pages()), len(found))


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_and_anchor_resolves(page):
    broken = broken_links(page)
    assert not broken, "\n".join(broken)


def test_the_readme_is_an_entry_page():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= README_MAX_LINES, f"README.md has {len(lines)} lines (at most {README_MAX_LINES})"


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_the_pages_speak_about_the_project_as_it_is(page):
    hits = [
        f"{page.name}:{n}: {m.group(0)}"
        for n, line in enumerate(page.read_text().splitlines(), 1)
        for m in FORBIDDEN.finditer(line)
    ]
    assert not hits, "\n".join(hits)


# --- the checker itself, on pages written for the purpose ---


def test_github_anchors():
    assert slug("Front mount force") == "front-mount-force"
    assert slug("Mount deflections (Eq. 14–17)") == "mount-deflections-eq-1417"
    assert slug("Pads per mount (n_pad)") == "pads-per-mount-n_pad"
    assert slug("The `road.profile` parameter") == "the-roadprofile-parameter"
    assert slug("Fitting your own MRE data (mrbd-fit)") == "fitting-your-own-mre-data-mrbd-fit"
    assert anchors("# A\n## Notes\n## Notes\n```\n# not a heading\n```\n") == {"a", "notes", "notes-1"}


def test_a_broken_link_or_anchor_is_reported(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "b.md").write_text("# B\n\n## Known heading\n")
    page = tmp_path / "README.md"
    page.write_text(
        "# A\n\n## Here\n\n"
        "[ok](docs/b.md#known-heading) [ok](#here) [ok](https://example.org/x.md#y) `[code](gone.md)`\n"
        "[file](docs/gone.md) [anchor](docs/b.md#unknown) [self](#nowhere) ![img](docs/figures/x.svg)\n"
        "[out](../outside.md) [two\nlines](docs/gone2.md)\n"
        "```\n[in a code block](gone.md)\n```\n"
    )
    broken = broken_links(page, root=tmp_path)
    assert len(broken) == 6, broken
    assert "no file docs/gone.md" in broken[0] and "no heading #unknown" in broken[1], broken
    assert "no heading #nowhere" in broken[2] and "docs/figures/x.svg" in broken[3], broken
    assert "leaves the repository" in broken[4] and "README.md:8: docs/gone2.md" in broken[5], broken
