#!/usr/bin/env python3
"""Checks the code layout that docs/model.md ("Code layout") describes.

1. Layers: a file in src/<layer>/ or include/coralsph/<layer>/ includes
   coralsph headers of its own layer or of lower ones only. Lowest first:
   core, parallel, fluid, coral, output, config, setup, app.
2. Size: no source or header file over MAX_FILE_LINES lines.
3. Functions: no function body over MAX_FUNCTION_LINES lines (a brace-counting
   heuristic: a line that opens a block after a closing parenthesis, and is not
   a control statement, starts a function; nested blocks count to it).

Exit status 1 on any finding, each printed as
path:line: what. Standard library only.

  scripts/check_layers.py [--root DIR]
"""
import argparse
import pathlib
import re
import sys

LAYERS = ["core", "parallel", "fluid", "coral", "output", "config", "setup", "app"]
MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 60
# Files exempt from the size and function-length checks: none (each schema
# table is one function per section, within the limit like any other).
EXEMPT = set()

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
CONTROL = re.compile(r"^(if|for|while|switch|catch|else|do|try)\b")


def layer_of(rel):
    """The layer of a file, from its folder, or None (tests, bench, scripts)."""
    parts = rel.parts
    if parts[0] == "src" and len(parts) > 2:
        name = parts[1]
    elif parts[:2] == ("include", "coralsph") and len(parts) > 3:
        name = parts[2]
    else:
        return None
    return name if name in LAYERS else None


def included_layer(header, rel):
    """The layer of an included header ("coralsph/<layer>/..." or one beside rel)."""
    parts = pathlib.PurePosixPath(header).parts
    if len(parts) > 2 and parts[0] == "coralsph":
        return parts[1] if parts[1] in LAYERS else None
    if len(parts) == 1:  # a private header in the same folder
        return layer_of(rel)
    return None


def strip_code(line, in_comment):
    """The line without comments, string and character literals; and whether a block comment is still open."""
    out, i = [], 0
    while i < len(line):
        if in_comment:
            end = line.find("*/", i)
            if end < 0:
                return "".join(out), True
            i, in_comment = end + 2, False
        elif line.startswith("//", i):
            break
        elif line.startswith("/*", i):
            in_comment, i = True, i + 2
        elif line[i] in "\"'":
            quote, i = line[i], i + 1
            while i < len(line) and line[i] != quote:
                i += 2 if line[i] == "\\" else 1
            i += 1
            out.append(quote * 2)
        else:
            out.append(line[i])
            i += 1
    return "".join(out), in_comment


SIGNATURE_END = re.compile(r"\)\s*(const\s*)?(noexcept\s*)?(override\s*)?(->[^;{}()]*)?$")
INITIALISERS = re.compile(r"\)\s*:\s*[\w:]+\s*[({].*[)}]\s*$")


def opens_function(pending):
    """True when the code since the last ; { or } (pending) is a function's head."""
    head = " ".join(pending.split())
    if CONTROL.search(head) or re.match(r"^(namespace|struct|class|enum|union)\b", head):
        return False
    if re.search(r"\]\s*(\([^()]*\))?\s*(mutable\s*)?(->[^{]*)?$", head):  # a lambda
        return False
    return bool(SIGNATURE_END.search(head) or INITIALISERS.search(head))


def long_functions(lines):
    """(first line, length) of each function body longer than MAX_FUNCTION_LINES."""
    found, depth, start, start_depth, in_comment, pending = [], 0, None, 0, False, ""
    for n, raw in enumerate(lines, 1):
        code, in_comment = strip_code(raw, in_comment)
        if code.lstrip().startswith("#"):
            continue
        for ch in code + " ":
            if ch == "{":
                if start is None and opens_function(pending):
                    start, start_depth = n, depth
                depth += 1
                pending = ""
            elif ch == "}":
                depth -= 1
                if start is not None and depth == start_depth:
                    if n - start + 1 > MAX_FUNCTION_LINES:
                        found.append((start, n - start + 1))
                    start = None
                pending = ""
            elif ch == ";":
                pending = ""
            else:
                pending += ch
    return found


def check(root):
    problems = []
    files = sorted(p for d in ("src", "include") for p in (root / d).rglob("*") if p.suffix in (".cpp", ".hpp"))
    for path in files:
        rel = path.relative_to(root)
        text = path.read_text(encoding="utf-8").splitlines()
        layer = layer_of(rel)
        if layer is not None:
            for n, line in enumerate(text, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                other = included_layer(m.group(1), rel)
                if other is not None and LAYERS.index(other) > LAYERS.index(layer):
                    problems.append(f"{rel}:{n}: {layer}/ includes {m.group(1)} of the higher layer {other}/ "
                                    f"(layers, lowest first: {', '.join(LAYERS)})")
        if rel.as_posix() in EXEMPT:
            continue
        if len(text) > MAX_FILE_LINES:
            problems.append(f"{rel}:1: {len(text)} lines, more than {MAX_FILE_LINES}")
        for start, length in long_functions(text):
            problems.append(f"{rel}:{start}: a function of {length} lines, more than {MAX_FUNCTION_LINES}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--root", default=pathlib.Path(__file__).resolve().parent.parent, type=pathlib.Path)
    args = parser.parse_args()
    problems = check(args.root)
    for p in problems:
        print(p)
    if problems:
        print(f"check_layers: {len(problems)} finding(s)", file=sys.stderr)
        return 1
    print("check_layers: layers, file sizes and function lengths as docs/model.md says")
    return 0


if __name__ == "__main__":
    sys.exit(main())
