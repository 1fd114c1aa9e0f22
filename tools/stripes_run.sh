#!/bin/sh
# stripes_run.sh [LIST] -- runs a job list (default tools/stripes_jobs.txt)
# one job at a time, niced, from the repository root; a job whose result
# exists skips itself (tools/stripes_jobs.sh), so a stopped study resumes
# where it was.  Then writes the tables (tools/stripes_table.sh) and, when
# there are angle runs, convergence ladders, film-size pulls or the
# frank_K scan, their plots (tools/angle_svg.sh, tools/width_svg.sh,
# tools/size_svg.sh, tools/kscan_svg.sh).  A failed
# job is reported and the list goes on; the exit status is 1 if any failed.
set -u
list=${1:-tools/stripes_jobs.txt}
fails=0
n=0
while IFS= read -r job; do
    case $job in ''|'#'*) continue ;; esac
    n=$((n + 1))
    if ! nice -n 10 sh -c "$job"; then
        echo "stripes_run: job $n failed: $job" >&2
        fails=$((fails + 1))
    fi
done < "$list"
sh tools/stripes_table.sh
if [ "$(wc -l < "${OUT:-out/stripes}/angles.csv")" -gt 1 ]; then
    sh tools/angle_svg.sh
fi
if [ "$(wc -l < "${OUT:-out/stripes}/conv.csv")" -gt 1 ]; then
    sh tools/width_svg.sh
fi
if [ "$(wc -l < "${OUT:-out/stripes}/sizes.csv")" -gt 1 ]; then
    sh tools/size_svg.sh
fi
if [ "$(wc -l < "${OUT:-out/stripes}/kscan.csv")" -gt 1 ]; then
    sh tools/kscan_svg.sh
fi
for r in 3 2; do # the finer mesh's calibrated angle runs, when there are any
    if [ "$(wc -l < "${OUT:-out/stripes}/cangles_r$r.csv")" -gt 1 ]; then
        TITLE="film_s$r calibrated, 1e-4 N, median of seeds" \
            sh tools/angle_svg.sh "${OUT:-out/stripes}/cangles_r$r.csv" "${OUT:-out/stripes}/angle_cal.svg"
        break
    fi
done
[ "$fails" -eq 0 ]
