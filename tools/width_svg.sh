#!/bin/sh
# width_svg.sh [CONV.csv [POINTS.csv [OUT.svg]]] -- issue 20 item 9's plot:
# the least-energy stripe width (reference frame) against frank_K, log-log,
# from the tables tools/stripes_table.sh writes (default
# ${OUT:-out/stripes}/conv.csv and conv_points.csv, to ${OUT}/width.svg):
# one line per mesh and element (colour: the mesh, light to dark from
# coarse to fine; solid plain, dashed anpf), the converged widths marked
# (black diamonds, the bar their interval over the two finest meshes of
# both families; squares in the family's colour: one family's two finest
# agree), the least-squares law through the both-family points of 2 or
# more stripes, or when there are fewer than 2 through the structured
# family's alone (black, dotted; a count of 1 is one sense across the
# film, its width the film's) and the Warner-Terentjev slope K^(1/4)
# through the same points (grey).  Runs nothing;
# POSIX sh and awk only.
set -eu
OUT=${OUT:-out/stripes}
in=${1:-$OUT/conv.csv}
pts=${2:-$OUT/conv_points.csv}
svg=${3:-$OUT/width.svg}
[ -s "$in" ] || { echo "width_svg: $in: no table (run tools/stripes_table.sh)" >&2; exit 3; }
[ -s "$pts" ] || { echo "width_svg: $pts: no table (run tools/stripes_table.sh)" >&2; exit 3; }
awk -F, '
    FNR == 1 { next }
    FILENAME == ARGV[1] {
        if ($7 == "none" || $8 == "") next
        key = $2 SUBSEP $6
        if (!(key in seen)) { seen[key] = 1; keys[++nk] = key; hh[key] = $3 }
        m = ++np[key]; K[key, m] = $5; Wd[key, m] = $8
        next
    }
    $4 == "yes" { nc++; cK[nc] = $1; cw[nc] = $5; clo[nc] = $6; chi[nc] = $7; cel[nc] = $2; cn[nc] = $8 }
    $4 == "extruded" || $4 == "structured" {
        nf1++; fK[nf1] = $1; fw[nf1] = $5; flo[nf1] = $6; fhi[nf1] = $7; fel[nf1] = $2; fn[nf1] = $8; ffam[nf1] = $4 }
    function X(k) { return L + (log(k) - log(k0)) / (log(k1) - log(k0)) * PW }
    function Y(w) { return T + PH - (log(w) - log(w0)) / (log(w1) - log(w0)) * PH }
    END {
        W = 700; H = 460; L = 70; T = 40; PW = 420; PH = 360
        k0 = 5e-6; k1 = 2e-3; w0 = 50e-6; w1 = 500e-6
        # colours: extruded blues, structured greens, light (coarse) to dark (fine)
        col["film_thin2c"] = "#90caf9"; col["film_thin2"] = "#1e88e5"; col["film_thin2f"] = "#0d47a1"
        col["film_s2"] = "#a5d6a7"; col["film_s3"] = "#43a047"; col["film_s4"] = "#1b5e20"
        printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\" font-size=\"12\">\n", W, H
        printf "<rect width=\"%d\" height=\"%d\" fill=\"white\"/>\n", W, H
        printf "<text x=\"%d\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">Least-energy stripe width against frank_K (15%% strain)</text>\n", L + PW / 2
        split("1e-5 1e-4 1e-3", kx, " ")
        for (i = 1; i <= 3; i++) {
            printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#ddd\"/>\n", X(kx[i]), T, X(kx[i]), T + PH
            printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%s</text>\n", X(kx[i]), T + PH + 16, kx[i]
        }
        split("50 70 100 150 200 300 500", wy, " ")
        for (i = 1; i <= 7; i++) {
            printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#eee\"/>\n", L, Y(wy[i] * 1e-6), L + PW, Y(wy[i] * 1e-6)
            printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n", L - 6, Y(wy[i] * 1e-6) + 4, wy[i]
        }
        printf "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"black\"/>\n", L, T, PW, PH
        printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">frank_K (N)</text>\n", L + PW / 2, T + PH + 36
        printf "<text x=\"18\" y=\"%d\" text-anchor=\"middle\" transform=\"rotate(-90 18 %d)\">stripe width, reference frame (um)</text>\n", T + PH / 2, T + PH / 2
        for (q = 1; q <= nk; q++) {
            key = keys[q]; split(key, kk, SUBSEP); m = np[key]
            for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (K[key, j] < K[key, i]) {
                t = K[key, i]; K[key, i] = K[key, j]; K[key, j] = t; t = Wd[key, i]; Wd[key, i] = Wd[key, j]; Wd[key, j] = t }
            c = (kk[1] in col) ? col[kk[1]] : "#888"; s = ""
            for (i = 1; i <= m; i++) s = s (i == 1 ? "M" : " L") sprintf("%.1f %.1f", X(K[key, i]), Y(Wd[key, i]))
            printf "<path d=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s/>\n", s, c, (kk[2] == "plain" ? "" : " stroke-dasharray=\"5 3\"")
            for (i = 1; i <= m; i++)
                printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\" stroke=\"%s\"/>\n", X(K[key, i]), Y(Wd[key, i]), (kk[2] == "plain" ? c : "white"), c
        }
        # the law through the converged points (all elements together) and the K^(1/4) slope
        # the fit: the points converged in both families (2 or more stripes);
        # when fewer than 2, those of one family alone (the structured)
        nf = 0; sx = sy = sxx = sxy = 0; what = "both families"
        for (i = 1; i <= nc; i++) if (cn[i] >= 2) {
            nf++; qx[nf] = log(cK[i]); qy[nf] = log(cw[i]) }
        if (nf < 2) {
            nf = 0; what = "structured alone, plain"
            for (i = 1; i <= nf1; i++) if (fn[i] >= 2 && ffam[i] == "structured" && fel[i] == "plain") {
                nf++; qx[nf] = log(fK[i]); qy[nf] = log(fw[i]) } }
        for (i = 1; i <= nf; i++) { sx += qx[i]; sy += qy[i]; sxx += qx[i] * qx[i]; sxy += qx[i] * qy[i] }
        if (nf >= 2 && nf * sxx - sx * sx > 1e-12) {
            p = (nf * sxy - sx * sy) / (nf * sxx - sx * sx); a = (sy - p * sx) / nf
            printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\" stroke-dasharray=\"2 3\"/>\n", X(k0), Y(exp(a + p * log(k0))), X(k1), Y(exp(a + p * log(k1)))
            printf "<text x=\"%d\" y=\"%d\">dotted: fit w ~ K^%.2f</text>\n", L + PW + 14, T + 250, p
            printf "<text x=\"%d\" y=\"%d\">(%s)</text>\n", L + PW + 14, T + 264, what
        }
        if (nf >= 1) {
            gx = gy = 0; for (i = 1; i <= nf; i++) { gx += qx[i] / nf; gy += qy[i] / nf }
            printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\" stroke-width=\"3\" stroke-opacity=\"0.5\"/>\n", X(k0), Y(exp(gy + 0.25 * (log(k0) - gx))), X(k1), Y(exp(gy + 0.25 * (log(k1) - gx)))
            printf "<text x=\"%d\" y=\"%d\" fill=\"#777\">grey: K^(1/4) (Warner-Terentjev)</text>\n", L + PW + 14, T + 284
        }
        for (i = 1; i <= nf1; i++) {
            x = X(fK[i]) + (fel[i] == "plain" ? -10 : 10); c = (ffam[i] == "structured" ? "#1b5e20" : "#0d47a1")
            printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n", x, Y(flo[i]), x, Y(fhi[i]), c
            printf "<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"%s\" stroke=\"%s\"/>\n", x - 3.5, Y(fw[i]) - 3.5, (fel[i] == "plain" ? c : "white"), c
        }
        for (i = 1; i <= nc; i++) {
            x = X(cK[i]) + (cel[i] == "plain" ? -4 : 4)
            printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\"/>\n", x, Y(clo[i]), x, Y(chi[i])
            printf "<path d=\"M%.1f %.1f l5 5 l-5 5 l-5 -5 z\" fill=\"%s\" stroke=\"black\"/>\n", x, Y(cw[i]) - 5, (cel[i] == "plain" ? "black" : "white")
        }
        lx = L + PW + 14; ly = T + 10; i = 0
        split("film_thin2c film_thin2 film_thin2f film_s2 film_s3 film_s4", ms, " ")
        split("extruded 27 um|extruded 13.5 um|extruded 6.75 um|film_s r=2 (25 um)|film_s r=3 (16.7 um)|film_s r=4 (12.5 um)", lab, "|")
        for (j = 1; j <= 6; j++) {
            printf "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"%s\" stroke-width=\"2\"/>\n", lx, ly + 18 * j, lx + 22, ly + 18 * j, col[ms[j]]
            printf "<text x=\"%d\" y=\"%d\">%s</text>\n", lx + 28, ly + 18 * j + 4, lab[j]
        }
        printf "<text x=\"%d\" y=\"%d\">solid: plain; dashed: anpf</text>\n", lx, ly + 140
        printf "<path d=\"M%d %d l5 5 l-5 5 l-5 -5 z\" fill=\"black\"/><text x=\"%d\" y=\"%d\">converged (plain;</text>\n", lx + 5, ly + 160, lx + 16, ly + 170
        printf "<text x=\"%d\" y=\"%d\">open: anpf), bar: interval</text>\n", lx + 16, ly + 186
        printf "<rect x=\"%d\" y=\"%d\" width=\"7\" height=\"7\" fill=\"#1b5e20\"/><text x=\"%d\" y=\"%d\">one family alone</text>\n", lx + 1, ly + 196, lx + 16, ly + 204
        printf "<text x=\"%d\" y=\"%d\">converged (its 2 finest)</text>\n", lx + 16, ly + 220
        print "</svg>"
    }' "$in" "$pts" > "$svg.tmp"
mv "$svg.tmp" "$svg"
echo "width_svg: wrote $svg"
