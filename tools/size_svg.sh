#!/bin/sh
# size_svg.sh [SIZES.csv [OUT.svg]] -- issue 20 item 5's plot of the film's
# size: the stripes the calibrated jittered pulls select at 15% strain
# (sizesel_* jobs) from the table tools/stripes_table.sh writes (default
# ${OUT:-out/stripes}/sizes.csv, to ${OUT}/size.svg).  Left: the selected
# width (reference frame) against the length between the clamps Lx at
# 0.5 mm wide, log-log, one marker a seed (colour: frank_K; circle film_s
# r = 2, square r = 3, diamond r = 4; a count of 1, one sense across the width, is drawn
# open at the film's width and left out of the fit), the least-squares law
# w ~ Lx^q through each K's points of 2 or more stripes (solid) and the
# Warner-Terentjev estimate sqrt(xi Lx), xi = sqrt(K/mu), mu = 5.7e5 Pa
# (the scenes' shear modulus, src/model.c; dashed).  Right: the selected
# count against the width Ly at Lx = 1.5 mm, with the counts of a fixed
# stripe width Ly / w (grey).  Runs nothing; POSIX sh and awk only.
set -eu
OUT=${OUT:-out/stripes}
in=${1:-$OUT/sizes.csv}
svg=${2:-$OUT/size.svg}
[ -s "$in" ] || { echo "size_svg: $in: no table (run tools/stripes_table.sh)" >&2; exit 3; }
awk -F, -v mu="${MU:-5.7e5}" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    {
        n++; K[n] = $(c["K"]); r[n] = $(c["r"]); lx[n] = $(c["Lx_mm"]) * 1e-3; ly[n] = $(c["Ly_mm"]) * 1e-3
        s[n] = $(c["seed"]); cnt[n] = $(c["count_med_15"]); w[n] = $(c["width_ref_m"])
        if (!(K[n] in kseen)) { kseen[K[n]] = 1; ks[++nk] = K[n] }
    }
    function XA(v) { return LA + (log(v) - log(x0)) / (log(x1) - log(x0)) * PW }
    function YA(v) { return T + PH - (log(v) - log(y0)) / (log(y1) - log(y0)) * PH }
    function XB(v) { return LB + v / yl1 * PW }
    function YB(v) { return T + PH - v / c1 * PH }
    function mark(x, y, sq, col, open) {
        if (sq == 2) printf "<path d=\"M%.1f %.1f l4.5 4.5 l-4.5 4.5 l-4.5 -4.5 z\" fill=\"%s\" stroke=\"%s\"/>\n", x, y - 4.5, open ? "white" : col, col
        else if (sq) printf "<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"%s\" stroke=\"%s\"/>\n", x - 3.5, y - 3.5, open ? "white" : col, col
        else printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"%s\" stroke=\"%s\"/>\n", x, y, open ? "white" : col, col
    }
    END {
        if (n == 0) { print "size_svg: empty table" > "/dev/stderr"; exit 3 }
        W = 980; H = 470; T = 50; PW = 340; PH = 340; LA = 70; LB = 560
        x0 = 0.6e-3; x1 = 4e-3; y0 = 50e-6; y1 = 600e-6; yl1 = 1.6e-3; c1 = 16
        col["1e-4"] = "#2e7d32"; col["1e-5"] = "#1565c0"; col["1e-3"] = "#c62828"
        printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\" font-size=\"12\">\n", W, H
        printf "<rect width=\"%d\" height=\"%d\" fill=\"white\"/>\n", W, H
        printf "<text x=\"%d\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">The selected stripes against the film size (15%% strain, one marker a seed)</text>\n", W / 2
        # left panel: axes
        split("0.75 1 1.5 2 3", tx, " ")
        for (i = 1; i <= 5; i++) {
            printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#ddd\"/>\n", XA(tx[i] * 1e-3), T, XA(tx[i] * 1e-3), T + PH
            printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%s</text>\n", XA(tx[i] * 1e-3), T + PH + 16, tx[i]
        }
        split("50 70 100 150 200 300 500", ty, " ")
        for (i = 1; i <= 7; i++) {
            printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#eee\"/>\n", LA, YA(ty[i] * 1e-6), LA + PW, YA(ty[i] * 1e-6)
            printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n", LA - 6, YA(ty[i] * 1e-6) + 4, ty[i]
        }
        printf "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"black\"/>\n", LA, T, PW, PH
        printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">length between the clamps Lx (mm), width 0.5 mm</text>\n", LA + PW / 2, T + PH + 36
        printf "<text x=\"18\" y=\"%d\" text-anchor=\"middle\" transform=\"rotate(-90 18 %d)\">selected stripe width, reference frame (um)</text>\n", T + PH / 2, T + PH / 2
        # right panel: axes
        for (i = 0; i <= 6; i++) {
            v = i * 0.25e-3
            printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#ddd\"/>\n", XB(v), T, XB(v), T + PH
            printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%.2f</text>\n", XB(v), T + PH + 16, v * 1e3
        }
        for (i = 0; i <= c1; i += 2) {
            printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#eee\"/>\n", LB, YB(i), LB + PW, YB(i)
            printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%d</text>\n", LB - 6, YB(i) + 4, i
        }
        printf "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"black\"/>\n", LB, T, PW, PH
        printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">film width Ly (mm), Lx = 1.5 mm</text>\n", LB + PW / 2, T + PH + 36
        printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" transform=\"rotate(-90 %d %d)\">selected stripe count</text>\n", LB - 34, T + PH / 2, LB - 34, T + PH / 2
        # right: the counts of fixed widths 100, 150, 200 um
        split("100 150 200", fw, " ")
        for (i = 1; i <= 3; i++) {
            e = fw[i] * 1e-6 * c1; if (e > yl1) e = yl1
            printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#aaa\" stroke-dasharray=\"4 3\"/>\n", XB(0), YB(0), XB(e), YB(e / (fw[i] * 1e-6))
            printf "<text x=\"%.1f\" y=\"%.1f\" fill=\"#888\" font-size=\"10\">Ly/%s um</text>\n", XB(e) - 52, YB(e / (fw[i] * 1e-6)) + 12, fw[i]
        }
        # the points (a small offset by seed and mesh so that equal ones show)
        for (i = 1; i <= n; i++) {
            cc = (K[i] in col) ? col[K[i]] : "#888"; dx = (s[i] - 5.5) * 1.2 + 3 * (r[i] - 2)
            if (ly[i] > 0.49e-3 && ly[i] < 0.51e-3) {
                yv = (cnt[i] >= 2 ? w[i] : ly[i]); if (yv < y0) yv = y0; if (yv > y1) yv = y1
                mark(XA(lx[i]) + dx, YA(yv), (r[i] >= 4 ? 2 : r[i] == 3), cc, cnt[i] < 2)
                if (cnt[i] >= 2) { q = K[i]; nf[q]++; sx[q] += log(lx[i]); sy[q] += log(w[i]); sxx[q] += log(lx[i]) ^ 2; sxy[q] += log(lx[i]) * log(w[i]) }
            }
            if (lx[i] > 1.49e-3 && lx[i] < 1.51e-3)
                mark(XB(ly[i]) + dx, YB(cnt[i]), (r[i] >= 4 ? 2 : r[i] == 3), cc, 0)
        }
        # left: the fits and Warner-Terentjev
        yl = T + 14
        for (j = 1; j <= nk; j++) {
            q = ks[j]; cc = (q in col) ? col[q] : "#888"; xi = sqrt(q / mu)
            printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-dasharray=\"6 4\"/>\n", XA(x0), YA(sqrt(xi * x0)), XA(x1), YA(sqrt(xi * x1)), cc
            txt = sprintf("K = %s N: dashed sqrt(xi Lx)", q)
            if (nf[q] >= 2 && nf[q] * sxx[q] - sx[q] ^ 2 > 1e-12) {
                p = (nf[q] * sxy[q] - sx[q] * sy[q]) / (nf[q] * sxx[q] - sx[q] ^ 2); a = (sy[q] - p * sx[q]) / nf[q]
                printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"1.5\"/>\n", XA(x0), YA(exp(a + p * log(x0))), XA(x1), YA(exp(a + p * log(x1))), cc
                txt = txt sprintf("; solid fit Lx^%.2f", p)
            }
            printf "<text x=\"%d\" y=\"%d\" fill=\"%s\">%s</text>\n", LA + 6, yl, cc, txt; yl += 15
        }
        printf "<text x=\"%d\" y=\"%d\" fill=\"#555\">circle r = 2, square r = 3, diamond r = 4; open: one sense</text>\n", LA + 6, T + PH - 8
        print "</svg>"
    }' "$in" > "$svg.tmp"
mv "$svg.tmp" "$svg"
echo "size_svg: wrote $svg"
