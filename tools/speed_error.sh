#!/usr/bin/env bash
# speed_error.sh -- the speed-against-error study of the 90-degree film
# (issue 6, tools/BENCH.md "Speed against error").
#
#   tools/speed_error.sh [OUTDIR]        (default build/speed_error)
#
# Runs the 90-degree film scene with one setting changed at a time, and
# compares each run with a reference run at the highest fidelity in the
# list: (a) relative L2 error of the engineering stress over the common
# strain range, (b) relative error of the threshold strain (first strain at
# which <sin^2 phi> exceeds 0.05), (c) relative error of the stripe width
# at the centre (analysis.csv, column stripe_width_centre_m, at the strain
# STRIPE_AT) when the run driver writes it.  Prints a table (Markdown) and
# writes OUTDIR/speed_error.md and OUTDIR/speed_error.svg (wall time against
# each of the three errors, a panel each).  Set JOBS=2 to run two variants side by side,
# ONLY="ref name ..." to run and tabulate only those variants.
# The *_qs variants are the quasi-static solver (solver = fire,
# src/quasistatic.c): no speed, no inertia, the same reference; the
# *_lbfgs_* ones the same increments minimised by L-BFGS (src/lbfgs.c)
# with the rest-state factor (lbfgs_tangent=0, as measured in session 14),
# *_tangent_* with the tangent factor (the default since session 15),
# _t2 on two threads (binary O), big_* with film_big's factor (B);
# *_anpf_* with element = anpf (issue 21), against the same plain-element
# reference (whose own locking error is part of what they are measured by).
# big_qs_de0.01 (film_big, quasi-static in 1% increments, ~1.7 h on one
# core) is the mesh check: the paper-mesh and coarser runs are compared with
# it in a second table.
set -u
cd "$(dirname "$0")/.."
OUT=${1:-build/speed_error}
# the fast build (the physics is the portable build's; tests/README.md)
LCE=${LCE:-build/fast/lce}
LCE_FLOAT=${LCE_FLOAT:-build/fast-float/lce}
LCE_OMP=${LCE_OMP:-build/fast-omp/lce}   # binary O: make FAST=1 OMP=1
LCE_BIG=${LCE_BIG:-build/fast-big/lce}   # binary B: film_big's factor
JOBS=${JOBS:-1}
ONLY=${ONLY:-}
STRAIN_END=${STRAIN_END:-0.3}
STRIPE_AT=${STRIPE_AT:-0.15}
SCENE=meshes/scenes/film90_default.scene
COMMON="vol_mode=j strain_end=$STRAIN_END images_at=none vtk_at=none sample_every=0.0025"
# SVG: three panels, wall time (log x) against the stress, threshold and
# stripe-width errors (log y), one labelled dot per setting, coloured by kind.
# plot_svg TABLE.md OUT.svg
plot_svg() {
awk -F'|' '
# one panel: wall time (log x) against |error| in column c (log y), its top
# edge at y offset oy (errors below 1e-3, 0 included, on the floor; nan
# left out).  Labels take the first of 25 offsets where they
# overlap no label of the panel (a box of 5.5 px per character, 11 high).
function panel(c, oy, title,    i, k, x, y, lx, ly, y2, kd, wl, lxp, tr, dy, ty, hit, q, nb, v) {
    y1 = oy + 30; y0 = oy + PH - 40;
    print "<rect x=\"" x0 "\" y=\"" y1 "\" width=\"" x1 - x0 "\" height=\"" y0 - y1 "\" fill=\"none\" stroke=\"#000\"/>";
    print "<text x=\"" (x0 + x1) / 2 "\" y=\"" y1 - 10 "\" font-size=\"13\" text-anchor=\"middle\">" title "</text>";
    for (k = lt0; k <= lt1; k++) { x = x0 + (k - lt0) / (lt1 - lt0) * (x1 - x0);
        print "<text x=\"" x "\" y=\"" y0 + 16 "\" font-size=\"12\" text-anchor=\"middle\">1e" k "</text>" }
    for (k = le0; k <= le1; k++) { y = y0 - (k - le0) / (le1 - le0) * (y0 - y1);
        print "<text x=\"" x0 - 6 "\" y=\"" y + 4 "\" font-size=\"12\" text-anchor=\"end\">1e" k "</text>" }
    print "<text x=\"" (x0 + x1) / 2 "\" y=\"" y0 + 32 "\" font-size=\"12\" text-anchor=\"middle\">wall time (s)</text>";
    print "<text x=\"24\" y=\"" (y0 + y1) / 2 "\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 24 " (y0 + y1) / 2 ")\">relative error</text>";
    y2 = y0 - (log(0.02) / log(10) - le0) / (le1 - le0) * (y0 - y1);
    print "<line x1=\"" x0 "\" y1=\"" y2 "\" x2=\"" x1 "\" y2=\"" y2 "\" stroke=\"#c00\" stroke-dasharray=\"4,3\"/>";
    print "<text x=\"" x0 + 4 "\" y=\"" y2 + 12 "\" font-size=\"11\" fill=\"#c00\">2%</text>";
    nb = 0;
    for (i = 1; i <= n; i++) {
        v = err[i, c]; if (v == "nan") continue;   # 0 (under the 3 digits): on the floor
        v = v < 0 ? -v : v;
        lx = log(t[i]) / log(10);
        if (v < 1e-3) ly = le0; else ly = log(v) / log(10);
        if (ly > le1) ly = le1;
        x = x0 + (lx - lt0) / (lt1 - lt0) * (x1 - x0); y = y0 - (ly - le0) / (le1 - le0) * (y0 - y1);
        kd = l[i] ~ /tangent/ ? "tangent" : (l[i] ~ /lbfgs/ ? "lbfgs" : (l[i] ~ /_qs/ ? "qs" : (l[i] ~ /float/ ? "float" : "dyn")));
        print "<circle cx=\"" x "\" cy=\"" y "\" r=\"4\" fill=\"" ck[kd] "\"/>";
        wl = 5.5 * length(l[i]); lxp = x + 6;
        if (lxp + wl > W - 4) lxp = x - 6 - wl;   # left of the dot at the right edge
        for (tr = 0; tr < 25; tr++) {
            dy = (tr % 2 ? 1 : -1) * int((tr + 1) / 2) * 11;
            ty = y - 2 + dy; hit = ty < y1 + 11 || ty > y0 - 3;   # inside the frame
            for (q = 1; q <= nb && !hit; q++)
                hit = lxp < bx1[q] && lxp + wl > bx0[q] && ty - 9 < by1[q] && ty + 2 > by0[q];
            if (!hit) break }
        if (hit) { dy = 0; ty = y - 2 }   # no free place: beside the dot
        nb++; bx0[nb] = lxp; bx1[nb] = lxp + wl; by0[nb] = ty - 9; by1[nb] = ty + 2;
        if (dy != 0)
            print "<line x1=\"" x "\" y1=\"" y "\" x2=\"" (lxp > x ? lxp : lxp + wl) "\" y2=\"" ty - 3 "\" stroke=\"#999\" stroke-width=\"0.5\"/>";
        print "<text x=\"" lxp "\" y=\"" ty "\" font-size=\"10\" fill=\"" ck[kd] "\">" l[i] "</text>" }
}
/^$/ { stop = 1 }
NR > 2 && !stop { for (f = 5; f <= 11; f++) gsub(/ /, "", $f); split($2, nm, " ");
    gsub(/ /, "", $3);   # the reference itself and runs that did not finish are left out
    if ($5 + 0 > 0 && $3 == "ok" && nm[1] != "ref") { n++; t[n] = $5; l[n] = nm[1]; err[n, 7] = $7; err[n, 9] = $9; err[n, 11] = $11 } }
END { W = 640; PH = 400; H = 3 * PH + 40; x0 = 80; x1 = 600;
      lt0 = 0; lt1 = 4; le0 = -3; le1 = 0;
      ck["qs"] = "#1a7f37"; ck["float"] = "#c2560c"; ck["dyn"] = "#22a"; ck["lbfgs"] = "#8e24aa"; ck["tangent"] = "#d81b60";
      kn["qs"] = "quasi-static (FIRE)"; kn["float"] = "float (REAL=float)"; kn["dyn"] = "dynamic, double";
      kn["lbfgs"] = "L-BFGS, rest"; kn["tangent"] = "L-BFGS, tangent";
      ky[1] = "dyn"; ky[2] = "float"; ky[3] = "qs"; ky[4] = "lbfgs"; ky[5] = "tangent";
      print "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" W "\" height=\"" H "\">";
      print "<rect x=\"0\" y=\"0\" width=\"" W "\" height=\"" H "\" fill=\"#fff\"/>";
      for (j = 1; j <= 5; j++) {   # the legend, once, at the top
          print "<circle cx=\"" x0 - 60 + 120 * (j - 1) "\" cy=\"16\" r=\"4\" fill=\"" ck[ky[j]] "\"/>";
          print "<text x=\"" x0 - 52 + 120 * (j - 1) "\" y=\"20\" font-size=\"11\">" kn[ky[j]] "</text>" }
      panel(7, 30, "(a) stress-strain curve, relative L2 over 0-30% strain");
      panel(9, 30 + PH, "(b) threshold strain (first &lt;sin^2 phi&gt; &gt; 0.05), |relative error|");
      panel(11, 30 + 2 * PH, "(c) stripe width at the centre at 15% strain, |relative error|");
      print "</svg>" }' "$1" > "$2"
}

# PLOT_FROM=FILE: draw OUTDIR/speed_error.svg from the first study table in
# FILE (e.g. tools/BENCH.md, whose table merges runs of several sessions)
# and stop: nothing is built or run.
if [ -n "${PLOT_FROM:-}" ]; then
    tab=$(awk '/^[|] setting [|] status [|]/ { on = 1 } on && !/^[|]/ { exit } on' "$PLOT_FROM")
    [ -n "$tab" ] || { echo "speed_error.sh: $PLOT_FROM: no study table" >&2; exit 1; }
    mkdir -p "$OUT" && printf '%s\n' "$tab" | plot_svg /dev/stdin "$OUT/speed_error.svg.tmp" &&
        mv "$OUT/speed_error.svg.tmp" "$OUT/speed_error.svg" || exit 1
    echo "wrote $OUT/speed_error.svg from $PLOT_FROM"
    exit 0
fi
mkdir -p "$OUT"
[ -x "$LCE" ] || make -s FAST=1 BUILD=build/fast
[ -x "$LCE_FLOAT" ] || make -s FAST=1 REAL=float BUILD=build/fast-float
[ -x "$LCE_OMP" ] || make -s FAST=1 OMP=1 BUILD=build/fast-omp
[ -x "$LCE_BIG" ] || make -s FAST=1 CHOL_BLOCKS=24000000 BUILD=build/fast-big

# name | binary | overrides (on top of COMMON)
VARIANTS=$(cat <<'EOF'
ref|D|mesh=meshes/film_paper.lcem speed=0.05
big_qs_de0.01|D|mesh=meshes/film_big.lcem solver=fire qs_strain_step=0.01
coarse_v0.05|D|mesh=meshes/film_coarse.lcem speed=0.05
coarse_v0.1|D|mesh=meshes/film_coarse.lcem speed=0.1
coarse_v0.2|D|mesh=meshes/film_coarse.lcem speed=0.2
coarse_v0.4|D|mesh=meshes/film_coarse.lcem speed=0.4
coarse_cfl0.25|D|mesh=meshes/film_coarse.lcem speed=0.2 cfl_fraction=0.25
coarse_cfl0.9|D|mesh=meshes/film_coarse.lcem speed=0.2 cfl_fraction=0.9
coarse_ms4|D|mesh=meshes/film_coarse.lcem speed=0.1 mass_scale=4
coarse_ms16|D|mesh=meshes/film_coarse.lcem speed=0.05 mass_scale=16
coarse_relax4|D|mesh=meshes/film_coarse.lcem speed=0.2 relax_every=4
coarse_float|F|mesh=meshes/film_coarse.lcem speed=0.2
medium_v0.2|D|mesh=meshes/film_medium.lcem speed=0.2
medium_v0.1|D|mesh=meshes/film_medium.lcem speed=0.1
medium_v0.05|D|mesh=meshes/film_medium.lcem speed=0.05
medium_float|F|mesh=meshes/film_medium.lcem speed=0.1
paper_float_v0.1|F|mesh=meshes/film_paper.lcem speed=0.1
paper_v0.4|D|mesh=meshes/film_paper.lcem speed=0.4
paper_v0.2|D|mesh=meshes/film_paper.lcem speed=0.2
paper_v0.1|D|mesh=meshes/film_paper.lcem speed=0.1
paper_cfl0.9|D|mesh=meshes/film_paper.lcem speed=0.05 cfl_fraction=0.9
thin2_v0.2|D|mesh=meshes/film_thin2.lcem speed=0.2
thin2_v0.1|D|mesh=meshes/film_thin2.lcem speed=0.1
coarse_qs|D|mesh=meshes/film_coarse.lcem solver=fire
medium_qs|D|mesh=meshes/film_medium.lcem solver=fire
paper_qs|D|mesh=meshes/film_paper.lcem solver=fire
paper_qs_tol1e-3|D|mesh=meshes/film_paper.lcem solver=fire qs_tol=1e-3
paper_qs_de0.005|D|mesh=meshes/film_paper.lcem solver=fire qs_strain_step=0.005
paper_qs_de0.01|D|mesh=meshes/film_paper.lcem solver=fire qs_strain_step=0.01
paper_qs_tol3e-4|D|mesh=meshes/film_paper.lcem solver=fire qs_tol=3e-4
paper_qs_de0.01_tol1e-5|D|mesh=meshes/film_paper.lcem solver=fire qs_strain_step=0.01 qs_tol=1e-5
coarse_qs_float|F|mesh=meshes/film_coarse.lcem solver=fire
paper_qs_float|F|mesh=meshes/film_paper.lcem solver=fire
coarse_lbfgs_de0.01|D|mesh=meshes/film_coarse.lcem solver=lbfgs qs_strain_step=0.01 lbfgs_tangent=0
medium_lbfgs_de0.01|D|mesh=meshes/film_medium.lcem solver=lbfgs qs_strain_step=0.01 lbfgs_tangent=0
paper_lbfgs_de0.01|D|mesh=meshes/film_paper.lcem solver=lbfgs qs_strain_step=0.01 lbfgs_tangent=0
paper_lbfgs_de0.005|D|mesh=meshes/film_paper.lcem solver=lbfgs qs_strain_step=0.005 lbfgs_tangent=0
paper_lbfgs_de0.01_t2|O|mesh=meshes/film_paper.lcem solver=lbfgs qs_strain_step=0.01 threads=2 lbfgs_tangent=0
big_lbfgs_de0.01|B|mesh=meshes/film_big.lcem solver=lbfgs qs_strain_step=0.01 lbfgs_tangent=0
coarse_anpf_lbfgs_de0.01|D|mesh=meshes/film_coarse.lcem solver=lbfgs qs_strain_step=0.01 element=anpf lbfgs_tangent=0
medium_anpf_lbfgs_de0.01|D|mesh=meshes/film_medium.lcem solver=lbfgs qs_strain_step=0.01 element=anpf lbfgs_tangent=0
paper_anpf_lbfgs_de0.01|D|mesh=meshes/film_paper.lcem solver=lbfgs qs_strain_step=0.01 element=anpf lbfgs_tangent=0
coarse_tangent_de0.01|D|mesh=meshes/film_coarse.lcem solver=lbfgs qs_strain_step=0.01
medium_tangent_de0.01|D|mesh=meshes/film_medium.lcem solver=lbfgs qs_strain_step=0.01
paper_tangent_de0.01|D|mesh=meshes/film_paper.lcem solver=lbfgs qs_strain_step=0.01
paper_tangent_de0.01_t2|O|mesh=meshes/film_paper.lcem solver=lbfgs qs_strain_step=0.01 threads=2
big_tangent_de0.01|B|mesh=meshes/film_big.lcem solver=lbfgs qs_strain_step=0.01
EOF
)
if [ -n "$ONLY" ]; then
    VARIANTS=$(while IFS='|' read -r name bin over; do
        case " $ONLY " in *" $name "*) echo "$name|$bin|$over" ;; esac
    done <<< "$VARIANTS")
fi

run_one() {
    local name=$1 bin=$2 over=$3 exe=$LCE
    [ "$bin" = F ] && exe=$LCE_FLOAT
    [ "$bin" = O ] && exe=$LCE_OMP
    [ "$bin" = B ] && exe=$LCE_BIG
    if [ -f "$OUT/$name/summary.txt" ]; then return 0; fi
    # shellcheck disable=SC2086
    nice "$exe" run "$SCENE" $COMMON $over --out "$OUT/$name" --force --quiet \
        > "$OUT/$name.log" 2>&1 || true
}

n=0
while IFS='|' read -r name bin over; do
    [ -n "$name" ] || continue
    run_one "$name" "$bin" "$over" &
    n=$((n + 1))
    if [ $((n % JOBS)) -eq 0 ]; then wait; fi
done <<< "$VARIANTS"
wait

# threshold strain: first strain with sin2phi > 0.05 (linear interpolation)
threshold() {
    awk -F, 'NR > 1 { if ($5 > 0.05) { if (p != "") print pe + (0.05 - p) * ($3 - pe) / ($5 - p); else print $3; f = 1; exit } pe = $3; p = $5 }
             END { if (!f) print "nan" }' "$1"
}
# relative L2 of stress against the reference on the reference's strains
l2err() {
    awk -F, 'FNR == 1 { file++; next }
             file == 1 { re[++nr] = $3; rs[nr] = $4; next }
             { e[++n] = $3; s[n] = $4 }
             END { num = 0; den = 0; j = 1;
                   for (i = 1; i <= nr; i++) {
                       x = re[i]; if (x > e[n]) break;
                       while (j < n && e[j + 1] < x) j++;
                       if (j >= n) break;
                       y = s[j] + (s[j + 1] - s[j]) * (x - e[j]) / (e[j + 1] - e[j]);
                       num += (y - rs[i]) ^ 2; den += rs[i] ^ 2 }
                   if (den > 0) print sqrt(num / den); else print "nan" }' "$1" "$2"
}
stripe() {
    local f=$1/analysis.csv
    [ -f "$f" ] || { echo nan; return; }
    awk -F, -v at="$STRIPE_AT" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "stripe_width_centre_m") c = i; if ($i == "strain") e = i } next }
         c && e && $e + 0 >= at { print ($c + 0 > 0 ? $c : "nan"); f = 1; exit } END { if (!f) print "nan" }' "$f"
}
# relative difference (a - b) / b, or nan
relerr() {
    awk -v a="$1" -v b="$2" 'BEGIN { if (a == "nan" || b == "nan" || b == 0) print "nan"; else printf "%.3f", (a - b) / b }'
}
field() { awk -v k="$2:" '$1 == k { print $2 }' "$1/summary.txt" 2>/dev/null; }

REF=$OUT/ref
ref_th=$(threshold "$REF/series.csv")
ref_sw=$(stripe "$REF")
MD=$OUT/speed_error.md
{
    echo "| setting | status | final strain | wall s | element-steps/s | stress L2 err | threshold | threshold err | stripe width (m) | stripe err |"
    echo "|---|---|---|---|---|---|---|---|---|---|"
    while IFS='|' read -r name bin over; do
        [ -n "$name" ] || continue
        d=$OUT/$name
        [ -f "$d/summary.txt" ] || { echo "| $name | missing | | | | | | | | |"; continue; }
        th=$(threshold "$d/series.csv"); sw=$(stripe "$d")
        l2=$(l2err "$REF/series.csv" "$d/series.csv")
        the=$(relerr "$th" "$ref_th")
        swe=$(relerr "$sw" "$ref_sw")
        printf '| %s (%s) | %s | %s | %s | %s | %.4f | %s | %s | %s | %s |\n' \
            "$name" "$over" "$(field "$d" status)" "$(field "$d" final_strain)" \
            "$(field "$d" wall_time_s)" "$(field "$d" element_steps_per_s)" \
            "$l2" "$th" "$the" "$sw" "$swe"
    done <<< "$VARIANTS"
} > "$MD"
# The mesh check: the runs on film_paper and coarser against big_qs_de0.01
# (film_big, 6.6x the tets, quasi-static: the finest run this machine
# affords)
BIG=$OUT/big_qs_de0.01
if [ -f "$BIG/summary.txt" ]; then
    big_th=$(threshold "$BIG/series.csv")
    big_sw=$(stripe "$BIG")
    {
        echo
        echo "Against big_qs_de0.01 (film_big, quasi-static): threshold $big_th, stripe width $big_sw m"
        echo
        echo "| setting | stress L2 err | threshold err | stripe err |"
        echo "|---|---|---|---|"
        for name in ref paper_v0.1 paper_qs paper_qs_de0.01 paper_qs_de0.005 paper_qs_de0.01_tol1e-5 medium_qs medium_v0.05 coarse_qs coarse_v0.05; do
            d=$OUT/$name
            [ -f "$d/summary.txt" ] || continue
            th=$(threshold "$d/series.csv"); sw=$(stripe "$d")
            printf '| %s | %.4f | %s | %s |\n' "$name" \
                "$(l2err "$BIG/series.csv" "$d/series.csv")" \
                "$(relerr "$th" "$big_th")" "$(relerr "$sw" "$big_sw")"
        done
    } >> "$MD"
fi
cat "$MD"

plot_svg "$MD" "$OUT/speed_error.svg"
echo "wrote $MD and $OUT/speed_error.svg"
