#!/usr/bin/env python3
"""Write the summary table of doc/performance.md from the outputs of `make bench` and `make size`,
and the README's performance figures from that table; or check them against a fresh measurement.

Usage: perf_report.py BENCH_LOG SIM_BENCH_LOG SIZE_LOG LCM_BENCH_LOG DOC README          (make bench)
       perf_report.py --check BENCH_LOG SIM_BENCH_LOG SIZE_LOG DOC README                 (make test)
The first replaces everything between the lines '<!-- bench:begin -->' and '<!-- bench:end -->' in DOC
with a table of every figure (instructions and ns per call, the simulator's speed, flash, RAM, stack and
the executive's size per target), the commit and the compilers, beside the published anchors; then the
README's parts between '<!-- BEGIN readme-performance -->' / '<!-- BEGIN readme-lcm-figures -->' and
their END lines, from that table.
The second (logs of `adcs-bench --instructions`, `sim_bench.sh --instructions` and `make size`) exits 1,
naming the figure, when a deterministic figure of DOC's table (an instruction count, a size in bytes)
is not what was measured now, or when the README's parts are not what DOC's table gives. Instruction
counts may differ by 0.1% (INSTR_TOLERANCE: what is left of the machine in them, libc's own choice of
code paths); sizes in bytes must be equal. Wall-clock figures are the day's machine's and not checked.
"""
import re
import subprocess
import sys


def sh(cmd):
    try:
        return subprocess.run(cmd, shell=True, capture_output=True, text=True, check=False).stdout.strip()
    except OSError:
        return "?"


INSTR_TOLERANCE = 1e-3
BEGIN, END = "<!-- bench:begin -->", "<!-- bench:end -->"


def measured_rows(bench, simb, size, lcmb):
    """The table's rows (figure, measured, budget, met) from the logs; lcmb None: no LCM rows."""
    rows = []
    budgets = {"igrf_geodetic (cached time)": "≤ 6,000 instructions",
               "adcs_step (estimator cycle, SVD-aided EKF, POINT)": "≤ 25,000 instructions"}
    for line in open(bench, encoding="utf-8"):
        m = re.match(r"(.+): (\d+) instructions/call(?:, (\d+) ns/call)?$", line.strip())
        if m:
            name, ins = m.group(1), int(m.group(2))
            ns = f", {int(m.group(3)):,} ns" if m.group(3) else ""
            b = budgets.get(name, "")
            met = ""
            if b:
                limit = int(re.sub(r"[^\d]", "", b))
                met = "yes" if ins <= limit else f"**no** ({ins / limit:.1f}×)"
            rows.append((f"`{name}`", f"{ins:,} instructions{ns}", b, met))
    # tools/cycle_breakdown.sh's lines, appended to the same log: each file's own share of one cycle
    cycle = [(m.group(1), int(m.group(2))) for m in
             (re.match(r"cycle: (.+) (\d+)$", line.strip()) for line in open(bench, encoding="utf-8")) if m]
    total = sum(n for _, n in cycle)
    for where, n in cycle:
        rows.append((f"estimator cycle, own code of {where}", f"{n:,} instructions", f"{100.0 * n / total:.1f}%", ""))
    for line in open(simb, encoding="utf-8"):
        m = re.match(r"adcs-sim maneuver, 3600 s simulated with CSV: best ([\d.]+) s \((\d+)x real time\), median ([\d.]+) s", line)
        if m:
            best = float(m.group(1))
            rows.append(("simulator, 1 h of the maneuver with CSV (best of 5; median)",
                         f"{best:.3f} s = {int(m.group(2)):,}× real time; median {m.group(3)} s", "", ""))
        m = re.match(r"adcs-sim maneuver, 3600 s simulated: ([\d.e+]+) instructions", line)
        if m:
            v = float(m.group(1))
            rows.append(("simulator, 1 h of the maneuver (callgrind)", f"{v:.3g} instructions", "≤ 1.0e9 instructions",
                         "yes" if v <= 1.0e9 else f"**no** ({v / 1.0e9:.1f}×)"))
    lcm_rows = []
    for line in (open(lcmb, encoding="utf-8") if lcmb else []):
        m = re.match(r"lcm lockstep round trip over udpm loopback: median of 5 runs p50 ([\d.]+) us, p90 ([\d.]+) us", line)
        if m:
            p50 = float(m.group(1))
            lcm_rows.append(("LCM lockstep control-step round trip, udpm loopback (median of 5 runs)",
                             f"p50 {p50:.0f} µs, p90 {float(m.group(2)):.0f} µs", "< 1 ms median",
                             "yes" if p50 < 1000.0 else "**no**"))
        m = re.match(r"lcm lockstep maneuver .*: best ([\d.]+) s \((\d+)x real time\), median ([\d.]+) s \((\d+)x\)", line)
        if m:
            med = int(m.group(4))
            lcm_rows.append(("LCM lockstep 90-s maneuver, two processes (median of 5; best)",
                             f"{float(m.group(3)):.3f} s = {med:,}× real time; best {m.group(1)} s", "≥ 100× real time",
                             "yes" if med >= 100 else "**no**"))
        if line.startswith("lcm: not measured"):
            lcm_rows.append(("LCM control-step round trip", line.strip()[5:], "< 1 ms median", "—"))
    if lcmb is not None:
        rows += lcm_rows or [("LCM control-step round trip", "not measured (no LCM log given)", "< 1 ms median", "—")]
    for line in open(size, encoding="utf-8"):
        line = line.strip()
        m = re.match(r"(M7|M4) image: flash (\d+) B .*RAM (\d+) B", line)
        if m:
            flash = int(m.group(2))
            b, met = ("≤ 48 KiB", "yes" if flash <= 49152 else f"**no** ({flash / 49152:.1f}×)") if m.group(1) == "M7" else ("", "")
            rows.append((f"{m.group(1)} whole-library image: flash, static RAM", f"{flash:,} B, {int(m.group(3)):,} B", b, met))
        m = re.match(r"(M7|M4) sizeof adcs_t: (\d+) B", line)
        if m:
            v = int(m.group(2))
            rows.append((f"{m.group(1)} `sizeof(adcs_t)`", f"{v:,} B", "≤ 4,096 B", "yes" if v <= 4096 else "**no**"))
        m = re.match(r"(M7|M4) stack (adcs_step|adcs_init): (\d+) B", line)
        if m:
            v = int(m.group(3))
            b, met = ("≤ 2,048 B", "yes" if v <= 2048 else f"**no** ({v / 2048:.1f}×)") if m.group(1) == "M7" else ("", "")
            rows.append((f"{m.group(1)} worst-case stack of `{m.group(2)}`", f"{v:,} B", b, met))
    return rows


def doc_rows(text):
    """DOC's table as {figure: (measured, budget, met)}."""
    table = text.split(BEGIN, 1)[1].split(END, 1)[0]
    rows = {}
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0] not in ("figure", "---"):
            rows[cells[0]] = tuple(cells[1:])
    return rows


def deterministic(measured):
    """The figures of a 'measured' cell that do not depend on the machine: instructions, bytes."""
    ins = [float(x.replace(",", "")) for x in re.findall(r"([\d,.e+]+) instructions", measured)]
    size = [int(x.replace(",", "")) for x in re.findall(r"([\d,]+) B\b", measured)]
    return ins, size


def readme_parts(table):
    """The README's performance sentences, from DOC's table {figure: (measured, budget, met)}."""
    def ins(name):
        return deterministic(table[f"`{name}`"][0])[0][0]
    step = "adcs_step (estimator cycle, SVD-aided EKF, POINT)"
    step_met = table[f"`{step}`"][2]
    perf = (f"are met. An IGRF evaluation at degree 13 with the date's coefficients cached costs "
            f"{ins('igrf_geodetic (cached time)'):,.0f}\ninstructions on x86-64; a full estimator cycle of "
            f"`adcs_step` {ins(step):,.0f} (its budget is 25,000: "
            f"{'met' if step_met == 'yes' else 'not met yet, see there'}).")
    parts = {"readme-performance": perf}
    rt = table.get("LCM lockstep control-step round trip, udpm loopback (median of 5 runs)")
    man = table.get("LCM lockstep 90-s maneuver, two processes (median of 5; best)")
    if rt and man:
        p50 = re.match(r"p50 (\d+) µs", rt[0]).group(1)
        m = re.match(r"([\d.]+) s = ([\d,]+)× real time", man[0])
        parts["readme-lcm-figures"] = (
            f"Figures (`make bench`, `doc/performance.md`, which it writes; wall-clock, this machine's): in "
            f"lockstep over udpm on\nloopback the control-step round trip (sample out, actuator command back) "
            f"is {p50} µs at the median, and the 90-s\nmaneuver takes {m.group(1)} s, {m.group(2)} times "
            f"faster than real time.")
    return parts


def splice(text, name, body):
    """text with the lines between '<!-- BEGIN name -->' and '<!-- END name -->' replaced by body."""
    b, e = f"<!-- BEGIN {name} -->", f"<!-- END {name} -->"
    if b not in text or e not in text:
        sys.exit(f"perf_report: the README lacks the {b} / {e} markers")
    head, rest = text.split(b, 1)
    _, tail = rest.split(e, 1)
    return head + b + "\n" + body + "\n" + e + tail


def check(bench, simb, size, doc, readme):
    text = open(doc, encoding="utf-8").read()
    table = doc_rows(text)
    bad = 0
    fresh = measured_rows(bench, simb, size, None)
    for name, measured, _, _ in fresh:
        if name not in table:
            print(f"perf_report: {doc} has no row '{name}' (make bench)")
            bad += 1
            continue
        (ins_now, size_now), (ins_doc, size_doc) = deterministic(measured), deterministic(table[name][0])
        if len(ins_now) != len(ins_doc) or size_now != size_doc or any(
                abs(a - b) > INSTR_TOLERANCE * b for a, b in zip(ins_now, ins_doc)):
            print(f"perf_report: {doc}: {name}: the table says '{table[name][0]}', measured now '{measured}' (make bench)")
            bad += 1
    if not any(name.startswith("estimator cycle, own code") for name, _, _, _ in fresh):
        print("perf_report: no 'cycle:' lines in the bench log (tools/cycle_breakdown.sh)")
        bad += 1
    if len(fresh) < 12:
        print(f"perf_report: only {len(fresh)} figures measured: a log is incomplete")
        bad += 1
    rtext = open(readme, encoding="utf-8").read()
    for name, body in readme_parts(table).items():
        if splice(rtext, name, body) != rtext:
            print(f"perf_report: {readme} is stale in {name} against {doc}'s table (make bench)")
            bad += 1
    print(f"perf_report: {len(fresh)} deterministic figures checked against {doc}, {bad} stale")
    return 1 if bad else 0


def main():
    if sys.argv[1] == "--check":
        sys.exit(check(*sys.argv[2:7]))
    bench, simb, size, lcmb, doc, readme = sys.argv[1:7]
    rows = measured_rows(bench, simb, size, lcmb)
    commit = sh("git rev-parse --short HEAD")
    dirty = " (with uncommitted changes)" if sh("git status --porcelain --untracked-files=no") else ""
    gcc = sh("gcc --version | head -n 1")
    agcc = sh("arm-none-eabi-gcc --version | head -n 1")
    vg = sh("valgrind --version")
    out = [f"Generated by `make bench` at commit `{commit}`{dirty}; host {gcc} `-O2`, {vg}; OBC {agcc} `-Os`.",
           "Instructions are callgrind's, with glibc's libm and string functions pinned to their baseline x86-64 code",
           "(the same count on every x86-64 machine; `make test` checks them and the sizes against a fresh",
           "measurement); nanoseconds and seconds are this machine's wall clock, indicative only.",
           "", "| figure | measured | budget | met |", "|---|---|---|---|"]
    out += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows if not a.startswith("estimator cycle, own code")]
    out += ["", "Where one estimator cycle of `adcs_step` goes (`tools/cycle_breakdown.sh`: callgrind's self cost of each",
            "function, summed by the file it is in; the generic matrix kernels of `adcs_math.c` serve every filter):",
            "", "| figure | measured | share of the cycle | |", "|---|---|---|---|"]
    out += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows if a.startswith("estimator cycle, own code")]
    out += ["", "Anchors (published figures, not measured here): NOAA's geomag70.c about 13,800 and NOAA's WMM",
            "library about 18,900 instructions per degree-13 field evaluation, the latter with 8 heap allocations."]
    text = open(doc, encoding="utf-8").read()
    if BEGIN not in text or END not in text:
        sys.exit(f"perf_report: {doc} lacks the {BEGIN} / {END} markers")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    text = head + BEGIN + "\n" + "\n".join(out) + "\n" + END + tail
    open(doc, "w", encoding="utf-8").write(text)
    rtext = open(readme, encoding="utf-8").read()
    for name, body in readme_parts(doc_rows(text)).items():
        rtext = splice(rtext, name, body)
    open(readme, "w", encoding="utf-8").write(rtext)
    print(f"perf_report: {len(rows)} figures written to {doc}, the README's figures from them")


if __name__ == "__main__":
    main()
