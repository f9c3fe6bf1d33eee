#!/bin/sh
# Prove from the built archive that the flight library is libc/libm-only and
# holds no mutable state. Usage: tools/symcheck.sh build/lib/libadcs.a
#  1. every symbol the archive needs from outside is on the whitelist below;
#  2. no object defines data or bss (mutable globals or statics): only code
#     and read-only data are allowed.
set -u
lib=$1
NM=${NM:-nm}

# libm and the few libc memory functions the flight code may call
WHITELIST="sqrt sin cos tan asin acos atan atan2 sincos hypot fabs fmod fmax fmin floor ceil
exp log pow cbrt memcpy memset memmove memcmp"

status=0
# an archive that is not there, or that nm cannot read, proves nothing: a failure, not a pass
if [ ! -r "$lib" ] || ! $NM "$lib" > /dev/null 2>&1; then
    echo "symcheck: $lib is missing or not an archive nm can read"
    exit 1
fi
defined=$($NM --defined-only "$lib" 2>/dev/null | awk 'NF == 3 {print $3}' | sort -u)
needed=$($NM -u "$lib" 2>/dev/null | awk 'NF >= 2 && $1 == "U" {print $2}' | sort -u)
for sym in $needed; do
    if echo "$defined" | grep -qx "$sym"; then
        continue
    fi
    if ! echo "$WHITELIST" | tr ' ' '\n' | grep -qx "$sym"; then
        echo "symcheck: $lib needs '$sym', which is not on the libc/libm whitelist"
        status=1
    fi
done
mutable=$($NM --defined-only "$lib" | awk 'NF == 3 && $2 ~ /^[DdBbCcGgSs]$/ {print $3}')
if [ -n "$mutable" ]; then
    echo "symcheck: $lib defines mutable data (globals or statics):" $mutable
    status=1
fi
if [ $status -eq 0 ]; then
    echo "symcheck: $lib needs only:" $(for s in $needed; do echo "$defined" | grep -qx "$s" || echo "$s"; done)
    echo "symcheck: no data or bss symbols"
fi
exit $status
