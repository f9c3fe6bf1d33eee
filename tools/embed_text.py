#!/usr/bin/env python3
"""Write a text file into a C source as a NUL-terminated char array: `const char NAME[] = {...};`
(an array, not a string literal: C99 compilers need take no literal beyond 4,095 characters).

Usage: embed_text.py IN OUT NAME   (the build embeds sim/lab/ground_page.html as GROUND_PAGE_HTML)
"""
import sys


def main():
    src, out, name = sys.argv[1:4]
    data = open(src, "rb").read() + b"\0"
    lines = [f"/* Generated from {src} by tools/embed_text.py at build time: do not edit. */",
             f"extern const char {name}[];", f"const char {name}[] = {{"]
    for i in range(0, len(data), 16):
        lines.append("    " + ", ".join(str(b if b < 128 else b - 256) for b in data[i:i + 16]) + ",")
    lines.append("};")
    open(out, "w", encoding="ascii").write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
