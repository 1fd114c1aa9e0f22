#!/bin/sh
# stripes_run.sh [LIST] -- runs a job list (default tools/stripes_core.txt)
# on JOBS workers (default 1), niced, from the repository root; a job whose
# result exists skips itself (tools/stripes_jobs.sh), so a stopped study
# resumes where it was.  The workers read the list in order and take the
# next job nobody has claimed (a directory per job under
# ${OUT}/.claims.PID, made with mkdir: atomic, removed at the end).  Then
# writes the tables (tools/stripes_table.sh) and, when there are angle
# runs, convergence ladders, film-size pulls or the frank_K scan, their
# plots (tools/angle_svg.sh, tools/width_svg.sh, tools/size_svg.sh,
# tools/kscan_svg.sh).  A failed job is reported and the list goes on; the
# exit status is 1 if any failed.
set -u
list=${1:-tools/stripes_core.txt}
jobs=${JOBS:-1}
case $jobs in ''|*[!0-9]*|0) echo "stripes_run: JOBS=$jobs is not a positive whole number" >&2; exit 2 ;; esac
[ -r "$list" ] || { echo "stripes_run: $list: cannot read the job list" >&2; exit 2; }
claims=${OUT:-out/stripes}/.claims.$$
mkdir -p "$claims" || exit 2
# On an interrupt stop everything: the workers and their jobs ignore SIGINT
# (asynchronous lists of a shell without job control), so the whole process
# group gets SIGTERM.  A job stopped so leaves no result (lce writes under
# temporary names) and reruns next time.
trap 'trap - INT TERM; rm -rf "$claims"; kill -TERM 0 2> /dev/null; exit 130' INT TERM
# worker: runs the list's unclaimed jobs in order; a failure is one line
# in $claims/failed
worker() {
    n=0
    while IFS= read -r job; do
        case $job in ''|'#'*) continue ;; esac
        n=$((n + 1))
        mkdir "$claims/$n" 2> /dev/null || continue
        if ! nice -n 10 sh -c "$job"; then
            echo "stripes_run: job $n failed: $job" >&2
            echo "$n" >> "$claims/failed"
        fi
    done < "$list"
}
w=0
while [ "$w" -lt "$jobs" ]; do
    worker &
    w=$((w + 1))
done
wait
fails=0
[ -f "$claims/failed" ] && fails=$(wc -l < "$claims/failed")
rm -rf "$claims"
trap - INT TERM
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
