#!/bin/sh
# make mutate: each mutant of test/mutants/mutants.txt planted in src/ alone, the library and the tests it
# names rebuilt (under BUILD/mutate), those tests run (each within 600 s); a mutant is killed when one of
# them fails. The source is restored after each, and on any exit. Prints a line per mutant and
#   mutants: N run, K killed, S survived, E equivalent (not run), X stale
# and exits 1 when one survived, is stale or does not compile, or (the project's list) when a public function
# of src/ has no mutant in it.
# Usage: tools/mutate.sh BUILD_DIR [fast|full [LIST]]   (fast: the SET "fast" only; full, the default: all;
#        LIST another list of the same form, default test/mutants/mutants.txt)
set -u
build=$1/mutate
want=${2:-full}
list=${3:-test/mutants/mutants.txt}
backup=$(mktemp -d)
restore() {
    for f in "$backup"/*; do
        [ -f "$f" ] && cp "$f" "src/$(basename "$f")" # a new mtime: make rebuilds what the mutant built
    done
    rm -rf "$backup"
}
trap restore EXIT
trap 'exit 130' INT TERM
run=0
killed=0
survived=0
equivalent=0
stale=0
broken=0

# every public function has a mutant in the project's list (tools/mutant_coverage.py): a new one needs its own
if [ "$list" = test/mutants/mutants.txt ]; then
    if ! python3 tools/mutant_coverage.py "$list" > "$backup/.coverage"; then
        sed 's/^no mutant/mutate: no mutant/' "$backup/.coverage"; exit 1
    fi
    head -n 1 "$backup/.coverage"
fi

# the unmutated tree first: its tests must pass, or nothing below means anything
tests_all=$(grep -v '^#' "$list" | awk -F' [|] ' 'NF >= 6 && $5 !~ /^equivalent/ { print $5 }' | tr ' ' '\n' | sort -u)
if ! make -s BUILD="$build" $(for t in $tests_all; do printf '%s/test/%s ' "$build" "$t"; done) > "$backup/.build.log" 2>&1; then
    echo "mutate: the unmutated tree does not build"; tail -n 20 "$backup/.build.log"; exit 1
fi
for t in $tests_all; do
    if ! timeout 600 "$build/test/$t" > /dev/null 2>&1; then echo "mutate: $t fails without a mutant"; exit 1; fi
done

grep -v '^#' "$list" | grep -v '^ *$' > "$backup/.list"
while IFS= read -r line; do
    id=$(printf '%s' "$line" | awk -F' [|] ' '{ print $1 }')
    file=$(printf '%s' "$line" | awk -F' [|] ' '{ print $2 }')
    tests=$(printf '%s' "$line" | awk -F' [|] ' '{ print $5 }')
    set_=$(printf '%s' "$line" | awk -F' [|] ' '{ print $6 }')
    if [ "$want" = fast ] && [ "$set_" != fast ]; then
        continue
    fi
    case $tests in
    equivalent*) equivalent=$((equivalent + 1)); echo "equivalent  $id: ${tests#equivalent: }"; continue ;;
    esac
    base=$(basename "$file")
    [ -f "$backup/$base" ] || cp -p "$file" "$backup/$base"
    if ! printf '%s' "$line" | python3 -c '
import sys
f = sys.stdin.read().split(" | ")
path, orig, repl = f[1], f[2].replace("\\n", "\n"), f[3].replace("\\n", "\n")
s = open(path).read()
if s.count(orig) != 1:
    sys.exit(1)
open(path, "w").write(s.replace(orig, repl, 1))
'; then
        stale=$((stale + 1))
        echo "STALE       $id: its original text is not in $file exactly once"
        continue
    fi
    run=$((run + 1))
    if ! make -s BUILD="$build" $(for t in $tests; do printf '%s/test/%s ' "$build" "$t"; done) > "$backup/.build.log" 2>&1; then
        broken=$((broken + 1))
        echo "NO BUILD    $id: the mutant does not compile (not a test of the tests)"
    else
        caught=""
        for t in $tests; do
            if ! timeout 600 "$build/test/$t" > /dev/null 2>&1; then
                caught=$t
                break
            fi
        done
        if [ -n "$caught" ]; then
            killed=$((killed + 1))
            echo "killed      $id by $caught"
        else
            survived=$((survived + 1))
            echo "SURVIVED    $id ($file): $tests pass with it"
        fi
    fi
    cp "$backup/$base" "$file" # (a new mtime: the next build drops the mutant's object)
done < "$backup/.list"
echo "mutants: $run run, $killed killed, $survived survived, $equivalent equivalent (not run), $stale stale"
[ $survived -eq 0 ] && [ $stale -eq 0 ] && [ $broken -eq 0 ]
