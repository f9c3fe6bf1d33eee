#!/bin/sh
# Install the Debian packages that the build and the tests need, and nothing else.
# Idempotent: a package that is already installed is left alone and nothing is printed for it.
# Usage: tools/deps.sh            (called by `make test`; safe to run by hand)
# Where it cannot install (not root, no apt-get) it stops with the exact command to run.
set -eu

# python3 runs cppcheck's MISRA addon and the scripts in tools/; valgrind counts instructions for `make bench`;
# gnuplot-nox draws the simulator's plots (`make sim`); doxygen builds the API reference (`make doc`);
# clang-14 and libclang-rt-14-dev build the libFuzzer harnesses (`make fuzz`); liblcm-dev, liblcm-bin
# (lcm-gen) and libglib2.0-dev (which `pkg-config lcm` needs) build the LCM messages; libsodium-dev
# authenticates the link's messages; gcovr reports the flight library's coverage (`make coverage`);
# parallel (GNU parallel) runs a Monte Carlo campaign's shards (doc/campaigns.md, test/cli/campaign.sh);
# libmicrohttpd-dev serves the browser ground station (adcs-ground serve) and libjs-chart.js its plots;
# chromium (headless), python3-websocket (its DevTools protocol), curl and fonts-dejavu-core test it
# (test/cli/ground_serve.sh); frama-c-base (Frama-C 25 with its EVA plug-in) runs `make proof`.
PKGS="libcmocka-dev pkg-config gcovr parallel cppcheck clang-tidy-14 gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm python3 valgrind gnuplot-nox doxygen clang-14 libclang-rt-14-dev liblcm-dev liblcm-bin libglib2.0-dev libsodium-dev libmicrohttpd-dev libjs-chart.js chromium python3-websocket curl fonts-dejavu-core frama-c-base"

missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing="$missing $p"
    fi
done

[ -z "$missing" ] && exit 0

if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null 2>&1; then
    echo "deps: missing packages:$missing" >&2
    echo "deps: install them with: sudo apt-get install -y$missing" >&2
    exit 1
fi

echo "deps: installing:$missing"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# shellcheck disable=SC2086
apt-get install -y -qq --no-install-recommends $missing >/dev/null
echo "deps: done"
