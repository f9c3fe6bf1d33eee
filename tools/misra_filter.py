#!/usr/bin/env python3
"""The MISRA gate's filter: cppcheck's findings in, the recorded deviations out by shape.

Usage: cppcheck ... --template='{file}:{line}:{column}: {severity}: {message} [{id}]' SRC... 2> F
       tools/misra_filter.py [--api DIR] F

Each finding is let through only when it has the exact shape of a deviation recorded in
doc/misra.md:

  D-01  misra-c2012-9.3 on a block-scope declaration of one object of a struct type
        (a `typedef struct ... NAME;` of the API headers or of the file itself) whose
        initialiser is one function call, `T x = f(...);` (cppcheck 2.10 reads the copy
        of a returned struct that holds an array as a partial array initialisation).
  D-02  misra-c2012-8.7 on a function whose prototype is in the public headers (--api,
        default inc/adcs): the library's API, called by the integrator's code.
  D-03  misra-c2012-19.2 on a line of a `union { T1 a; T2 b; ... } NAME;` member in a
        public header whose members are all struct typedefs of the API: the states of
        modules of which one is in use at a time, sharing storage (never read through
        another member: no type punning).

Every other finding, and every line of the input that is not a finding (an addon that
failed, a tool error), is printed and makes the exit status 1. The last line counts them.
"""
import argparse
import glob
import os
import re
import sys

FINDING = re.compile(r"^(?P<file>[^:\s]+):(?P<line>\d+):(?P<col>\d+): (?P<sev>\w+): (?P<msg>.*) \[(?P<id>[\w.-]+)\]$")
IDENT = r"[A-Za-z_]\w*"


def strip_comments(text):
    """The C text with comments and string/char literals blanked (lengths and newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else text[i:j])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def struct_types(texts):
    """The names of `typedef struct ... NAME;` in the given (comment-stripped) texts."""
    names = set()
    for text in texts:
        for m in re.finditer(r"\btypedef\s+struct\b", text):
            depth, j = 0, m.end()
            while j < len(text):
                if text[j] == "{":
                    depth += 1
                elif text[j] == "}":
                    depth -= 1
                    if depth == 0:
                        break
                elif text[j] == ";" and depth == 0:
                    break
                j += 1
            tail = re.match(r"\}\s*(" + IDENT + r")\s*;", text[j:])
            if tail:
                names.add(tail.group(1))
    return names


def matching_paren(s, i):
    """The index of the parenthesis that closes the one at s[i], or -1."""
    depth = 0
    for j in range(i, len(s)):
        if s[j] == "(":
            depth += 1
        elif s[j] == ")":
            depth -= 1
            if depth == 0:
                return j
    return -1


class Source:
    def __init__(self, path):
        self.path = path
        self.text = strip_comments(open(path, encoding="utf-8").read())
        self.lines = self.text.split("\n")
        offsets = [0]
        for line in self.lines:
            offsets.append(offsets[-1] + len(line) + 1)
        self.offsets = offsets

    def depth_at(self, lineno):
        """Brace depth at the start of line lineno (1-based)."""
        head = self.text[: self.offsets[lineno - 1]]
        return head.count("{") - head.count("}")

    def statement_at(self, lineno):
        """The text from the start of line lineno to the first ';' outside parentheses and braces."""
        s = self.text[self.offsets[lineno - 1]:]
        depth = 0
        for j, ch in enumerate(s):
            if ch in "({":
                depth += 1
            elif ch in ")}":
                depth -= 1
            elif ch == ";" and depth == 0:
                return " ".join(s[: j + 1].split())
        return ""


def is_d01(src, lineno, structs):
    """A block-scope object of struct type initialised from one function call."""
    if src.depth_at(lineno) < 1:
        return False
    m = re.match(r"^(?:const\s+)?(" + IDENT + r")\s+" + IDENT + r"\s*=\s*(" + IDENT + r")\s*(\(.*\))\s*;$",
                 src.statement_at(lineno))
    if not m or m.group(1) not in structs or m.group(2) == "sizeof":
        return False
    call = m.group(3)
    return matching_paren(call, 0) == len(call) - 1


def is_d02(src, lineno, col, api):
    """A function whose prototype is in the public headers."""
    line = src.lines[lineno - 1]
    m = re.match(IDENT, line[col - 1:])
    return bool(m) and m.group(0) in api


def union_spans(src, structs):
    """The (first, last) lines of each `union { T a; ... } NAME;` whose members are all of struct types."""
    spans = []
    for m in re.finditer(r"\bunion\s*\{", src.text):
        close = src.text.find("}", m.end())
        tail = re.match(r"\}\s*" + IDENT + r"\s*;", src.text[close:]) if close >= 0 else None
        body = src.text[m.end():close] if close >= 0 else ""
        members = [d.strip() for d in body.split(";") if d.strip()]
        if tail and members and all(re.fullmatch(r"(" + IDENT + r")\s+" + IDENT, d) and
                                    re.fullmatch(r"(" + IDENT + r")\s+" + IDENT, d).group(1) in structs
                                    for d in members):
            first = src.text.count("\n", 0, m.start()) + 1
            last = src.text.count("\n", 0, close + tail.end()) + 1
            spans.append((first, last))
    return spans


def is_d03(src, path, lineno, api_dir, structs):
    """A line of a union of API struct states in a public header."""
    in_api = os.path.dirname(os.path.abspath(path)) == os.path.abspath(api_dir)
    return in_api and any(first <= lineno <= last for first, last in union_spans(src, structs))


def api_functions(texts):
    """Names declared with a prototype `T name(...);` in the headers."""
    names = set()
    for text in texts:
        for m in re.finditer(r"(" + IDENT + r")\s*\([^;{}]*\)\s*;", text):
            names.add(m.group(1))
    return names


def main():
    ap = argparse.ArgumentParser(description="Let through the recorded MISRA deviations (doc/misra.md) by shape.")
    ap.add_argument("findings", help="cppcheck's output, one finding a line (the template above)")
    ap.add_argument("--api", default="inc/adcs", help="the public headers' folder (default inc/adcs)")
    args = ap.parse_args()

    headers = [strip_comments(open(p, encoding="utf-8").read()) for p in sorted(glob.glob(os.path.join(args.api, "*.h")))]
    api = api_functions(headers)
    api_structs = struct_types(headers)
    sources = {}
    counts = {"D-01": 0, "D-02": 0, "D-03": 0}
    refused = []
    for raw in open(args.findings, encoding="utf-8"):
        line = raw.rstrip("\n")
        if not line.strip():
            continue
        m = FINDING.match(line)
        if not m:
            refused.append(line)
            continue
        path = m.group("file")
        if path not in sources:
            sources[path] = Source(path)
        src = sources[path]
        lineno, col, rule = int(m.group("line")), int(m.group("col")), m.group("id")
        if rule == "misra-c2012-9.3" and is_d01(src, lineno, api_structs | struct_types([src.text])):
            counts["D-01"] += 1
        elif rule == "misra-c2012-8.7" and is_d02(src, lineno, col, api):
            counts["D-02"] += 1
        elif rule == "misra-c2012-19.2" and is_d03(src, path, lineno, args.api, api_structs):
            counts["D-03"] += 1
        else:
            refused.append(line)
    for r in refused:
        print(r)
    print("misra: %d findings: D-01 %d, D-02 %d, D-03 %d (recorded deviations), %d refused"
          % (sum(counts.values()) + len(refused), counts["D-01"], counts["D-02"], counts["D-03"], len(refused)))
    return 1 if refused else 0


if __name__ == "__main__":
    sys.exit(main())
