#!/bin/sh
# angle_svg.sh [ANGLES.csv [OUT.svg]] -- the critical-angle plot of issue 20
# item 8 from the table tools/stripes_table.sh writes (default
# ${OUT:-out/stripes}/angles.csv, to ${OUT}/angle.svg): against the initial
# director angle (degrees), the stripe count (left axis; the median of the
# five reference-frame lines) and |sense balance| (right axis, 0 .. 1; 1 is
# one sense of rotation over the whole film, ~0 stripes of both senses),
# each at 15% strain (filled markers, solid lines) and at the run's last row
# (open markers, dashed).  TITLE names the runs in the title (default
# film_thin2's).  POSIX sh and awk only.
set -eu
OUT=${OUT:-out/stripes}
in=${1:-$OUT/angles.csv}
svg=${2:-$OUT/angle.svg}
[ -s "$in" ] || { echo "angle_svg: $in: no table (run tools/stripes_table.sh)" >&2; exit 3; }
awk -F, -v title="${TITLE:-film_thin2, frank_K 1e-4 N}" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    {
        n++
        a[n] = $(c["angle_deg"]); k15[n] = $(c["count_med_15"]); ke[n] = $(c["count_med_end"])
        b15[n] = $(c["sense_balance_15"]); be[n] = $(c["sense_balance_end"]); ee = $(c["strain_end"])
        if (b15[n] < 0) b15[n] = -b15[n]
        if (be[n] < 0) be[n] = -be[n]
        if (k15[n] > kmax) kmax = k15[n]
        if (ke[n] > kmax) kmax = ke[n]
        if (n == 1 || a[n] < amin) amin = a[n]
        if (n == 1 || a[n] > amax) amax = a[n]
    }
    function X(v) { return L + (v - x0) / (x1 - x0) * PW }
    function YL(v) { return T + PH - v / kmax * PH }
    function YR(v) { return T + PH - v * PH }
    function path(xs, ys, m, dash, col,   i, s) {
        s = ""
        for (i = 1; i <= m; i++) s = s (i == 1 ? "M" : " L") sprintf("%.1f %.1f", X(xs[i]), ys[i])
        printf "<path d=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s/>\n", s, col, dash ? " stroke-dasharray=\"5 3\"" : ""
    }
    END {
        if (n == 0) { print "angle_svg: empty table" > "/dev/stderr"; exit 3 }
        W = 640; H = 420; L = 70; T = 40; PW = 480; PH = 310
        x0 = int(amin); x1 = int(amax + 0.999); if (x1 <= x0) x1 = x0 + 1
        kmax = int(kmax) + 1
        printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\" font-size=\"12\">\n", W, H
        printf "<rect width=\"%d\" height=\"%d\" fill=\"white\"/>\n", W, H
        printf "<text x=\"%d\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">Stripes against the initial director angle (%s)</text>\n", W / 2, title
        for (v = x0; v <= x1 + 1e-9; v += (x1 - x0 > 5 ? 2 : 1)) {
            printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#ddd\"/>\n", X(v), T, X(v), T + PH
            printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%g</text>\n", X(v), T + PH + 16, v
        }
        for (v = 0; v <= kmax; v++) {
            printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#eee\"/>\n", L, YL(v), L + PW, YL(v)
            printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\" fill=\"#1f4e9c\">%d</text>\n", L - 6, YL(v) + 4, v
        }
        for (v = 0; v <= 1.0001; v += 0.25)
            printf "<text x=\"%d\" y=\"%.1f\" fill=\"#b5400c\">%.2f</text>\n", L + PW + 6, YR(v) + 4, v
        printf "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"black\"/>\n", L, T, PW, PH
        printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">initial director angle to the pull (degrees)</text>\n", L + PW / 2, T + PH + 36
        printf "<text x=\"18\" y=\"%d\" text-anchor=\"middle\" fill=\"#1f4e9c\" transform=\"rotate(-90 18 %d)\">stripes (median of 5 lines)</text>\n", T + PH / 2, T + PH / 2
        printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" fill=\"#b5400c\" transform=\"rotate(90 %d %d)\">|sense balance|</text>\n", W - 14, T + PH / 2, W - 14, T + PH / 2
        for (i = 1; i <= n; i++) { y1[i] = YL(k15[i]); y2[i] = YL(ke[i]); y3[i] = YR(b15[i]); y4[i] = YR(be[i]) }
        path(a, y1, n, 0, "#1f4e9c"); path(a, y2, n, 1, "#1f4e9c")
        path(a, y3, n, 0, "#b5400c"); path(a, y4, n, 1, "#b5400c")
        for (i = 1; i <= n; i++) {
            printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"#1f4e9c\"/>\n", X(a[i]), y1[i]
            printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"white\" stroke=\"#1f4e9c\"/>\n", X(a[i]), y2[i]
            printf "<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"#b5400c\"/>\n", X(a[i]) - 3.5, y3[i] - 3.5
            printf "<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"white\" stroke=\"#b5400c\"/>\n", X(a[i]) - 3.5, y4[i] - 3.5
        }
        lx = L + 16; ly = T + 110
        printf "<circle cx=\"%d\" cy=\"%d\" r=\"4\" fill=\"#1f4e9c\"/><text x=\"%d\" y=\"%d\">stripes at 15%%</text>\n", lx, ly, lx + 10, ly + 4
        printf "<circle cx=\"%d\" cy=\"%d\" r=\"4\" fill=\"white\" stroke=\"#1f4e9c\"/><text x=\"%d\" y=\"%d\">stripes at %g%%</text>\n", lx, ly + 18, lx + 10, ly + 22, 100 * ee
        printf "<rect x=\"%d\" y=\"%d\" width=\"7\" height=\"7\" fill=\"#b5400c\"/><text x=\"%d\" y=\"%d\">|sense balance| at 15%%</text>\n", lx - 3, ly + 33, lx + 10, ly + 40
        printf "<rect x=\"%d\" y=\"%d\" width=\"7\" height=\"7\" fill=\"white\" stroke=\"#b5400c\"/><text x=\"%d\" y=\"%d\">|sense balance| at %g%%</text>\n", lx - 3, ly + 51, lx + 10, ly + 58, 100 * ee
        print "</svg>"
    }' "$in" > "$svg.tmp"
mv "$svg.tmp" "$svg"
echo "angle_svg: wrote $svg"
