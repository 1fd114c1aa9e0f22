#!/bin/sh
# kscan_svg.sh [KSCAN.csv [CONV.csv [OUT.svg]]] -- issue 20 items 4, 5 and 9: the width
# the calibrated jittered pulls select at 15% strain against frank_K, log-log,
# from the table tools/stripes_table.sh writes (default
# ${OUT:-out/stripes}/kscan.csv and kscan_conv.csv, to ${OUT}/kscan.svg; kscan_*, sizesel_* and
# seq_film_s6_*_cal jobs).  One marker per (frank_K, mesh, film width): the
# mean reference width of the seeds' runs of 2 or more stripes, the bar +- its
# standard error (colour: film_s r, light to dark from coarse to fine; circles
# and solid lines 0.5 mm wide, squares and dashed lines 1.5 mm; open when the
# final walls span fewer than 2 elements, lce run's threshold); a black ring
# on the finest mesh where the two finest meshes on which at least half the
# seeds selected 2 or more stripes agree within 10% (converged: CONV.csv,
# tools/stripes_table.sh decides); the least-squares law through the
# converged points' runs (black, dotted) and the Warner-Terentjev slope
# K^(1/4) through the same points (grey).  Runs nothing; POSIX sh and awk.
set -eu
OUT=${OUT:-out/stripes}
in=${1:-$OUT/kscan.csv}
cv=${2:-$OUT/kscan_conv.csv}
svg=${3:-$OUT/kscan.svg}
for f in "$in" "$cv"; do
    [ -s "$f" ] || { echo "kscan_svg: $f: no table (run tools/stripes_table.sh)" >&2; exit 3; }
done
awk -F, '
    FNR == 1 && FILENAME == ARGV[1] { for (i = 1; i <= NF; i++) vc[$i] = i; next }
    FNR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    FILENAME == ARGV[1] {
        if ($(vc["converged"]) == 1) { kl = $(vc["K"]) SUBSEP $(vc["Ly_mm"]); conv[kl] = 1; fin[kl] = $(vc["finest_r"]) }
        next
    }
    {
        K = $(c["K"]); r = $(c["r"]); ly = $(c["Ly_mm"]); w = $(c["width_ref_m"]); h = $(c["inplane_h_m"])
        k = K SUBSEP ly SUBSEP r
        if (!(k in n)) key[++nk] = k
        n[k] += 0
        if ($(c["count_med_15"]) >= 2) { n[k]++; s[k] += w; ss[k] += w * w; line[++nl] = k SUBSEP w }
        if (h > 0 && $(c["wall_width_ref_m"]) > 0) { we[k] += $(c["wall_width_ref_m"]) / h; wn[k]++ }
    }
    function X(v) { return L + (log(v) - log(k0)) / (log(k1) - log(k0)) * PW }
    function Y(v) { return T + PH - (log(v) - log(w0)) / (log(w1) - log(w0)) * PH }
    END {
        W = 760; H = 470; L = 70; T = 40; PW = 440; PH = 370
        k0 = 2e-6; k1 = 2e-3; w0 = 60e-6; w1 = 400e-6
        col[2] = "#a5d6a7"; col[3] = "#43a047"; col[4] = "#1b5e20"; col[5] = "#1565c0"; col[6] = "#00251a"
        printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\" font-size=\"12\">\n", W, H
        printf "<rect width=\"%d\" height=\"%d\" fill=\"white\"/>\n", W, H
        printf "<text x=\"%d\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">Selected stripe width against frank_K (15%%, calibrated, jittered)</text>\n", L + PW / 2
        split("1e-5 1e-4 1e-3", kx, " ")
        for (i = 1; i <= 3; i++) {
            printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#ddd\"/>\n", X(kx[i]), T, X(kx[i]), T + PH
            printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%s</text>\n", X(kx[i]), T + PH + 16, kx[i]
        }
        split("70 100 150 200 300", wy, " ")
        for (i = 1; i <= 5; i++) {
            printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#eee\"/>\n", L, Y(wy[i] * 1e-6), L + PW, Y(wy[i] * 1e-6)
            printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n", L - 6, Y(wy[i] * 1e-6) + 4, wy[i]
        }
        printf "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"black\"/>\n", L, T, PW, PH
        printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">frank_K (N)</text>\n", L + PW / 2, T + PH + 36
        printf "<text x=\"18\" y=\"%d\" text-anchor=\"middle\" transform=\"rotate(-90 18 %d)\">stripe width, reference frame (um)</text>\n", T + PH / 2, T + PH / 2
        # one line per (mesh, width) through its K, in K order
        split("2 3 4 5 6", rs, " "); split("0.5 1.5", ls, " ")
        for (a = 1; a <= 5; a++) for (b = 1; b <= 2; b++) {
            m = 0
            for (i = 1; i <= nk; i++) { split(key[i], f, SUBSEP)
                if (f[3] == rs[a] && f[2] == ls[b] && n[key[i]] > 0) { m++; pk[m] = f[1] + 0; pw[m] = s[key[i]] / n[key[i]] } }
            for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (pk[j] < pk[i]) {
                t = pk[i]; pk[i] = pk[j]; pk[j] = t; t = pw[i]; pw[i] = pw[j]; pw[j] = t }
            d = ""
            for (i = 1; i <= m; i++) d = d (i == 1 ? "M" : " L") sprintf("%.1f %.1f", X(pk[i]), Y(pw[i]))
            if (m > 1) printf "<path d=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s/>\n", d, col[rs[a]], (b == 2 ? " stroke-dasharray=\"5 3\"" : "")
        }
        for (i = 1; i <= nk; i++) {
            k = key[i]; if (n[k] == 0) continue
            split(k, f, SUBSEP); kl = f[1] SUBSEP f[2]
            mw = s[k] / n[k]; v = n[k] > 1 ? (ss[k] - n[k] * mw * mw) / (n[k] - 1) : 0; se = sqrt((v < 0 ? 0 : v) / n[k])
            x = X(f[1]) + (f[2] == 1.5 ? 5 : -5); y = Y(mw); cc = col[f[3]]
            open = !(wn[k] && we[k] / wn[k] >= 2)
            if (se > 0) printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n", x, Y(mw + se), x, Y(mw - se > w0 ? mw - se : w0), cc
            if (f[2] == 1.5) printf "<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"%s\" stroke=\"%s\"/>\n", x - 3.5, y - 3.5, open ? "white" : cc, cc
            else printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"%s\" stroke=\"%s\"/>\n", x, y, open ? "white" : cc, cc
            if (conv[kl] && f[3] == fin[kl]) printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"7\" fill=\"none\" stroke=\"black\"/>\n", x, y
        }
        # the law through the converged points (the finest mesh runs) and the K^(1/4) slope
        nf = 0; sx = sy = sxx = sxy = 0
        for (i = 1; i <= nl; i++) { split(line[i], f, SUBSEP); kl = f[1] SUBSEP f[2]
            if (conv[kl] && f[3] == fin[kl]) { nf++; x = log(f[1]); y = log(f[4]); sx += x; sy += y; sxx += x * x; sxy += x * y } }
        lx = L + PW + 16
        if (nf >= 2 && nf * sxx - sx * sx > 1e-9) {
            p = (nf * sxy - sx * sy) / (nf * sxx - sx * sx); a0 = (sy - p * sx) / nf
            printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\" stroke-dasharray=\"2 3\"/>\n", X(k0), Y(exp(a0 + p * log(k0))), X(k1), Y(exp(a0 + p * log(k1)))
            printf "<text x=\"%d\" y=\"%d\">dotted: fit w ~ K^%.2f</text>\n", lx, T + 262, p
            printf "<text x=\"%d\" y=\"%d\">(converged points, %d runs)</text>\n", lx, T + 276, nf
            gx = sx / nf; gy = sy / nf
            printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\" stroke-width=\"3\" stroke-opacity=\"0.5\"/>\n", X(k0), Y(exp(gy + 0.25 * (log(k0) - gx))), X(k1), Y(exp(gy + 0.25 * (log(k1) - gx)))
            printf "<text x=\"%d\" y=\"%d\" fill=\"#777\">grey: K^(1/4) (Warner-Terentjev)</text>\n", lx, T + 296
        }
        split("film_s r=2 (28 um)|film_s r=3 (19 um)|film_s r=4 (14 um)|film_s r=5 (11 um)|film_s r=6 (9.4 um)", lab, "|")
        for (j = 1; j <= 5; j++) {
            printf "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"%s\" stroke-width=\"2\"/>\n", lx, T + 16 * j, lx + 22, T + 16 * j, col[rs[j]]
            printf "<text x=\"%d\" y=\"%d\">%s</text>\n", lx + 28, T + 16 * j + 4, lab[j]
        }
        printf "<circle cx=\"%d\" cy=\"%d\" r=\"3.5\" fill=\"#43a047\"/><text x=\"%d\" y=\"%d\">0.5 mm wide (solid)</text>\n", lx + 11, T + 100, lx + 28, T + 104
        printf "<rect x=\"%d\" y=\"%d\" width=\"7\" height=\"7\" fill=\"#43a047\"/><text x=\"%d\" y=\"%d\">1.5 mm wide (dashed)</text>\n", lx + 7, T + 114, lx + 28, T + 122
        printf "<circle cx=\"%d\" cy=\"%d\" r=\"3.5\" fill=\"white\" stroke=\"#43a047\"/><text x=\"%d\" y=\"%d\">open: walls under 2 elements</text>\n", lx + 11, T + 136, lx + 28, T + 140
        printf "<circle cx=\"%d\" cy=\"%d\" r=\"7\" fill=\"none\" stroke=\"black\"/><text x=\"%d\" y=\"%d\">converged: the finest two</text>\n", lx + 11, T + 158, lx + 28, T + 162
        printf "<text x=\"%d\" y=\"%d\">meshes within 10%%</text>\n", lx + 28, T + 176
        printf "<text x=\"%d\" y=\"%d\">bars: +- standard error</text>\n", lx, T + 200
        printf "<text x=\"%d\" y=\"%d\">of the seeds (1.5 mm</text>\n", lx, T + 214
        printf "<text x=\"%d\" y=\"%d\">markers shifted right)</text>\n", lx, T + 228
        print "</svg>"
    }' "$cv" "$in" > "$svg.tmp"
mv "$svg.tmp" "$svg"
echo "kscan_svg: wrote $svg"
