#!/usr/bin/env python3
"""Flash, RAM, struct sizes and worst-case stack of the OBC build of one target.

Usage: size_report.py --target M7 --build build/m7 --cc "arm-none-eabi-gcc FLAGS" --headers inc/adcs

Prints, each line starting with the target name:
  M7 image: flash N B (text+data), RAM N B (data+bss) [+ stack reserve]
  M7 igrf table: N B for 1900-2030 (full), M B for the build's epochs
  M7 sizeof TYPE: N B                     every public struct in the headers
  M7 stack FUNCTION: N B (call chain)     every public function in the headers
  M7 stack FUNCTION: N B over its budget of B B   and exit 1, for a --stack-budget FUNCTION=B

The stack depth of a library function comes from the compiler: its own frame
from -fstack-usage (.su) and its callees from -fcallgraph-info (.ci). A callee
outside the library (libm, libgcc's soft-float on the M4) is measured from the
disassembly of the linked OBC image: the sum of every push, vpush and
`sub sp` in the function (an upper bound) plus its deepest callee. An unknown
callee, an indirect call, a dynamic frame or a cycle (recursion) is an error:
the script exits 1 rather than report a depth it cannot bound.
"""
import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile


class StackError(Exception):
    pass


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


# ---- image sizes -------------------------------------------------------------

def image_sizes(size_tool, elf):
    out = run([size_tool, "-A", elf])
    sec = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[0].startswith(".") and parts[1].isdigit():
            sec[parts[0]] = int(parts[1])
    text = sum(v for k, v in sec.items() if k in (".text", ".ARM.exidx", ".isr_vector"))
    data = sec.get(".data", 0)
    bss = sec.get(".bss", 0)
    stack = sec.get(".stack", 0)
    return text, data, bss, stack


# ---- public names from the headers ----------------------------------------------

def strip_comments(src):
    src = re.sub(r"/\*.*?\*/", " ", src, flags=re.S)
    return re.sub(r"//[^\n]*", " ", src)


def public_api(header_dir):
    funcs, structs = [], []
    for h in sorted(glob.glob(os.path.join(header_dir, "*.h"))):
        src = strip_comments(open(h, encoding="utf-8").read())
        funcs += re.findall(r"^[A-Za-z_][\w \t\*]*?\b(adcs_\w+)\s*\(", src, flags=re.M)
        # (a struct with one level of nested braces too: adcs_t holds a union)
        structs += re.findall(r"typedef\s+struct\s*(?:\w+\s*)?\{(?:[^{}]|\{[^{}]*\})*\}\s*(\w+)\s*;", src)
    return sorted(set(funcs)), structs


def struct_sizes(cc, nm_tool, structs, header_dir):
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "sizes.c")
        obj = os.path.join(tmp, "sizes.o")
        with open(src, "w", encoding="ascii") as f:
            for h in sorted(glob.glob(os.path.join(header_dir, "*.h"))):
                f.write('#include "adcs/%s"\n' % os.path.basename(h))
            for s in structs:
                f.write("char sizeof__%s[sizeof(%s)];\n" % (s, s))
        subprocess.run(cc.split() + ["-fno-common", "-c", src, "-o", obj], check=True)
        sizes = {}
        for line in run([nm_tool, "-S", obj]).splitlines():
            parts = line.split()
            if len(parts) == 4 and parts[3].startswith("sizeof__"):
                sizes[parts[3][len("sizeof__"):]] = int(parts[1], 16)
        return sizes


# ---- the library's call graph (.ci, .su) ---------------------------------------------

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r"\\n(\d+) bytes \(([^)]*)\)")


def load_callgraph(ci_files):
    """Return {key: (frame, qualifier)} and {key: [callee names]}, keys (file, name)."""
    frames, calls, globals_ = {}, {}, {}
    for ci in ci_files:
        text = open(ci, encoding="utf-8").read()
        local = {}
        for name, label in NODE.findall(text):
            m = FRAME.search(label)
            if m:
                local[name] = (int(m.group(1)), m.group(2))
        for name, fr in local.items():
            key = (ci, name)
            frames[key] = fr
            calls[key] = []
            globals_.setdefault(name, key)
        for src, dst in EDGE.findall(text):
            if src in local:
                calls[(ci, src)].append(dst)
    return frames, calls, globals_


# ---- functions outside the library, from the linked image's disassembly ------------------

FUNC_HDR = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
INSN = re.compile(r"^\s+[0-9a-f]+:\s+(\S+)\s*(.*)$")
BRANCH = re.compile(r"^b(eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?(\.[nw])?$")
TARGET = re.compile(r"<([^>+]+)(\+0x[0-9a-f]+)?>")


def reglist_bytes(operands, vfp):
    m = re.search(r"\{([^}]*)\}", operands)
    if not m:
        raise StackError("cannot parse register list '%s'" % operands)
    total = 0
    for item in m.group(1).split(","):
        item = item.strip()
        r = re.match(r"([a-z]+)(\d+)-[a-z]+(\d+)$", item)
        count = (int(r.group(3)) - int(r.group(2)) + 1) if r else 1
        width = 4
        if vfp and item.startswith("d"):
            width = 8
        total += count * width
    return total


def load_disassembly(objdump_tool, nm_tool, elf):
    """Return {name: {frame, calls, problems}} for every function of the image.

    objdump names a function by one of its symbols; aliases (libgcc's
    __aeabi_dadd is __adddf3) are added from the symbol table by address.
    """
    funcs = {}
    by_addr = {}
    cur = None
    for line in run([objdump_tool, "-d", "--no-show-raw-insn", elf]).splitlines():
        h = FUNC_HDR.match(line)
        if h:
            cur = {"frame": 0, "calls": set(), "problems": []}
            funcs[h.group(2)] = cur
            by_addr[int(h.group(1), 16)] = cur
            name = h.group(2)
            continue
        if cur is None:
            continue
        i = INSN.match(line)
        if not i:
            continue
        op, args = i.group(1), i.group(2)
        if op in ("push", "push.w"):
            cur["frame"] += reglist_bytes(args, False)
        elif op in ("stmdb", "stmdb.w", "stmfd") and args.startswith("sp!"):
            cur["frame"] += reglist_bytes(args, False)
        elif op in ("vpush", "vstmdb") and (op == "vpush" or args.startswith("sp!")):
            cur["frame"] += reglist_bytes(args, True)
        elif op in ("sub", "sub.w", "subw") and re.match(r"sp,\s*(sp,\s*)?", args):
            m = re.search(r"#(\d+)", args)
            if m:
                cur["frame"] += int(m.group(1))
            else:
                cur["problems"].append("dynamic stack adjustment '%s %s'" % (op, args))
        elif op in ("str", "str.w") and re.search(r"\[sp, #-(\d+)\]!", args):
            cur["frame"] += int(re.search(r"\[sp, #-(\d+)\]!", args).group(1))
        elif op in ("bl", "blx"):
            t = TARGET.search(args)
            if t:
                cur["calls"].add(t.group(1))
            else:
                cur["problems"].append("indirect call '%s %s'" % (op, args))
        elif BRANCH.match(op):
            t = TARGET.search(args)
            if t and t.group(1) != name:
                cur["calls"].add(t.group(1))  # a tail call into another function
    for line in run([nm_tool, elf]).splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "TtWw":
            f = by_addr.get(int(parts[0], 16) & ~1)
            if f is not None:
                funcs.setdefault(parts[2], f)
    return funcs


# ---- worst-case depth ----------------------------------------------------------------

def worst_case(entry_key, frames, calls, globals_, disasm):
    memo = {}

    def ext_depth(name, stack):
        if name in stack:
            raise StackError("cycle (recursion): " + " > ".join(stack + [name]))
        if ("ext", name) in memo:
            return memo[("ext", name)]
        f = disasm.get(name)
        if f is None:
            raise StackError("unknown callee '%s' (not in the library nor the image)" % name)
        if f["problems"]:
            raise StackError("%s: %s" % (name, "; ".join(f["problems"])))
        best, chain = 0, []
        for c in sorted(f["calls"]):
            d, ch = ext_depth(c, stack + [name])
            if d > best:
                best, chain = d, ch
        memo[("ext", name)] = (f["frame"] + best, [name] + chain)
        return memo[("ext", name)]

    def lib_depth(key, stack):
        name = key[1]
        if name in stack:
            raise StackError("cycle (recursion): " + " > ".join(stack + [name]))
        if key in memo:
            return memo[key]
        frame, qual = frames[key]
        if qual != "static":
            raise StackError("%s has a %s frame" % (name, qual))
        best, chain = 0, []
        for callee in calls[key]:
            local = (key[0], callee)
            if local in frames:
                d, ch = lib_depth(local, stack + [name])
            elif callee in globals_:
                d, ch = lib_depth(globals_[callee], stack + [name])
            else:
                d, ch = ext_depth(callee, stack + [name])
            if d > best:
                best, chain = d, ch
        memo[key] = (frame + best, [name] + chain)
        return memo[key]

    return lib_depth(entry_key, [])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--target", required=True, help="name printed on each line (M7, M4)")
    ap.add_argument("--build", required=True, help="the target's build directory")
    ap.add_argument("--cc", required=True, help="cross compiler and its flags")
    ap.add_argument("--headers", required=True, help="directory of the public headers")
    ap.add_argument("--tool-prefix", default="arm-none-eabi-")
    ap.add_argument("--stack-budget", action="append", default=[], metavar="FUNCTION=BYTES",
                    help="fail when FUNCTION's worst-case stack exceeds BYTES (repeatable)")
    args = ap.parse_args()
    budgets = {}
    for b in args.stack_budget:
        name, _, limit = b.partition("=")
        if not limit.isdigit():
            ap.error("--stack-budget wants FUNCTION=BYTES, not '%s'" % b)
        budgets[name] = int(limit)
    t = args.target
    elf = os.path.join(args.build, "obc.elf")

    text, data, bss, stack = image_sizes(args.tool_prefix + "size", elf)
    print("%s image: flash %d B (text %d + data %d), RAM %d B (data %d + bss %d) "
          "+ %d B stack reserve" % (t, text + data, text, data, data + bss, data, bss, stack))

    # the IGRF coefficient table: the whole one and the one this build keeps
    def table_bytes(obj):
        total = 0
        for line in run([args.tool_prefix + "nm", "-S", obj]).splitlines():
            parts = line.split()
            if len(parts) == 4 and parts[3].startswith("adcs_igrf_"):
                total += int(parts[1], 16)
        return total
    first = re.search(r"-DADCS_IGRF_FIRST_EPOCH=(\d+)", args.cc)
    print("%s igrf table: %d B for 1900-2030 (full), %d B for %s-2030 (this build)" % (
        t, table_bytes(os.path.join(args.build, "igrf_table_full.o")),
        table_bytes(os.path.join(args.build, "obj", "src", "adcs_igrf_table.o")),
        first.group(1) if first else "1900"))

    funcs, structs = public_api(args.headers)
    sizes = struct_sizes(args.cc, args.tool_prefix + "nm", structs, args.headers)
    for s in structs:
        print("%s sizeof %s: %d B" % (t, s, sizes[s]))

    ci_files = sorted(glob.glob(os.path.join(args.build, "obj", "src", "*.ci")))
    frames, calls, globals_ = load_callgraph(ci_files)
    disasm = load_disassembly(args.tool_prefix + "objdump", args.tool_prefix + "nm", elf)
    status = 0
    for f in sorted(set(budgets) - set(funcs)):
        print("%s stack %s: ERROR: a budget for a function the headers do not declare" % (t, f))
        status = 1
    for f in funcs:
        if f not in globals_:
            print("%s stack %s: ERROR: declared but not in the call graph" % (t, f))
            status = 1
            continue
        try:
            depth, chain = worst_case(globals_[f], frames, calls, globals_, disasm)
            print("%s stack %s: %d B (%s)" % (t, f, depth, " > ".join(chain)))
            if f in budgets and depth > budgets[f]:
                print("%s stack %s: %d B over its budget of %d B" % (t, f, depth, budgets[f]))
                status = 1
        except StackError as e:
            print("%s stack %s: ERROR: %s" % (t, f, e))
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
