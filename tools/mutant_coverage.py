#!/usr/bin/env python3
"""Which public functions of the flight library have a mutant in the mutation list.

A public function is one declared in inc/adcs/*.h and defined in src/*.c; it has a mutant when the
ORIGINAL text of a mutant of its file lies inside its body. Prints

    mutant coverage: K of N public functions have a mutant

then one line "no mutant: NAME (FILE)" per function without one, and exits 1 when there is one.
Usage: tools/mutant_coverage.py [LIST]   (default test/mutants/mutants.txt)
"""
import glob
import re
import sys

DEFINITION = re.compile(r'^(?!static\b)[A-Za-z_][\w \*]*?\b(adcs_\w+)\s*\([^;{}]*?\)\s*\{', re.M)


def declared():
    names = set()
    for path in glob.glob('inc/adcs/*.h'):
        text = open(path, encoding='utf-8').read()
        names.update(re.findall(r'\b(adcs_\w+)\s*\(', text))
    return names


def bodies(public):
    """name -> (file, start, end) of each public function's definition"""
    found = {}
    for path in sorted(glob.glob('src/*.c')):
        text = open(path, encoding='utf-8').read()
        for m in DEFINITION.finditer(text):
            if m.group(1) not in public:
                continue
            depth, i = 1, m.end()
            while depth > 0:
                depth += {'{': 1, '}': -1}.get(text[i], 0)
                i += 1
            found[m.group(1)] = (path, m.start(), i)
    return found


def main():
    if sys.argv[1:2] in (['-h'], ['--help']) or len(sys.argv) > 2:
        print(__doc__.strip())
        return 0 if len(sys.argv) == 2 else 2
    listing = sys.argv[1] if len(sys.argv) > 1 else 'test/mutants/mutants.txt'
    funcs = bodies(declared())
    covered = set()
    for line in open(listing, encoding='utf-8'):
        fields = line.rstrip('\n').split(' | ')
        if line.startswith('#') or len(fields) < 6:
            continue
        path, original = fields[1], fields[2].replace('\\n', '\n')
        text = open(path, encoding='utf-8').read()
        at = text.find(original)
        for name, (file_, start, end) in funcs.items():
            if file_ == path and start <= at < end:
                covered.add(name)
    missing = sorted(set(funcs) - covered)
    print(f'mutant coverage: {len(covered)} of {len(funcs)} public functions have a mutant')
    for name in missing:
        print(f'no mutant: {name} ({funcs[name][0]})')
    return 1 if missing else 0


if __name__ == '__main__':
    sys.exit(main())
