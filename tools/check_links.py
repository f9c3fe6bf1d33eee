#!/usr/bin/env python3
"""The repository's references to itself, checked: every Markdown link that is not a URL (relative
to the file that holds it), and every path into the tree named in the docs or in a source comment
(inc/, src/, sim/, test/, tools/, doc/, relative to the top; any *.md name) must exist. Build and
run output (build/, out/), absolute paths (outside the tree) and patterns with wildcards are not checked.
Usage: tools/check_links.py [FILE...]   (default: README.md, every *.md, and the sources)
Prints one line per broken reference and exits 1 when there is any."""
import os
import re
import subprocess
import sys

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LINK = re.compile(r"\]\(([^)\s]+)\)")
TREE = re.compile(r"(?<![\w./-])((?:inc|src|sim|test|tools|doc)/[\w./+-]*[\w/])")
MD = re.compile(r"(?<![\w./-])([\w./-]+\.md)\b")
WILD = re.compile(r"[*?\[\]<>{}$%]|NAME|\.\.\.")


def files():
    out = subprocess.run(["git", "ls-files"], cwd=TOP, capture_output=True, text=True, check=True).stdout.split()
    return [f for f in out if f.endswith((".md", ".c", ".h", ".sh", ".py", ".scn")) and os.path.exists(os.path.join(TOP, f))]


NAMES = set()


def exists(path, base):
    path = path.split("#", 1)[0].rstrip("/.,:;")
    if not path:
        return True
    # a module named without its extension (sim/sim_plant) is its .c or .h
    return any(os.path.exists(os.path.join(TOP, d, path + ext)) for d in ("", base) for ext in ("", ".c", ".h"))


def check(rel):
    bad = []
    base = os.path.dirname(rel)
    with open(os.path.join(TOP, rel), encoding="utf-8", errors="replace") as f:
        for n, line in enumerate(f, 1):
            refs = []
            if rel.endswith(".md"):
                refs += [(m, True) for m in LINK.findall(line) if not re.match(r"[a-z]+:", m) and not m.startswith("#")]
            # a path followed by a pattern ({c,h}, %.o, *) names many files: not checked
            refs += [(m.group(1), False) for m in TREE.finditer(line) if line[m.end():m.end() + 1] not in "{%*["]
            # a bare *.md name: any file of the tree by that name (a table of a folder's contents)
            refs += [(m, False) for m in MD.findall(line) if "/" in m or m not in NAMES]
            for ref, is_link in dict.fromkeys(refs):
                if WILD.search(ref) or ref.startswith(("build/", "out/", "/")) or "/build/" in ref:
                    continue
                if is_link:
                    ok = os.path.exists(os.path.join(TOP, base, ref.split("#", 1)[0]))
                else:
                    ok = exists(ref, base)
                if not ok:
                    bad.append(f"{rel}:{n}: {ref} does not exist")
    return bad


def main():
    tracked = files()
    NAMES.update(os.path.basename(f) for f in tracked)
    targets = sys.argv[1:] or tracked
    bad = []
    for rel in targets:
        bad += check(rel)
    for b in bad:
        print(b)
    print(f"links: {len(targets)} files, {len(bad)} broken")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
