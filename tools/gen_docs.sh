#!/bin/sh
# The docs' generated parts, between their markers, from the programs that own the facts:
#   doc/scenarios.md   every scenario key, its default and range (adcs-sim --keys-markdown)
#   doc/csv.md         the CSV log's columns (adcs-sim --csv-markdown, from the writer's own table)
#   doc/validation.md  every scenario in the ideal and the realistic setting (tools/scenario_table.sh)
#   README.md          make sim's summary table, its maneuver row (tools/summary_row.awk)
# and checks (never rewrites) sim/README.md's tables of presets, sensors, motor and disturbances (tools/preset_table.py)
# Usage: tools/gen_docs.sh BUILD_DIR          rewrite them in place (make docs)
#        tools/gen_docs.sh BUILD_DIR --check  exit 1, naming the file, when one is stale (make test)
set -u
build=$1
mode=${2:-}
status=0
tmp=$(mktemp)
trap 'rm -f "$tmp" "$tmp.new"' EXIT

# replace FILE's lines between "<!-- BEGIN NAME -->" and "<!-- END NAME -->" with stdin
splice() {
    file=$1
    name=$2
    cat > "$tmp"
    awk -v b="<!-- BEGIN $name -->" -v e="<!-- END $name -->" -v gen="$tmp" '
        $0 == b { print; while ((getline l < gen) > 0) print l; skip = 1; next }
        $0 == e { skip = 0 }
        !skip { print }' "$file" > "$tmp.new"
    if [ "$mode" = "--check" ]; then
        if ! cmp -s "$file" "$tmp.new"; then
            echo "gen_docs: $file is stale in $name (make docs)"
            diff "$file" "$tmp.new" | head -n 10
            status=1
        fi
    else
        cp "$tmp.new" "$file"
    fi
}

"$build/bin/adcs-sim" --keys-markdown | splice doc/scenarios.md scenario-keys
"$build/bin/adcs-sim" --csv-markdown | splice doc/csv.md csv-columns
sh tools/scenario_table.sh "$build" | splice doc/validation.md scenario-table
"$build/bin/adcs-sim" --scenario maneuver --no-csv --out "$tmp.run" > /dev/null
{ awk -v header=1 -f tools/summary_row.awk /dev/null; awk -v n=maneuver -f tools/summary_row.awk "$tmp.run/maneuver.summary"; } |
    sed 's/^/    /' | splice README.md readme-summary-table
rm -rf "$tmp.run"
# sim/README.md's tables of figures are written by hand: checked against the simulator's, never rewritten
python3 tools/preset_table.py "$build" > "$tmp" || { cat "$tmp"; status=1; }
exit $status
