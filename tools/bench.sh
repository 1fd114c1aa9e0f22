#!/bin/sh
# bench.sh -- the speed table of `make bench` (tools/BENCH.md explains it).
#
#   tools/bench.sh OUTDIR LABEL=BIN [LABEL=BIN ...]
#
# Runs `BIN bench MESH ... steps=N` on one core (taskset -c 0 when present)
# for the full step and with each optional term switched off, and prints a
# table of element-steps/s (best of BENCH_REPEAT runs) with the world's
# reserved size and the process's peak resident memory (VmHWM, read here
# from /proc, not by the simulator).  No pass/fail.
#
# Environment: BENCH_PAPER (meshes/film_paper.lcem), BENCH_BIG
# (meshes/film_big.lcem), BENCH_STEPS (200 on the paper mesh; a fifth of it
# on the big one), BENCH_REPEAT (1), BENCH_GMSH_MSH (build/msh/film_paper.msh
# build/msh/film_big.msh, left by `make meshes`: those present are also
# converted with msh2lce --no-reorder, gmsh's node order, to show what the
# converter's Hilbert order buys).  A LABEL starting with "omp" (an OpenMP
# build, make OMP=1) gets the full step with threads=1 on core 0 and
# threads=2 on cores 0 and 1 instead (per wall second: the scaling).
set -u
out=${1:?usage: bench.sh OUTDIR LABEL=BIN ...}
shift
paper=${BENCH_PAPER:-meshes/film_paper.lcem}
big=${BENCH_BIG:-meshes/film_big.lcem}
steps=${BENCH_STEPS:-200}
rep=${BENCH_REPEAT:-1}
gmsh_msh=${BENCH_GMSH_MSH:-build/msh/film_paper.msh build/msh/film_big.msh}
mkdir -p "$out"
pin=""
pin2=""
if command -v taskset >/dev/null 2>&1 && taskset -c 0 true 2>/dev/null; then
    pin="taskset -c 0"
    taskset -c 0,1 true 2>/dev/null && pin2="taskset -c 0,1"
fi
pin1=$pin

# run BIN MESH STEPS ARGS...: prints "rate hwm_kb reserved_bytes"
run() {
    bin=$1; mesh=$2; st=$3; shift 3
    best=0; hwm=0; res=0; i=0
    while [ $i -lt "$rep" ]; do
        i=$((i + 1))
        $pin "$bin" bench "$mesh" steps="$st" "$@" >"$out/run.txt" 2>&1 &
        pid=$!
        h=0
        while kill -0 $pid 2>/dev/null; do
            v=$(sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\).*/\1/p' \
                /proc/$pid/status 2>/dev/null)
            [ -n "$v" ] && h=$v
            sleep 0.1
        done
        wait $pid || { echo "FAILED: $bin bench $mesh $*" >&2; \
                       cat "$out/run.txt" >&2; echo "0 0 0"; return; }
        r=$(sed -n 's/^element_steps_per_s: //p' "$out/run.txt")
        res=$(sed -n 's/^memory_reserved_bytes: \([0-9]*\).*/\1/p' "$out/run.txt")
        best=$(awk -v a="$r" -v b="$best" 'BEGIN { print (a + 0 > b + 0) ? a : b }')
        [ "$h" -gt "$hwm" ] && hwm=$h
    done
    echo "$best $hwm $res"
}

row() { # LABEL MESHNAME TETS CASE RESULT
    set -- "$1" "$2" "$3" "$4" $5
    awk -v b="$1" -v m="$2" -v t="$3" -v c="$4" -v r="$5" -v h="$6" -v s="$7" \
        'BEGIN { printf "| %-5s | %-22s | %7s | %-15s | %6.1f | %9.0f | %9.0f |\n",
                 b, m, t, c, r / 1e6, s / 1048576, h / 1024 }'
}

tets() { sed -n 's/^tets: //p' "$out/run.txt"; }

echo "one core ($pin), steps=$steps on the paper mesh, best of $rep;"
echo "M/s = million element-steps per second of the whole step (lce_world_step)"
echo
echo "| build | mesh                   |    tets | case            |    M/s | world MiB | VmHWM MiB |"
echo "|-------|------------------------|---------|-----------------|--------|-----------|-----------|"
for lb in "$@"; do
    label=${lb%%=*}
    bin=${lb#*=}
    case $label in omp*)
        for m in "$paper" "$big"; do
            [ -f "$m" ] || continue
            st=$steps
            [ "$m" = "$big" ] && { st=$((steps / 5)); [ $st -lt 5 ] && st=5; }
            for th in 1 2; do
                pin=$pin1; [ $th = 2 ] && [ -n "$pin2" ] && pin=$pin2
                r=$(run "$bin" "$m" "$st" threads=$th)
                row "$label" "$(basename "$m" .lcem)" "$(tets)" "threads=$th" "$r"
            done
        done
        pin=$pin1
        continue ;;
    esac
    if [ -f "$paper" ]; then
        for c in "full" "nematic=0" "eta=0" "frank_mode=off" "relax_every=10" \
                 "nematic=0 eta=0"; do
            if [ "$c" = full ]; then args=""; else args=$c; fi
            # shellcheck disable=SC2086
            r=$(run "$bin" "$paper" "$steps" $args)
            row "$label" "$(basename "$paper" .lcem)" "$(tets)" "$c" "$r"
        done
    else
        echo "| $label | (no $paper) | | | | | |"
    fi
    if [ -f "$big" ]; then
        bs=$((steps / 5)); [ $bs -lt 5 ] && bs=5
        for c in "full" "nematic=0 eta=0"; do
            if [ "$c" = full ]; then args=""; else args=$c; fi
            # shellcheck disable=SC2086
            r=$(run "$bin" "$big" "$bs" $args)
            row "$label" "$(basename "$big" .lcem)" "$(tets)" "$c" "$r"
        done
    else
        echo "| $label | (no $big: make meshes) | | | | | |"
    fi
    conv=$(dirname "$bin")/msh2lce
    for msh in $gmsh_msh; do
        [ -f "$msh" ] && [ -x "$conv" ] || continue
        name=$(basename "$msh" .msh)
        st=$steps
        case $name in *big*) st=$((steps / 5)); [ $st -lt 5 ] && st=5 ;; esac
        "$conv" --no-reorder "$msh" "$out/${name}_gmsh.lcem" >/dev/null 2>&1 &&
        r=$(run "$bin" "$out/${name}_gmsh.lcem" "$st") &&
        row "$label" "$name/gmsh-order" "$(tets)" "full" "$r"
    done
done
rm -f "$out/run.txt"
