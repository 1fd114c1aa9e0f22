#!/bin/sh
# stripes_jobs.sh -- writes issue 20's stripe study as a job list on
# standard output (make stripes-jobs keeps tools/stripes_jobs.txt from it):
# one self-contained shell command per line, run from the repository root,
# each writing its own directory under ${OUT:-out/stripes} and skipping
# itself when its result is there.  Any runner will do:
#     make stripes                                  (one job at a time)
#     parallel -j 8 < tools/stripes_jobs.txt        (GNU parallel)
#     sed -n "${SLURM_ARRAY_TASK_ID}p" tools/stripes_jobs.txt | sh
#                                                   (a Slurm array, 1-based)
# Lines starting with '#' are comments.  The binary is ${LCE:-build/lce}.
#
# Jobs:
#  * ladders (`lce stripes`, src/README.md section 14): every mesh family
#    (unstructured 4-layer film_coarse, film_medium, film_paper; extruded
#    2-layer film_thin2) x frank_K 1e-5, 3e-5, 1e-4, 3e-4, 1e-3 N x element
#    plain, anp, at 15% strain, N = 0..8 -> DIR/ladder.txt
#  * ensembles (issue 20 item 1): `lce run` with solver=lbfgs to 15% in
#    0.5% increments, perturb_seed 1..10, on film_coarse, film_medium,
#    film_thin2 and film_paper (element plain) at frank_K 1e-5 and 1e-4 N,
#    the jitter a tenth of the in-plane element size where every seed
#    1..12 takes it and else the largest tried that does (the unstructured
#    meshes' slivers refuse more: tools/BENCH.md "Ensembles and the
#    critical angle") -> DIR/analysis.csv, DIR/series.csv, DIR/summary.txt
#    and each (mesh, K) once without jitter (base_*_s0); film_coarse's
#    ensembles again at 1.5 um (ensamp_*: the jitter's size)
#  * the critical angle (issue 20 item 8): `lce run` on film_thin2 at
#    frank_K 1e-4 N to 20%, no jitter, angle_deg 80 .. 90 -> the same files
#  * converged widths (issue 20 items 4-5): L-BFGS ladders on two mesh
#    sequences of 3 sizes (extruded 2-layer film_thin2c/film_thin2/
#    film_thin2f; structured film_s r = 2, 3, 4, made by the job with gmsh)
#    x frank_K 1e-3, 1e-4, 1e-5 N x element plain, anpf -> conv_*/ladder.txt;
#    the width against the film size on film_s r = 2 (size_*), two 2-stripe
#    rungs rerun to qs_max_iter 100,000 (long_*)
#  * ensembles on the two mesh sequences (issue 20 items 1 and 4): the
#    ensembles' pull, perturb_seed 1..10 at a jitter of h/15, and once
#    unjittered, on film_thin2c/film_thin2/film_thin2f and film_s r = 2,
#    3, 4 at frank_K 1e-4, 1e-5, 1e-3 N -> seq_*, seq0_*; the same
#    unjittered pull with branch switching (qs_branch = mode) -> br_*,
#    and jittered on film_thin2c and film_s2 (seeds 1..10) -> brseq_*;
#    that pull at 1e-4 N on other layer counts through the thickness
#    (film_s4's grid in 2 and 6 layers, film_thin2's in 4) -> br_film_s4z2_*;
#    with frank_K / M_yy and frank_mode = calibrated (the Frank tensor),
#    and calibrated seq_* at 1e-5 N and sel_* at 1e-7 N on the extruded
#    family -> *_Ky1e-4, *_cal*
#  * the paper's frank_K = 1e-7 N (issue 20 item 6) on the extruded family
#    carried to 3.4 um (film_thin2ff, made by the job with gmsh): the
#    count a pull selects (sel_*: lce run, solver=lbfgs, 0.5% steps to
#    15%) and one-rung ladders N = 1 .. 4 and the selected count (rung_*)
#  * the walls' width (issue 20 item 7): calibrated jittered pulls at 1e-4
#    and 1e-5 N on both sequences, film_s6, film_thin2ff and other layer
#    counts -> seq_MESH_KK_cal_sS; with element = anpf -> *_cal_anpf_s1
#  * the selected width against the film's size (issue 20 item 5) on
#    film_s r = 2, 3, 4 at 1e-4 and 1e-5 N -> sizesel_*; the critical angle
#    on the same calibrated jittered setting -> cangle_*
#  * the selected width against frank_K (issue 20 items 4 and 5) at the
#    base size on film_s r = 2, 3, 4, 6 from 3e-6 to 1e-3 N, and at 1.5 mm
#    wide on r = 2, 3, 4 at 3e-5, 3e-4, 1e-3 N and on r = 5 at 1e-5, 3e-5,
#    1e-4, 3e-4 N and on r = 6 at 1e-5, 3e-5, 1e-4 N (with 2 more seeds on r = 4 at
#    1e-4 N) -> kscan_*; at 1e-3 N with the checks from 12% at 1.5 mm wide
#    on r = 3, 4 -> kscanbr_*
# Cost, one job at a time on this 2-core machine (FAST=1, shared): a
# ladder 1 s (film_coarse) to ~6 min (film_thin2) and ~15 min
# (film_paper); an ensemble run 1 s (film_coarse) to ~1-2 min (film_thin2,
# film_paper); an angle run ~1-2 min; about 6 h in all; the L-BFGS
# convergence ladders 2 s (film_s2) to ~12 min (film_thin2f), the film-size
# ones 1-25 s, the long rungs 3 and 13 min: about 1.5 h more (processor time);
# at 1e-7 N on film_thin2ff (907k tets) the pull 13 min, a rung ~5-10 min;
# the sequence ensembles 3-15 s a run (film_thin2c, film_s2), 20-100 s
# (film_thin2, film_s3), 2-4 min (film_s4), ~11 min (film_thin2f at
# 1e-4 N): about 5 h of processor time for their 198 runs; the pulls with
# branch switching 1.5 min (film_thin2c, film_s2 at 1e-3 N) to 19 min
# (film_thin2), film_s4 ~1.5 h, film_thin2f several hours (its first
# check had not ended 30 min into the pull: session 19); their jittered
# ensembles (brseq_*) ~1.5-2.5 min a run, ~2 h for the 60; the film-size
# pulls 1-67 s (film_s2), 8-292 s (film_s3), 0.5-13 min (film_s4), ~3 h for
# the 280; the
# calibrated angle runs ~12 s (film_s2) and ~1 min (film_s3).
#
# stripes_jobs.sh core: the reduced study `make stripes` runs by default
# (tools/stripes_core.txt; issue 20 item 9: a few hours on 2 cores), the
# lines of the full list whose directories match CORE below: the converged
# setting's width against frank_K at 1.5 mm wide on film_s r = 2, 3, 4 and at
# the base size on r = 2, 3, 4 (kscan_*, sizesel_* at 1.5 x 1.5 and
# 1.5 x 0.5 mm), the width against the film's size on r = 2 (sizesel_*,
# size_*), the critical angle on r = 2 (cangle_*), and the cheap ladders and
# ensembles on film_coarse and film_s2 (ladder_*, conv_*, ens_*, base_*).
# Cost: 16,959 s of processor time summed over the 408 of its 466 runs whose
# results were here at 0068a99 (wall_time_s in their summary.txt; FAST=1
# binaries, both cores busy), ~1,800 s more estimated for the rest
# (12 film_s4 pulls at 1.5 x 0.5 mm, seconds-long ladders and ensembles):
# ~5.2 h of processor time, ~2.6 h on two cores (make stripes, STRIPES_JOBS=2);
# session 26 added two film_s4 pulls at 1.5 mm wide (~15-20 min each).
# What it leaves out (film_s5, film_s6, the extruded and unstructured
# families' pulls, the branch-switching pulls, frank_K = 1e-7 N on
# film_thin2ff, ...) is `make stripes-all`: days one job at a time here.
set -eu
CORE='kscan_film_s[234]_Lx1\.5_Ly1\.5_|sizesel_film_s[234]_Lx1\.5_Ly1\.5_|kscan_film_s[234]_K|sizesel_film_s[34]_Lx1\.5_Ly0\.5_|sizesel_film_s2_|size_film_s2_|cangle_film_s2_|ladder_film_coarse_|conv_film_s2_|ens_film_coarse_|base_film_coarse_'
if [ "${1:-}" = core ]; then
    echo "# issue 20 stripe study, the reduced list make stripes runs: generated by tools/stripes_jobs.sh core; run from the repository root"
    sh "$0" | grep -E "^d=[$][{]OUT:-out/stripes[}]/($CORE)"
    exit 0
fi
SCENE=meshes/scenes/film90.scene
COMMON="vol_mode=j strain=0.15 nmax=8"
echo "# issue 20 stripe study: generated by tools/stripes_jobs.sh; run from the repository root"
for mesh in film_coarse film_medium film_paper film_thin2; do
    for K in 1e-5 3e-5 1e-4 3e-4 1e-3; do
        for el in plain anp; do
            d='${OUT:-out/stripes}'/ladder_${mesh}_K${K}_${el}
            echo "d=$d; [ -s \$d/ladder.txt ] || { mkdir -p \$d && \${LCE:-build/lce} stripes $SCENE mesh=meshes/$mesh.lcem $COMMON frank_K=$K element=$el > \$d/ladder.txt.tmp && mv \$d/ladder.txt.tmp \$d/ladder.txt; }"
        done
    done
done
# The ensembles.  Amplitudes (m): a tenth of the in-plane element size h
# that `lce run` prints (film_coarse 39.8, film_thin2 13.35 um); on
# film_medium (h 24.3 um) 2.4 and 1.5 um halve a sliver for some seed of
# 1..12, 1.2 um none; on film_paper (h 15.6 um) 1.6 ... 0.8 um do, 0.6 um
# none.
ENS="solver=lbfgs vol_mode=j strain_end=0.15 qs_strain_step=0.005 images_at=none vtk_at=none"
for pair in film_coarse:4e-6 film_medium:1.2e-6 film_thin2:1.3e-6 film_paper:6e-7; do
    mesh=${pair%%:*}
    amp=${pair#*:}
    for K in 1e-5 1e-4; do
        for seed in 1 2 3 4 5 6 7 8 9 10; do
            d='${OUT:-out/stripes}'/ens_${mesh}_K${K}_s$seed
            echo "d=$d; [ -s \$d/summary.txt ] || \${LCE:-build/lce} run $SCENE mesh=meshes/$mesh.lcem $ENS element=plain frank_K=$K perturb_amp=$amp perturb_seed=$seed --quiet --force --out \$d"
        done
    done
done
# The same runs without jitter (the mesh file as it is), seed 0.
for mesh in film_coarse film_medium film_thin2 film_paper; do
    for K in 1e-5 1e-4; do
        d='${OUT:-out/stripes}'/base_${mesh}_K${K}_s0
        echo "d=$d; [ -s \$d/summary.txt ] || \${LCE:-build/lce} run $SCENE mesh=meshes/$mesh.lcem $ENS element=plain frank_K=$K --quiet --force --out \$d"
    done
done
# The jitter's size: film_coarse again at 1.5 um (h / 26, film_paper's
# ratio) against its 4 um.
for K in 1e-5 1e-4; do
    for seed in 1 2 3 4 5 6 7 8 9 10; do
        d='${OUT:-out/stripes}'/ensamp_film_coarse_K${K}_s$seed
        echo "d=$d; [ -s \$d/summary.txt ] || \${LCE:-build/lce} run $SCENE mesh=meshes/film_coarse.lcem $ENS element=plain frank_K=$K perturb_amp=1.5e-6 perturb_seed=$seed --quiet --force --out \$d"
    done
done
# The critical angle: film_thin2 (h ~ xi at 1e-4 N: walls resolved), no
# jitter, to 20%.
ANG="solver=lbfgs vol_mode=j strain_end=0.2 qs_strain_step=0.005 images_at=none vtk_at=none"
for a in 80 82 84 86 87 88 89 89.5 89.9 90; do
    d='${OUT:-out/stripes}'/angle_film_thin2_K1e-4_a$a
    echo "d=$d; [ -s \$d/summary.txt ] || \${LCE:-build/lce} run $SCENE mesh=meshes/film_thin2.lcem $ANG element=plain frank_K=1e-4 angle_deg=$a --quiet --force --out \$d"
done
# Converged widths (issue 20 items 4-5; tools/BENCH.md "Converged widths"):
# ladders with solver=lbfgs, nmin=1 (the unturned rung is never the
# stable lowest), on two mesh sequences of 3 sizes each: the extruded
# 2-layer film_thin2c / film_thin2 / film_thin2f (in-plane 27, 13.5,
# 6.75 um; committed .lcem) and the structured film_s r = 2, 3, 4 (25,
# 16.7, 12.5 um, r layers; made by the job from meshes/film_s.geo with
# gmsh into ${OUT}/mesh, converter ${MSH2LCE:-build/msh2lce}), at frank_K
# 1e-3, 1e-4, 1e-5 N, nmax 4, 5, 6 (the rungs past the least-energy count
# that matter), element plain and anpf.  Each line makes its own mesh if
# it is missing (a temporary name, then mv: concurrent jobs do not clash).
# gmsh_mk M ARGS GEO: mk <- a job line's prefix that makes the mesh M
# (a path under ${OUT}/mesh) when it is missing: gmsh -3 ARGS GEO, then
# the converter, under a temporary name and then mv (concurrent jobs do
# not clash).  Its '&&' are written '\&\&' for the sed of each echo.
gmsh_mk() {
    mk="[ -s $1 ] || { mkdir -p \${OUT:-out/stripes}/mesh \&\& gmsh -3 $2 -format msh41 -v 2 -o $1.\$\$.msh $3 > /dev/null \&\& \${MSH2LCE:-build/msh2lce} $1.\$\$.msh $1.\$\$ > /dev/null \&\& rm -f $1.\$\$.msh \&\& mv $1.\$\$ $1; } \&\& "
}
# mesh_vars MESH: m <- the mesh's path in a job line, mk <- the prefix
# that makes it (film_s r: from meshes/film_s.geo into ${OUT}/mesh; the
# committed meshes need none).  It sets only m, mk and its own mv_*
# (sh has no local variables: the callers' loops use r, and a mesh_vars
# that set r made the sizesel_* names grow, film_s2_Lx1.5_Ly0.5_Lx0.75_...,
# until session 25).
mesh_vars() {
    case $1 in
    film_s*_Lx*_Ly*)
        # film_sR_LxX_LyY: film_s r = R, X mm between the clamps, Y mm wide
        m='${OUT:-out/stripes}'/mesh/$1.lcem
        mv_r=${1#film_s}
        mv_lx=${1#*_Lx}
        gmsh_mk "$m" "-setnumber r ${mv_r%%_*} -setnumber Lx ${mv_lx%%_*}e-3 -setnumber Ly ${1##*_Ly}e-3" meshes/film_s.geo ;;
    film_s*z*)
        # film_sRzN: r = R in plane, N layers through the thickness
        m='${OUT:-out/stripes}'/mesh/$1.lcem
        mv_r=${1#film_s}
        gmsh_mk "$m" "-setnumber r ${mv_r%z*} -setnumber nz ${1##*z}" meshes/film_s.geo ;;
    film_thin2cz*|film_thin2fz*)
        # film_thin2czN, film_thin2fzN: film_thin2c's / film_thin2f's
        # in-plane size (27, 6.75 um), N extruded layers
        m='${OUT:-out/stripes}'/mesh/$1.lcem
        mv_lc=27e-6
        case $1 in film_thin2fz*) mv_lc=6.75e-6 ;; esac
        gmsh_mk "$m" "-setnumber lc $mv_lc -setnumber nz ${1##*z}" meshes/film_x2.geo ;;
    film_thin2ff)
        # film_thin2f halved in plane (3.4 um, 2 layers; 907k tets: a
        # binary built with CHOL_BLOCKS=41772613)
        m='${OUT:-out/stripes}'/mesh/$1.lcem
        gmsh_mk "$m" "-setnumber lc 3.4e-6" meshes/film_x2.geo ;;
    film_thin2z*)
        # film_thin2zN: film_thin2's in-plane size, N extruded layers
        m='${OUT:-out/stripes}'/mesh/$1.lcem
        gmsh_mk "$m" "-setnumber lc 13.5e-6 -setnumber nz ${1##*z}" meshes/film_x2.geo ;;
    film_s*)
        m='${OUT:-out/stripes}'/mesh/$1.lcem
        gmsh_mk "$m" "-setnumber r ${1#film_s}" meshes/film_s.geo ;;
    *)
        m=meshes/$1.lcem
        mk= ;;
    esac
}
CONV="vol_mode=j strain=0.15 solver=lbfgs nmin=1"
for el in plain anpf; do
    for K in 1e-4 1e-3 1e-5; do
        case $K in 1e-3) nmax=4 ;; 1e-4) nmax=5 ;; *) nmax=6 ;; esac
        for mesh in film_thin2c film_thin2 film_thin2f film_s2 film_s3 film_s4; do
            d='${OUT:-out/stripes}'/conv_${mesh}_K${K}_${el}
            mesh_vars $mesh
            echo "d=$d; [ -s \$d/ladder.txt ] || { ${mk}mkdir -p \$d && \${LCE:-build/lce} stripes $SCENE mesh=$m $CONV nmax=$nmax frank_K=$K element=$el > \$d/ladder.txt.tmp && mv \$d/ladder.txt.tmp \$d/ladder.txt; }" | sed 's/\\&/\&/g'
        done
    done
done
# The width against the film's size (issue 20 item 5) at frank_K 1e-4 N,
# where film_s r = 2, 3, 4 agree (2 stripes, 215-217 um: tools/BENCH.md
# "Converged widths"), on film_s r = 2 (the coarsest of them; 5 s a
# ladder): the length between the clamps Lx = 0.75 ... 3 mm at the width
# 0.5 mm, and the width Ly = 0.25 ... 1 mm at Lx = 1.5 mm (the base size is
# conv_film_s2_K1e-4_plain).  Meshes made by the job (film_s.geo's Lx, Ly).
for size in 0.75:0.5 1.0:0.5 2.25:0.5 3.0:0.5 1.5:0.25 1.5:0.35 1.5:0.75 1.5:1.0; do
    Lx=${size%%:*}
    Ly=${size#*:}
    case $Ly in 0.75|1.0) nmax=7 ;; *) nmax=5 ;; esac
    mesh=film_s2_Lx${Lx}_Ly${Ly}
    d='${OUT:-out/stripes}'/size_${mesh}_K1e-4_plain
    mesh_vars $mesh
    echo "d=$d; [ -s \$d/ladder.txt ] || { ${mk}mkdir -p \$d && \${LCE:-build/lce} stripes $SCENE mesh=$m $CONV nmax=$nmax frank_K=1e-4 element=plain > \$d/ladder.txt.tmp && mv \$d/ladder.txt.tmp \$d/ladder.txt; }" | sed 's/\\&/\&/g'
done
# The 2-stripe rung of the extruded film at frank_K 1e-4 N left unbalanced
# at qs_max_iter = 20000 on film_thin2 and film_thin2f: again to 100,000.
for mesh in film_thin2 film_thin2f; do
    d='${OUT:-out/stripes}'/long_${mesh}_K1e-4_plain_n2
    echo "d=$d; [ -s \$d/ladder.txt ] || { mkdir -p \$d && \${LCE:-build/lce} stripes $SCENE mesh=meshes/$mesh.lcem vol_mode=j strain=0.15 solver=lbfgs nmin=2 nmax=2 qs_max_iter=100000 frank_K=1e-4 element=plain > \$d/ladder.txt.tmp && mv \$d/ladder.txt.tmp \$d/ladder.txt; }"
done
# Ensembles on the two mesh sequences (issue 20 items 1 and 4): the pull
# of the ensembles above (solver=lbfgs, 0.5% increments to 15%, element
# plain), perturb_seed 1..10, on the extruded film_thin2c / film_thin2 /
# film_thin2f and the structured film_s r = 2, 3, 4, at frank_K 1e-5,
# 1e-4, 1e-3 N -> seq_MESH_KK_sS, and each once without jitter
# (seq0_MESH_KK_s0).  The jitter is h/15 on every mesh (h
# the in-plane element size lce prints: 26.5, 13.4, 6.71; 28.2, 18.8,
# 14.1 um), one ratio so that the jitter's energy (about quadratic in
# amp/h) is the same along a sequence; h/10 is refused by some seed on
# film_thin2f (a tet halved: seed 6) and on film_s r = 2, 3, 4 (4-8 of
# 10 seeds), h/14 by none (tried seeds 1..10, 1e-4 N).
SEQ="solver=lbfgs vol_mode=j strain_end=0.15 qs_strain_step=0.005 images_at=none vtk_at=none element=plain"
SEQ_AMPS="film_thin2c:1.77e-6 film_s2:1.88e-6 film_thin2:8.9e-7 film_s3:1.25e-6 film_s4:9.4e-7 film_thin2f:4.5e-7"
# seq_amp MESH: the sequence's jitter (h/15) for MESH, m
seq_amp() {
    for pair in $SEQ_AMPS; do
        [ "${pair%%:*}" = "$1" ] && { echo "${pair#*:}"; return; }
    done
    echo "seq_amp: no jitter for $1" >&2
    exit 1
}
for K in 1e-4 1e-5 1e-3; do
    for mesh in film_thin2c film_s2 film_thin2 film_s3 film_s4 film_thin2f; do
        amp=$(seq_amp $mesh)
        mesh_vars $mesh
        for seed in 1 2 3 4 5 6 7 8 9 10; do
            d='${OUT:-out/stripes}'/seq_${mesh}_K${K}_s$seed
            echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=$K perturb_amp=$amp perturb_seed=$seed --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
        done
        d='${OUT:-out/stripes}'/seq0_${mesh}_K${K}_s0
        echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=$K --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
    done
done
# The paper's frank_K = 1e-7 N (issue 20 item 6) on the extruded 2-layer
# family carried one size further: film_thin2c / film_thin2 / film_thin2f
# (27, 13.5, 6.75 um in-plane; committed) and film_thin2ff (3.4 um:
# 228,540 nodes, 907,068 tets; its L-BFGS factor needs 3.71e7 blocks: a
# binary built with make CHOL_BLOCKS=41772613 or more, else refused at
# once; made by the job from meshes/film_x2.geo with gmsh, 39 MB, not
# committed).  Per mesh
# the count a pull selects (sel_*: lce run as the ensembles, no jitter)
# and the ladder split into one rung a job (rung_*_nN: N = 1 .. 4, and
# the count the pull selected on that mesh, measured with commit 586a8df:
# tools/BENCH.md "The reruns completed, and the paper's K"), and on the
# two cheap meshes the rest of the ladder, N = 5 .. 30 (lad_*).
K7="solver=lbfgs vol_mode=j strain_end=0.15 qs_strain_step=0.005 images_at=none vtk_at=none"
for pair in film_thin2c:15 film_thin2:21 film_thin2f:16 film_thin2ff:19; do
    mesh=${pair%%:*}
    nsel=${pair#*:}
    mesh_vars $mesh
    d='${OUT:-out/stripes}'/sel_${mesh}_K1e-7_plain
    echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $K7 element=plain frank_K=1e-7 --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
    for n in 1 2 3 4 $nsel; do
        d='${OUT:-out/stripes}'/rung_${mesh}_K1e-7_plain_n$n
        echo "d=$d; [ -s \$d/ladder.txt ] || { ${mk}mkdir -p \$d && \${LCE:-build/lce} stripes $SCENE mesh=$m vol_mode=j strain=0.15 solver=lbfgs nmin=$n nmax=$n frank_K=1e-7 element=plain > \$d/ladder.txt.tmp && mv \$d/ladder.txt.tmp \$d/ladder.txt; }" | sed 's/\\&/\&/g'
    done
    case $mesh in
    film_thin2c|film_thin2)
        d='${OUT:-out/stripes}'/lad_${mesh}_K1e-7_plain
        echo "d=$d; [ -s \$d/ladder.txt ] || { mkdir -p \$d && \${LCE:-build/lce} stripes $SCENE mesh=$m vol_mode=j strain=0.15 solver=lbfgs nmin=5 nmax=30 frank_K=1e-7 element=plain > \$d/ladder.txt.tmp && mv \$d/ladder.txt.tmp \$d/ladder.txt; }" ;;
    esac
done
# The pull with branch switching (scene key qs_branch = mode, src/README.md
# section 15): the sequences' unjittered pull with a stability check after
# every increment from a strain below the threshold (lce mode on
# film_thin2c: 8.0-8.25% at 1e-4 N, 10.0-10.25% at 1e-3 N; none sharp at
# 1e-5 N), a step down the lowest mode at a saddle -> br_MESH_KK, the
# checks' lines in br_MESH_KK.log.
# branch_from K: the checks' first strain, below the threshold at K
branch_from() {
    case $1 in 1e-3) echo 0.08 ;; 1e-4) echo 0.06 ;; *) echo 0.04 ;; esac
}
for K in 1e-3 1e-4 1e-5; do
    from=$(branch_from $K)
    for mesh in film_thin2c film_s2 film_thin2 film_s3 film_s4 film_thin2f; do
        mesh_vars $mesh
        d='${OUT:-out/stripes}'/br_${mesh}_K${K}
        echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}mkdir -p \$d \&\& \${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=$K qs_branch=mode qs_branch_from=$from --quiet --force --out \$d 2> \$d.log; }" | sed 's/\\&/\&/g'
    done
done
# The same pull with branch switching as an ensemble (issue 20 items 1 and
# 4): does the critical mode make the selection independent of the mesh's
# irregularity?  The jittered pulls of seq_* (perturb_seed 1..10, h/15)
# with the checks of br_*, on the two cheap meshes of the two families
# (film_thin2c, film_s2; ~90 s a run) -> brseq_MESH_KK_sS; at 1e-4 N, where
# film_thin2c's ensemble split 3 / 4 and the families' unjittered pulls
# disagreed (4 / 3), also the next size of each (film_thin2, film_s3).
for K in 1e-3 1e-4 1e-5; do
    from=$(branch_from $K)
    meshes="film_thin2c film_s2"
    [ $K = 1e-4 ] && meshes="$meshes film_thin2 film_s3"
    for mesh in $meshes; do
        amp=$(seq_amp $mesh)
        mesh_vars $mesh
        for seed in 1 2 3 4 5 6 7 8 9 10; do
            d='${OUT:-out/stripes}'/brseq_${mesh}_K${K}_s$seed
            echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}mkdir -p \$d \&\& \${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=$K perturb_amp=$amp perturb_seed=$seed qs_branch=mode qs_branch_from=$from --quiet --force --out \$d 2> \$d.log; }" | sed 's/\\&/\&/g'
        done
    done
done
# Why the families differ (issue 20 item 3): the layers through the
# thickness.  The unjittered pull with checks at 1e-4 N (br_*) on one
# in-plane mesh of each family with another layer count: film_s4's grid
# (12.5 um) in 2 and 6 layers (it has 4), film_thin2's triangles (13.5 um)
# in 4 layers (it has 2) -> br_film_s4z2_K1e-4, ... (tools/BENCH.md "Why
# the families differ"; ~12, ~60 and ~30 min).
from=$(branch_from 1e-4)
for mesh in film_s4z2 film_s4z6 film_thin2z4; do
    mesh_vars $mesh
    d='${OUT:-out/stripes}'/br_${mesh}_K1e-4
    echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}mkdir -p \$d \&\& \${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=1e-4 qs_branch=mode qs_branch_from=$from --quiet --force --out \$d 2> \$d.log; }" | sed 's/\\&/\&/g'
done
# The neighbour term's effective K (the Frank tensor, src/frank.c; `lce
# info` prints it): the 2-layer meshes' in-plane K is M_yy x frank_K,
# M_yy = 0.677 (film_s4z2) and 0.773 (film_thin2).  The same pull with
# frank_K / M_yy (their in-plane K then 1e-4 N) -> br_MESH_Ky1e-4, and with
# frank_mode = calibrated (the tensor's in-plane block made the identity)
# at 1e-4 N -> br_MESH_K1e-4_cal (and jittered: film_thin2c seeds 1..10,
# film_thin2 1, 2 -> brseq_MESH_K1e-4_cal_sS); at 1e-5 N the jittered pulls without
# checks (seq_*: seeds 1..5) and at the paper's 1e-7 N the selecting pull
# (sel_*) on the extruded family, calibrated -> seq_MESH_K1e-5_cal_sS,
# sel_MESH_K1e-7_cal (tools/BENCH.md "Why the families differ").
for pair in film_s4z2:1.478e-4 film_thin2:1.295e-4; do
    mesh=${pair%%:*}
    mesh_vars $mesh
    d='${OUT:-out/stripes}'/br_${mesh}_Ky1e-4
    echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}mkdir -p \$d \&\& \${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=${pair#*:} qs_branch=mode qs_branch_from=$from --quiet --force --out \$d 2> \$d.log; }" | sed 's/\\&/\&/g'
done
for mesh in film_thin2c film_thin2 film_s4z2; do
    mesh_vars $mesh
    d='${OUT:-out/stripes}'/br_${mesh}_K1e-4_cal
    echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}mkdir -p \$d \&\& \${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=1e-4 frank_mode=calibrated qs_branch=mode qs_branch_from=$from --quiet --force --out \$d 2> \$d.log; }" | sed 's/\\&/\&/g'
done
for mesh in film_thin2c film_thin2; do
    amp=$(seq_amp $mesh)
    mesh_vars $mesh
    seeds="1 2"
    [ $mesh = film_thin2c ] && seeds="1 2 3 4 5 6 7 8 9 10"
    for seed in $seeds; do
        d='${OUT:-out/stripes}'/brseq_${mesh}_K1e-4_cal_s$seed
        echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}mkdir -p \$d \&\& \${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=1e-4 frank_mode=calibrated perturb_amp=$amp perturb_seed=$seed qs_branch=mode qs_branch_from=$from --quiet --force --out \$d 2> \$d.log; }" | sed 's/\\&/\&/g'
    done
done
for mesh in film_thin2c film_thin2 film_thin2f; do
    amp=$(seq_amp $mesh)
    mesh_vars $mesh
    for seed in 1 2 3 4 5; do
        d='${OUT:-out/stripes}'/seq_${mesh}_K1e-5_cal_s$seed
        echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=1e-5 frank_mode=calibrated perturb_amp=$amp perturb_seed=$seed --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
    done
done
for mesh in film_thin2c film_thin2 film_thin2f film_thin2ff; do
    mesh_vars $mesh
    d='${OUT:-out/stripes}'/sel_${mesh}_K1e-7_cal
    echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $K7 frank_K=1e-7 frank_mode=calibrated --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
done
# The walls' width (issue 20 item 7; summary.txt's walls_final,
# wall_width_ref_m, inplane_h_m): the calibrated jittered pull without
# checks, seed 1, at 1e-4 N on both sequences and at 1e-5 N on the
# structured one (the extruded one's are seq_MESH_K1e-5_cal_s1 above), and
# at 1e-5 N on one size more of each family (film_s6, film_thin2ff) and on
# the extruded in-plane meshes in 4 layers -> seq_MESH_KK_cal_s1
# (tools/BENCH.md "The walls' width").
# Also the layers at 1e-5 N: film_s4's grid in 2 and 6 layers; and seeds
# 2..5 on the cheaper meshes (film_s2, film_s3, film_s4, film_thin2cz4,
# film_thin2z4) and 2, 3 on film_s6.  film_s6, film_thin2fz4, film_s4z6 and
# film_thin2ff need a binary built with CHOL_BLOCKS=41772613.
SEQ_AMPS="$SEQ_AMPS film_s6:6.3e-7 film_thin2cz4:1.77e-6 film_thin2z4:8.9e-7 film_thin2fz4:4.5e-7 film_thin2ff:2.25e-7 film_s4z2:9.4e-7 film_s4z6:9.4e-7"
for mk_pair in 1e-4:1:"film_thin2c film_s2 film_s3 film_thin2 film_s4 film_thin2f" \
        1e-5:1:"film_s2 film_s3 film_s4 film_thin2cz4 film_thin2z4 film_s6 film_thin2fz4 film_thin2ff film_s4z2 film_s4z6" \
        1e-5:"2 3 4 5":"film_s2 film_thin2cz4 film_s3 film_thin2z4 film_s4" \
        1e-5:"2 3":"film_s6"; do
    K=${mk_pair%%:*}
    rest=${mk_pair#*:}
    seeds=${rest%%:*}
    for mesh in ${rest#*:}; do
        amp=$(seq_amp $mesh)
        mesh_vars $mesh
        for seed in $seeds; do
            d='${OUT:-out/stripes}'/seq_${mesh}_K${K}_cal_s$seed
            echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=$K frank_mode=calibrated perturb_amp=$amp perturb_seed=$seed --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
        done
    done
done
# and with the locking-free element at 1e-5 N, seed 1 -> seq_MESH_K1e-5_cal_anpf_s1
for mesh in film_thin2c film_thin2 film_s4 film_thin2f; do
    amp=$(seq_amp $mesh)
    mesh_vars $mesh
    d='${OUT:-out/stripes}'/seq_${mesh}_K1e-5_cal_anpf_s1
    echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m ${SEQ%element=plain}element=anpf frank_K=1e-5 frank_mode=calibrated perturb_amp=$amp perturb_seed=1 --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
done
# The width the pull selects against the film's size (issue 20 item 5; session
# 23): the calibrated jittered pull of seq_*_cal_* above on film_s r = 2, 3, 4
# at the sizes of size_* (Lx 0.75 ... 3 mm between the clamps at 0.5 mm wide; Ly
# 0.25 ... 1.5 mm wide at 1.5 mm) and the base size, at frank_K 1e-4 and 1e-5 N,
# seeds 1..10 (film_s r = 2), 1..3 (r = 3), 1 (r = 4) ->
# sizesel_film_sR_LxX_LyY_KK_cal_sS (tools/BENCH.md "The selected width
# against the film's size").  film_s4_Lx1.5_Ly1.5 needs a binary built with
# CHOL_BLOCKS=14447455 or more (the capacity error says so).
for r in 2 3 4; do
    case $r in 2) seeds="1 2 3 4 5 6 7 8 9 10" ;; 3) seeds="1 2 3" ;; *) seeds=1 ;; esac
    amp=$(seq_amp film_s$r)
    for K in 1e-4 1e-5; do
        for size in 1.5:0.5 0.75:0.5 1.0:0.5 2.25:0.5 3.0:0.5 1.5:0.25 1.5:0.35 1.5:0.75 1.5:1.0 1.5:1.5; do
            mesh=film_s${r}_Lx${size%%:*}_Ly${size#*:}
            mesh_vars $mesh
            for seed in $seeds; do
                d='${OUT:-out/stripes}'/sizesel_${mesh}_K${K}_cal_s$seed
                echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=$K frank_mode=calibrated perturb_amp=$amp perturb_seed=$seed --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
            done
        done
    done
done
# The critical angle on the converged setting (issue 20 item 8; session 23):
# the angle runs above (to 20%) with the calibrated neighbour term and the
# sequences' jitter, on film_s r = 2 (seeds 1..5) and 3 (seeds 1..3) at
# frank_K 1e-4 N -> cangle_film_sR_K1e-4_cal_aA_sS.
for r in 2 3; do
    case $r in 2) seeds="1 2 3 4 5" ;; *) seeds="1 2 3" ;; esac
    amp=$(seq_amp film_s$r)
    mesh_vars film_s$r
    for a in 80 84 86 87 88 89 89.5 90; do
        for seed in $seeds; do
            d='${OUT:-out/stripes}'/cangle_film_s${r}_K1e-4_cal_a${a}_s$seed
            echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $ANG element=plain frank_K=1e-4 frank_mode=calibrated angle_deg=$a perturb_amp=$amp perturb_seed=$seed --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
        done
    done
done
# The selected width against K on the converged setting (issue 20 items 4
# and 5; session 24): the calibrated jittered pull of sizesel_* at the base
# size (1.5 x 0.5 mm) on film_s r = 2, 3, 4, 6 at frank_K 3e-6, 3e-5, 3e-4
# and 1e-3 N, seeds 1..10 (r = 2, 3), 1..5 (r = 4), 1..2 (r = 6) ->
# kscan_film_sR_KK_cal_sS; at 1e-4 and 1e-5 N the base size's sizesel_*
# ensembles above carried to the same seeds (film_s6 at 1e-5 N is
# seq_film_s6_K1e-5_cal_sS).  film_s6 needs a binary built with
# CHOL_BLOCKS=41772613 (tools/BENCH.md "The selected width against K").
for r in 2 3 4 6; do
    case $r in 2|3) seeds="1 2 3 4 5 6 7 8 9 10" ;; 4) seeds="1 2 3 4 5" ;; *) seeds="1 2" ;; esac
    amp=$(seq_amp film_s$r)
    mesh_vars film_s$r
    for K in 3e-6 3e-5 3e-4 1e-3 1e-4 1e-5; do
        for seed in $seeds; do
            case $K:$r in
            1e-4:2|1e-5:2) continue ;; # all ten in sizesel_* above
            1e-4:3|1e-5:3|1e-4:4|1e-5:4)
                [ $seed -le $(case $r in 3) echo 3 ;; *) echo 1 ;; esac) ] && continue
                d='${OUT:-out/stripes}'/sizesel_film_s${r}_Lx1.5_Ly0.5_K${K}_cal_s$seed ;;
            1e-5:6) continue ;; # seq_film_s6_K1e-5_cal_s1..3 above
            1e-4:6) d='${OUT:-out/stripes}'/seq_film_s6_K1e-4_cal_s$seed ;;
            *) d='${OUT:-out/stripes}'/kscan_film_s${r}_K${K}_cal_s$seed ;;
            esac
            echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=$K frank_mode=calibrated perturb_amp=$amp perturb_seed=$seed --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
        done
    done
done
# and the same at 1.5 mm wide (the width does not depend on the film's
# width: "The selected width against the film's size"), where the film holds
# 4 or more stripes at the larger K: film_s r = 2, 3, 4 at 3e-5, 3e-4 and
# 1e-3 N, seeds 1..10, 1..3, 1 (1e-4 and 1e-5 N are sizesel_*'s) ->
# kscan_film_sR_Lx1.5_Ly1.5_KK_cal_sS.
# The low-K end one mesh further (session 25): film_s r = 5 (11 um in plane,
# 675k tets, 137k nodes; its factor fits make stripes' binary; ~40 min a
# pull here) at 1e-5, 3e-5, 1e-4 and 3e-4 N, seeds 1..2 ->
# kscan_film_s5_Lx1.5_Ly1.5_KK_cal_sS.
SEQ_AMPS="$SEQ_AMPS film_s5:7.5e-7"
# kscan_wide R K SEED: the line of film_s r = R at 1.5 x 1.5 mm, frank_K = K
kscan_wide() {
    kw_amp=$(seq_amp film_s$1)
    mesh_vars film_s$1_Lx1.5_Ly1.5
    d='${OUT:-out/stripes}'/kscan_film_s$1_Lx1.5_Ly1.5_K$2_cal_s$3
    echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=$2 frank_mode=calibrated perturb_amp=$kw_amp perturb_seed=$3 --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
}
for r in 2 3 4 5; do
    case $r in 2) seeds="1 2 3 4 5 6 7 8 9 10" ;; 3) seeds="1 2 3" ;; 4) seeds=1 ;; *) seeds="1 2" ;; esac
    case $r in 5) Ks="3e-5 1e-5 1e-4 3e-4" ;; *) Ks="3e-5 3e-4 1e-3" ;; esac
    for K in $Ks; do
        for seed in $seeds; do
            kscan_wide $r $K $seed
        done
    done
done
# At 1e-3 N the pull without checks stays on the unrotated saddle to 15% on
# film_s4 (session 24): the same pull with the checks (qs_branch = mode,
# src/branch.c) from 12% on film_s r = 3 and 4 at 1.5 mm wide, seed 1 ->
# kscanbr_film_sR_Lx1.5_Ly1.5_K1e-3_cal_s1 (session 25).
for r in 3 4; do
    amp=$(seq_amp film_s$r)
    mesh=film_s${r}_Lx1.5_Ly1.5
    mesh_vars $mesh
    d='${OUT:-out/stripes}'/kscanbr_${mesh}_K1e-3_cal_s1
    echo "d=$d; [ -s \$d/summary.txt ] || { ${mk}\${LCE:-build/lce} run $SCENE mesh=$m $SEQ frank_K=1e-3 frank_mode=calibrated perturb_amp=$amp perturb_seed=1 qs_branch=mode qs_branch_from=0.12 --quiet --force --out \$d; }" | sed 's/\\&/\&/g'
done
# The finest pair at 1.5 mm wide with more than one seed each (session 26):
# film_s r = 4 at 1e-4 N, seeds 2 and 3 (seed 1 is sizesel_*'s), and film_s
# r = 6 (9.4 um in plane, 1,166,400 tets, 229,327 nodes; over the default
# MAX_TETS: make stripes builds with STRIPES_TETS, STRIPES_NODES and
# STRIPES_CHOL, which fit it; ~1.6 h a pull here) at 1e-5 and 1e-4 N,
# seeds 1 and 2, and at 3e-5 N seed 1 -> kscan_film_sR_Lx1.5_Ly1.5_KK_cal_sS.
kscan_wide 4 1e-4 2
kscan_wide 4 1e-4 3
for K in 1e-5 1e-4; do
    kscan_wide 6 $K 1
    kscan_wide 6 $K 2
done
kscan_wide 6 3e-5 1
