#!/bin/sh
# stripes_docs.sh [OUT] -- copies the stripe study's tables and plots from
# OUT (default out/stripes, written by tools/stripes_run.sh) into the docs:
# OUT/stripes.md as tools/stripes_tables.md, headed by the commit, the date
# and how many runs' results OUT holds, and each plot OUT has
# (kscan.svg, size.svg, width.svg, angle.svg, angle_cal.svg) over its
# committed copy in tools/.  Written under a temporary name and renamed,
# so an error leaves the old copies.
set -u
out=${1:-out/stripes}
[ -s "$out/stripes.md" ] || { echo "stripes_docs: $out/stripes.md: missing (run make stripes first)" >&2; exit 2; }
rev=$(git rev-parse --short HEAD 2> /dev/null || echo unknown)
runs=$(ls "$out"/*/summary.txt "$out"/*/ladder.txt 2> /dev/null | wc -l)
{
    echo "# The stripe study's tables (generated)"
    echo
    echo "Written by \`make stripes-docs\` (tools/stripes_docs.sh) from $out/stripes.md at commit $rev on $(date -u +%Y-%m-%d), from the $runs runs' results that directory held (tools/stripes_table.sh; the job lists tools/stripes_jobs.txt and tools/stripes_core.txt).  tools/BENCH.md reads these tables section by section, with the runs' commits and binaries."
    echo
    cat "$out/stripes.md"
} > tools/stripes_tables.md.tmp || { rm -f tools/stripes_tables.md.tmp; exit 1; }
mv tools/stripes_tables.md.tmp tools/stripes_tables.md
for f in kscan size width angle angle_cal; do
    if [ -s "$out/$f.svg" ]; then
        cp "$out/$f.svg" "tools/$f.svg.tmp" && mv "tools/$f.svg.tmp" "tools/$f.svg" || exit 1
        echo "stripes_docs: tools/$f.svg"
    fi
done
echo "stripes_docs: tools/stripes_tables.md ($runs runs)"
