#!/bin/sh
# cases: 9 (the gate fails the stage on fewer: tools/gate.sh)
# make install into a temporary prefix, build the host example against it with pkg-config
# and run it on the sample data, check the installed tree, then make uninstall removes exactly
# what was installed. Usage: test/cli/install.sh BUILD_DIR
set -u
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "pass  install $1"; }
bad() { echo "FAIL  install $1: $2"; }
prefix=$tmp/prefix

if make -s BUILD="$build" install PREFIX="$prefix" > "$tmp/install.log" 2>&1; then ok make-install; else
    bad make-install "$(tail -n 5 "$tmp/install.log")"; exit 0; fi

find "$prefix" -type f | sed "s|^$prefix/||" | sort > "$tmp/files"
n_hdr=$(ls inc/adcs/*.h | wc -l)
if [ "$(grep -c '^include/adcs/.*\.h$' "$tmp/files")" -eq "$n_hdr" ] && grep -qx lib/libadcs.a "$tmp/files" &&
    grep -qx lib/arm-none-eabi/cortex-m7/libadcs.a "$tmp/files" && grep -qx lib/arm-none-eabi/cortex-m4f/libadcs.a "$tmp/files" &&
    grep -qx lib/pkgconfig/adcs.pc "$tmp/files" && grep -qx bin/adcs-sim "$tmp/files" && grep -qx bin/adcs-env "$tmp/files"; then
    ok installed-tree; else bad installed-tree "$(cat "$tmp/files")"; fi

# the M7 archive is an ARM archive, the host one is not
if arm-none-eabi-objdump -f "$prefix/lib/arm-none-eabi/cortex-m7/libadcs.a" 2>/dev/null | grep -q 'elf32-littlearm'; then
    ok cross-archive; else bad cross-archive "not an ARM archive"; fi

# an external program, built only from what pkg-config says
flags=$(PKG_CONFIG_PATH=$prefix/lib/pkgconfig pkg-config --cflags --libs adcs)
if cc -std=c99 -Wall -Wextra -Werror doc/examples/replay_csv.c $flags -o "$tmp/replay" 2> "$tmp/cc.log"; then
    ok pkg-config-build; else bad pkg-config-build "$(cat "$tmp/cc.log")"; fi
# (the data is consistent: the Sun moves, the gyro senses the Earth's rate; the table at rest stays within 0.01 deg)
if [ -x "$tmp/replay" ] && "$tmp/replay" < doc/examples/level_table.csv > "$tmp/out.csv" 2> "$tmp/err" &&
    [ "$(wc -l < "$tmp/out.csv")" -eq 301 ] && [ ! -s "$tmp/err" ] &&
    tail -n 1 "$tmp/out.csv" | awk -F, '{ exit !($3 * $3 < 1e-4 && $4 * $4 < 1e-4 && $5 * $5 < 1e-4) }'; then
    ok example-runs; else bad example-runs "$(tail -n 2 "$tmp/out.csv") $(cat "$tmp/err")"; fi
# a bad row is named by its line
printf 't_s,x\n1,2,3\n' | "$tmp/replay" > /dev/null 2> "$tmp/err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'line 2: expected 16 numbers' "$tmp/err"; then ok example-bad-row; else bad example-bad-row "exit $rc"; fi

# the shared files: every scenario, the plot tool and hil-run; the installed simulator finds a scenario
# by name there, from anywhere
n_scn=$(ls sim/scenarios/*.scn | wc -l)
if [ "$(grep -c '^share/adcs/scenarios/.*\.scn$' "$tmp/files")" -eq "$n_scn" ] && grep -qx share/adcs/plot_sim.sh "$tmp/files" &&
    grep -qx share/adcs/hil-run "$tmp/files"; then ok shared-files; else bad shared-files "$(grep share "$tmp/files")"; fi
if ( cd "$tmp" && "$prefix/bin/adcs-sim" --scenario maneuver --duration 1 --out "$tmp/run" > /dev/null 2>&1 ) &&
    [ -s "$tmp/run/maneuver.summary" ] && "$prefix/share/adcs/hil-run" --help | grep -q 'PREFIX/bin'; then
    ok installed-programs-find-their-files; else bad installed-programs-find-their-files "no run from the installed tree"; fi

# uninstall removes exactly what install wrote and the directories it left empty, and leaves what it did not
touch "$prefix/bin/someone-elses-tool"
make -s BUILD="$build" uninstall PREFIX="$prefix" > "$tmp/uninstall.log" 2>&1
left=$(find "$prefix" -type f | sed "s|^$prefix/||")
dirs=$(find "$prefix" -mindepth 1 -type d | sed "s|^$prefix/||")
if [ "$left" = "bin/someone-elses-tool" ] && [ "$dirs" = "bin" ]; then
    ok uninstall-exact; else bad uninstall-exact "left: $left; directories: $dirs"; fi
