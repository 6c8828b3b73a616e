#!/usr/bin/env python3
"""Check the relative links of README.md and docs/*.md.

    python3 scripts/check_doc_links.py [--allow-missing PATH ...]

Every Markdown link or image `](target)` outside code must name a file that
exists (relative to the file that links it) and, with `#anchor`, a heading of
that file (GitHub's anchors: lower case, punctuation dropped, spaces to '-').
Web links are not checked. `--allow-missing docs/x.md` accepts a link to a
file that is still to come. Exit status 1 when a link is broken.
"""
import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def prose_lines(text):
    """The lines outside fenced and indented code blocks, with inline code removed."""
    fenced = indented = False
    previous = ""
    for number, line in enumerate(text.split("\n"), 1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
        elif not fenced:
            # an indented block starts after a blank line and runs while indented or blank
            indented = line.startswith("    ") and (indented or not previous.strip()) \
                or indented and not line.strip()
            if not indented:
                yield number, re.sub(r"`[^`]*`", "", line)
        previous = line


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(path):
    found = set()
    for _, line in prose_lines(path.read_text(encoding="utf-8")):
        m = re.match(r"#{1,6}\s+(.*)", line)
        if m:
            found.add(slug(m.group(1)))
    # headings with inline code: slug the raw text too
    for line in path.read_text(encoding="utf-8").split("\n"):
        m = re.match(r"#{1,6}\s+(.*)", line)
        if m:
            found.add(slug(m.group(1).replace("`", "")))
    return found


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--allow-missing", nargs="*", default=[], metavar="PATH",
                   help="repository paths that may be linked before they exist")
    a = p.parse_args()
    allowed = {(ROOT / x).resolve() for x in a.allow_missing}
    files = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
    broken, checked = [], 0
    for md in files:
        for number, line in prose_lines(md.read_text(encoding="utf-8")):
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target):
                    continue
                checked += 1
                name, _, anchor = target.partition("#")
                dest = (md.parent / name).resolve() if name else md
                where = f"{md.relative_to(ROOT)}:{number}: {target}"
                if not dest.exists():
                    if dest not in allowed:
                        broken.append(f"{where}: no such file")
                    continue
                if anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                    broken.append(f"{where}: no heading #{anchor}")
    for b in broken:
        print(b)
    print(f"{checked} links checked in {len(files)} files, {len(broken)} broken")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
