# Makefile -- nematic liquid-crystal elastomer simulator (C99, libc + libm).
#
#   make                 build/lce and build/msh2lce (portable -O2)
#   make FAST=1          the same with -O3 -march=native and friends
#   make CLONES=0        the portable build without the element loop's
#                        load-time choice of AVX-512/AVX2/SSE2 code
#   make REAL=float      single-precision hot state (positions stay double;
#                        add COORD=float for float positions too)
#   make OMP=1           run the element pass's partitions (scene key
#                        threads) in parallel with OpenMP (links libgomp;
#                        the default build has no OpenMP)
#   make MAX_TETS=N MAX_NODES=N ...   other capacities (include/lce/config.h)
#   make test            the test suite (what CI runs)
#   make bench           speed table (no pass/fail)
#   make meshes          regenerate meshes/*.lcem from meshes/*.geo (needs gmsh)
#   make install PREFIX=/usr/local

CC      ?= cc
PREFIX  ?= /usr/local
BUILD   ?= build

WARN    = -std=c99 -pedantic -Wall -Wextra -Wshadow -Wstrict-prototypes \
          -Wmissing-prototypes -Wpointer-arith -Wcast-qual -Wconversion
ifeq ($(FAST),1)
OPT     = -O3 -march=native -ffp-contract=fast -fno-math-errno -fno-trapping-math \
          -fopenmp-simd -DLCE_OMP_SIMD
HOT_OPT =
else
OPT     = -O2
# The element loop (src/hotloop.c) in the portable build: -O3 and the math
# flags under which gcc vectorises its lane loop (none is machine-specific;
# at -O2 gcc leaves it scalar: tools/BENCH.md "The portable build"), and,
# with gcc on x86-64, clones for AVX-512, AVX2 and SSE2 picked at load time
# (LCE_CLONES, hotloop.c; use_gather: let the clones use gather
# instructions, which gcc's generic tuning avoids).  CLONES=0: one copy.
HOT_OPT = -O3 -ffp-contract=fast -fno-math-errno -fno-trapping-math \
          -fopenmp-simd -DLCE_OMP_SIMD
CC_MACROS := $(shell $(CC) -dM -E -x c /dev/null 2>/dev/null)
ifneq ($(CLONES),0)
ifneq ($(filter __x86_64__,$(CC_MACROS)),)
ifeq ($(filter __clang__,$(CC_MACROS)),)
HOT_OPT += -DLCE_CLONES -mtune-ctrl=use_gather
endif
endif
endif
endif
# x86-64's default code model reaches 2 GB of static data; the test
# runner's four worlds and solver = lbfgs's work arrays (lbfgs.h) are more,
# and the medium model places arrays that large beyond it.
# MCMODEL= turns it off (make asan does: gcc 12's AddressSanitizer and the
# medium model put a 64 KiB buffer and a world into sections of different
# types, "section type conflict"; the asan build halves the capacities to
# stay under 2 GB instead).
MCMODEL ?= medium
ifneq ($(MCMODEL),)
ifneq ($(filter __x86_64__,$(shell $(CC) -dM -E -x c /dev/null 2>/dev/null)),)
OPT    += -mcmodel=$(MCMODEL)
endif
endif
DEFS    =
ifeq ($(OMP),1)
OPT    += -fopenmp
endif
ifeq ($(REAL),float)
DEFS   += -DLCE_REAL_FLOAT
endif
ifeq ($(COORD),float)
DEFS   += -DLCE_COORD_FLOAT
endif
# capacities and tuning thresholds (include/lce/config.h): make KNOB=N
# passes -DLCE_KNOB=N
KNOBS   = MAX_GHOSTS MAX_THREADS MAX_NODES MAX_TETS MAX_GROUPS \
          MAX_MSH_ENTRIES MAX_SAMPLES STRIPES_MAX GATHER_PREFETCH_BYTES \
          DIRECTOR_PREFETCH_BYTES LBFGS_M CHOL_BLOCKS
DEFS   += $(strip $(foreach k,$(KNOBS),$(if $($(k)),-DLCE_$(k)=$($(k)))))
CFLAGS_ALL = $(WARN) $(OPT) $(DEFS) -Iinclude $(CFLAGS) $(EXTRA_CFLAGS)
LDLIBS  = -lm

LIB_SRC  = $(filter-out src/main.c,$(wildcard src/*.c))
LIB_OBJ  = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
TEST_SRC = $(wildcard tests/test_*.c)
TEST_OBJ = $(TEST_SRC:tests/%.c=$(BUILD)/obj/tests/%.o)
HDRS     = $(wildcard include/lce/*.h) tests/test.h

all: $(BUILD)/lce $(BUILD)/msh2lce $(BUILD)/lce_peak

# Rebuild everything when the flags change.
$(BUILD)/flags: FORCE
	@mkdir -p $(BUILD)
	@echo '$(CC) $(CFLAGS_ALL) hot: $(HOT_OPT)' | cmp -s - $@ || \
	    echo '$(CC) $(CFLAGS_ALL) hot: $(HOT_OPT)' > $@

$(BUILD)/obj/hotloop.o: private OPT += $(HOT_OPT)

$(BUILD)/obj/%.o: src/%.c $(HDRS) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(BUILD)/obj/tests/%.o: tests/%.c $(HDRS) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Itests -c $< -o $@

$(BUILD)/obj/tools/%.o: tools/%.c $(HDRS) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(BUILD)/lce: $(BUILD)/obj/main.o $(LIB_OBJ)
	$(CC) $(CFLAGS_ALL) -o $@ $^ $(LDLIBS)

$(BUILD)/msh2lce: $(BUILD)/obj/tools/msh2lce.o $(LIB_OBJ)
	$(CC) $(CFLAGS_ALL) -o $@ $^ $(LDLIBS)

# The machine's ceilings for the roofline (tools/peak.c; make bench runs the
# FAST=1 copy, whose flags are what the element loop is compiled with).
$(BUILD)/lce_peak: $(BUILD)/obj/tools/peak.o
	$(CC) $(CFLAGS_ALL) -o $@ $^ $(LDLIBS)

$(BUILD)/lce_test: $(TEST_OBJ) $(LIB_OBJ)
	$(CC) $(CFLAGS_ALL) -o $@ $^ $(LDLIBS)

# The test suite: the normal build, then a build with tiny capacities that
# proves the limits are enforced (tests marked for it check the errors);
# the tiny build has CLONES=0, so the plain copy of the element loop is
# tested too (the normal build runs the clone this processor picks), and
# GATHER_PREFETCH_BYTES=0, so its loop prefetches the gathers on every mesh
# (the normal build does so only on meshes far larger than the tests').
test: all $(BUILD)/lce_test
	@mkdir -p $(BUILD)/test_tmp
	$(BUILD)/lce_test
	$(MAKE) --no-print-directory BUILD=$(BUILD)/tiny CLONES=0 MAX_NODES=64 MAX_TETS=128 MAX_GHOSTS=4 CHOL_BLOCKS=512 \
	    MAX_MSH_ENTRIES=512 MAX_SAMPLES=16 GATHER_PREFETCH_BYTES=0 $(BUILD)/tiny/lce_test
	@mkdir -p $(BUILD)/tiny/test_tmp
	LCE_TEST_TMP=$(BUILD)/tiny/test_tmp $(BUILD)/tiny/lce_test tiny
	$(MAKE) --no-print-directory BUILD=$(BUILD)/float REAL=float $(BUILD)/float/lce_test
	@mkdir -p $(BUILD)/float/test_tmp
	LCE_TEST_TMP=$(BUILD)/float/test_tmp $(BUILD)/float/lce_test

# The whole suite in the fast build (FAST=1: -O3 -march=native and FMA
# contraction everywhere), the build the benchmarks and the speed-against-
# error study use: what passes only at -O2 is a defect (a test helper's
# box once differed in the last bit there, and the checkpoint seeds that
# carry its CRC were refused).  .ci/run runs it.
test-fast:
	$(MAKE) --no-print-directory BUILD=$(BUILD)/fast-suite FAST=1 $(BUILD)/fast-suite/lce_test
	@mkdir -p $(BUILD)/fast-suite/test_tmp
	LCE_TEST_TMP=$(BUILD)/fast-suite/test_tmp $(BUILD)/fast-suite/lce_test

# The partitioned pass run in parallel (OpenMP, -O2) gives bitwise the
# result of the same partitions run one after another in the default build:
# the threads test in the OpenMP build, then a short film run with
# threads=2 in both builds, whose series.csv must be identical.
OMP_RUN = meshes/scenes/film90_default.scene strain_end=0.01 speed=0.4 \
          images_at=none vtk_at=none threads=2 --force --quiet
# and the quasi-static solvers through the stripe threshold (their node
# loops, sums and the factor's solve in parts: src/lbfgs.c, chol.c)
OMP_QS_RUN = meshes/scenes/film90_default.scene mesh=meshes/film_coarse.lcem \
             vol_mode=j strain_end=0.12 qs_strain_step=0.01 \
             images_at=none vtk_at=none threads=2 --force --quiet
# (OMP_WAIT_POLICY=passive: threads that sleep at a barrier instead of
# spinning; the same bits, and on a busy machine far faster: tools/BENCH.md
# "Both cores")
omp-check: all
	$(MAKE) --no-print-directory BUILD=$(BUILD)/omp-o2 OMP=1 \
	    $(BUILD)/omp-o2/lce $(BUILD)/omp-o2/lce_test
	@mkdir -p $(BUILD)/omp-o2/test_tmp
	OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive LCE_TEST_TMP=$(BUILD)/omp-o2/test_tmp \
	    $(BUILD)/omp-o2/lce_test model/hotloop
	OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive LCE_TEST_TMP=$(BUILD)/omp-o2/test_tmp \
	    $(BUILD)/omp-o2/lce_test chol
	$(BUILD)/lce run $(OMP_RUN) --out $(BUILD)/omp-o2/seq
	OMP_WAIT_POLICY=passive $(BUILD)/omp-o2/lce run $(OMP_RUN) --out $(BUILD)/omp-o2/par
	cmp $(BUILD)/omp-o2/seq/series.csv $(BUILD)/omp-o2/par/series.csv
	for s in fire lbfgs; do \
	    $(BUILD)/lce run $(OMP_QS_RUN) solver=$$s --out $(BUILD)/omp-o2/seq-$$s && \
	    OMP_WAIT_POLICY=passive $(BUILD)/omp-o2/lce run $(OMP_QS_RUN) solver=$$s --out $(BUILD)/omp-o2/par-$$s && \
	    cmp $(BUILD)/omp-o2/seq-$$s/series.csv $(BUILD)/omp-o2/par-$$s/series.csv || exit 1; \
	done
	@echo 'omp-check: threads=2 in parallel == one after another (bitwise)'

# Executables to PREFIX/bin; meshes and scenes to PREFIX/share/lce/meshes
# (scenes keep their relative mesh paths: share/lce/meshes/scenes/*.scene);
# the manual pages lce(1), msh2lce(1) to PREFIX/share/man/man1.
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/lce/meshes/scenes \
	    $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(BUILD)/lce $(BUILD)/msh2lce $(DESTDIR)$(PREFIX)/bin
	install -m 644 src/lce.1 tools/msh2lce.1 $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 644 meshes/*.lcem meshes/*.geo meshes/README.md $(DESTDIR)$(PREFIX)/share/lce/meshes
	install -m 644 meshes/scenes/*.scene meshes/scenes/README.md $(DESTDIR)$(PREFIX)/share/lce/meshes/scenes

clean:
	rm -rf $(BUILD)

FORCE:
# Speed table (tools/BENCH.md): the portable build, FAST=1, FAST=1 in
# single precision (one core), and FAST=1 OMP=1 (threads=1 and 2), each in
# its own build directory.
#   make bench BENCH_REPEAT=5 BENCH_STEPS=400   (rounds, default 3)
BENCH_BUILDS = o2 fast float omp
bench:
	$(MAKE) --no-print-directory BUILD=$(BUILD)/bench-o2 \
	    $(BUILD)/bench-o2/lce $(BUILD)/bench-o2/msh2lce
	$(MAKE) --no-print-directory BUILD=$(BUILD)/bench-fast FAST=1 \
	    $(BUILD)/bench-fast/lce $(BUILD)/bench-fast/msh2lce \
	    $(BUILD)/bench-fast/lce_peak
	$(MAKE) --no-print-directory BUILD=$(BUILD)/bench-float FAST=1 REAL=float \
	    $(BUILD)/bench-float/lce $(BUILD)/bench-float/msh2lce
	$(MAKE) --no-print-directory BUILD=$(BUILD)/bench-omp FAST=1 OMP=1 \
	    $(BUILD)/bench-omp/lce $(BUILD)/bench-omp/msh2lce
	BENCH_PEAK=$(BUILD)/bench-fast/lce_peak \
	    sh tools/bench.sh $(BUILD)/bench $(foreach b,$(BENCH_BUILDS),$(b)=$(BUILD)/bench-$(b)/lce)

.PHONY: all test test-fast install clean bench omp-check FORCE

# ---- meshes (needs gmsh 4.x): meshes/NAME.lcem from meshes/NAME.geo ----
# gmsh writes build/msh/NAME.msh (ASCII; MSH_FORMAT=msh22 works too), then
# build/msh2lce orients, reorders (Hilbert) and writes the .lcem.  The
# converter is an order-only prerequisite: `make -B meshes` forces a redo.
MESHES     = box_small film_coarse film_medium film_paper film_big film_thin2 \
             film_thin2c film_thin2f disk_coarse disk_fine disk_grip4 disk_grip8 disk_grip16
MSH_FORMAT = msh41
meshes: $(MESHES:%=meshes/%.lcem)
meshes/%.lcem: meshes/%.geo | $(BUILD)/msh2lce
	@mkdir -p $(BUILD)/msh
	gmsh -3 -format $(MSH_FORMAT) -v 2 -o $(BUILD)/msh/$*.msh $<
	$(BUILD)/msh2lce $(BUILD)/msh/$*.msh $@
# the included base files: explicit rules (a pattern rule without a recipe
# adds no prerequisite, so `meshes/film_%.lcem: meshes/film_base.geo` did
# nothing)
mesh_of = $(patsubst %,meshes/%.lcem,$(1))
$(call mesh_of,$(filter film_%,$(MESHES))): meshes/film_base.geo
$(call mesh_of,film_thin2c film_thin2f): meshes/film_x2.geo
$(call mesh_of,$(filter disk_grip%,$(MESHES))): meshes/disk_grip_base.geo
$(call mesh_of,$(filter-out disk_grip%,$(filter disk_%,$(MESHES)))): meshes/disk_base.geo
.PHONY: meshes

# ---- hostile input: fuzzing, sanitizers, valgrind (tests/README.md) ----
# make fuzz       libFuzzer harnesses (clang) into build/fuzz/, small
#                 capacities so each input is cheap; run one at a time:
#                 build/fuzz/fuzz_mesh -workers=1 -jobs=1 tests/fuzz/corpus_mesh
# make asan       the test suite with ASan + UBSan in build/asan/, run
# make valgrind   build/vg/lce_test (smaller capacities) under memcheck
FUZZ_CC    ?= clang
FUZZ_CAPS   = -DLCE_MAX_NODES=2048 -DLCE_MAX_TETS=8192 \
              -DLCE_MAX_MSH_ENTRIES=32768 -DLCE_MAX_SAMPLES=64
FUZZ_FLAGS  = -std=c99 -g -O1 -fsanitize=fuzzer,address,undefined \
              -fno-sanitize-recover=undefined $(FUZZ_CAPS) -Iinclude
FUZZERS     = fuzz_mesh fuzz_msh fuzz_scene fuzz_checkpoint fuzz_report
fuzz: $(FUZZERS:%=$(BUILD)/fuzz/%)
$(BUILD)/fuzz/%: tests/fuzz/%.c $(LIB_SRC) $(HDRS)
	@mkdir -p $(BUILD)/fuzz
	$(FUZZ_CC) $(FUZZ_FLAGS) -o $@ $< $(LIB_SRC) -lm

ASAN_FLAGS  = -fsanitize=address,undefined -fno-sanitize-recover=undefined \
              -fno-omit-frame-pointer -g
ASAN_FILTER ?=
asan:
	$(MAKE) --no-print-directory BUILD=$(BUILD)/asan MCMODEL= \
	    MAX_NODES=131072 MAX_TETS=524288 \
	    EXTRA_CFLAGS='$(ASAN_FLAGS)' $(BUILD)/asan/lce_test
	@mkdir -p $(BUILD)/asan/test_tmp
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	LCE_TEST_TMP=$(BUILD)/asan/test_tmp $(BUILD)/asan/lce_test $(ASAN_FILTER)

VG_FILTER ?=
valgrind:
	$(MAKE) --no-print-directory BUILD=$(BUILD)/vg MAX_TETS=65536 \
	    MAX_NODES=16384 $(BUILD)/vg/lce_test
	@mkdir -p $(BUILD)/vg/test_tmp
	LCE_TEST_TMP=$(BUILD)/vg/test_tmp valgrind --tool=memcheck -q \
	    --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible \
	    $(BUILD)/vg/lce_test $(VG_FILTER)
.PHONY: fuzz asan valgrind

# ---- the main job (README): the 90-degree film on the coarse mesh ----
# (--force: re-running `make demo` replaces out/film90_default on purpose)
demo: all
	$(BUILD)/lce run meshes/scenes/film90_default.scene --out out/film90_default --force
.PHONY: demo

# ---- reproduce the paper's experiments: make -j2 paper (issue 5) ----
# Each run is one target, so -j2 runs two side by side (nice'd); then
# `lce report` writes $(PAPER_OUT)/report.md with the paper's numbers beside
# ours.  FIDELITY=paper, the default (issue 23): the paper's own mesh
# film_paper (77 835 tets) for every film run: the rate-independent
# experiments (90/80/70/60 degrees, both volume terms) quasi-statically
# (PAPER_QS), the rate experiment (paper Fig. 5) dynamically at 5, 1 and
# 0.2 m/s (5:1 steps, 1000-5000 x the paper's speeds) whose limit is the
# quasi-static film90_j, a mesh check (film_coarse, film_medium) and the
# locking-free element (element=anp) beside it; the disks and the
# sensitivity runs as at FIDELITY=quick (meshes/scenes/paper/README.md
# gives the measured wall time).  FIDELITY=quick (meshes/scenes/paper/:
# film_coarse at 200 x the paper's speed, one check on film_medium; ~10
# min of processor time), FIDELITY=medium (the quick scenes on
# film_medium, the check on film_paper; not measured) or FIDELITY=full
# (meshes/scenes/*.scene at the paper's 1 and 5 mm/s, dynamically: days).
# A run whose summary.txt exists is not redone (make paper-clean).  A run
# that stops unstable (the SVK collapse, exit 1) is a result, not a build
# failure: its summary says status: unstable.
PAPER_OUT ?= report
FIDELITY  ?= paper
PAPER_MESH =
PAPER_MAIN = film90_fine film90_j disk_j film90_fast_j film60 film70 \
             film80 film90 film90_half film90_fast disk \
             disk_grip4 disk_grip8 disk_grip16
ifeq ($(FIDELITY),full)
PAPER_DIR  = meshes/scenes
PAPER_HALF = speed=5e-4
PAPER_FINE = mesh=meshes/film_big.lcem
else ifeq ($(FIDELITY),medium)
PAPER_DIR  = meshes/scenes/paper
PAPER_MESH = mesh=meshes/film_medium.lcem
PAPER_HALF = speed=0.1 strain_end=0.25
PAPER_FINE = mesh=meshes/film_paper.lcem strain_end=0.2
else ifeq ($(FIDELITY),quick)
PAPER_DIR  = meshes/scenes/paper
PAPER_HALF = speed=0.1 strain_end=0.25
PAPER_FINE = mesh=meshes/film_medium.lcem strain_end=0.2
else ifeq ($(FIDELITY),paper)
PAPER_DIR  = meshes/scenes
# the longest runs first, so that -j2 does not end on one of them alone
PAPER_MAIN = film90_v02 film90_j film90 film80_j film80 film70_j film70 \
             film60_j film60 film90_v1 film90_v5 film90_anp \
             film90_medium film90_coarse disk_j disk \
             disk_grip4 disk_grip8 disk_grip16
PAPER_QS   = solver=fire qs_strain_step=0.005
PAPER_RATE = vol_mode=j strain_end=0.25 images_at=0.085,0.1,0.15 vtk_at=none
PAPER_OVR_film90   = $(PAPER_QS)
PAPER_OVR_film80   = $(PAPER_QS)
PAPER_OVR_film70   = $(PAPER_QS)
PAPER_OVR_film60   = $(PAPER_QS)
PAPER_OVR_film90_j = $(PAPER_QS) vol_mode=j
PAPER_SCN_film80_j = $(PAPER_DIR)/film80.scene
PAPER_OVR_film80_j = $(PAPER_QS) vol_mode=j
PAPER_SCN_film70_j = $(PAPER_DIR)/film70.scene
PAPER_OVR_film70_j = $(PAPER_QS) vol_mode=j
PAPER_SCN_film60_j = $(PAPER_DIR)/film60.scene
PAPER_OVR_film60_j = $(PAPER_QS) vol_mode=j
PAPER_SCN_film90_v02 = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_v02 = speed=0.2 $(PAPER_RATE)
PAPER_SCN_film90_v1  = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_v1  = speed=1 $(PAPER_RATE)
PAPER_SCN_film90_v5  = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_v5  = speed=5 $(PAPER_RATE)
PAPER_SCN_film90_anp = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_anp = $(PAPER_QS) vol_mode=j element=anp
PAPER_SCN_film90_medium = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_medium = $(PAPER_QS) vol_mode=j mesh=meshes/film_medium.lcem
PAPER_SCN_film90_coarse = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_coarse = $(PAPER_QS) vol_mode=j mesh=meshes/film_coarse.lcem
else
$(error FIDELITY=$(FIDELITY): use paper (the default), quick, medium or full)
endif
PAPER_SENS = sens_base sens_S08 sens_eta025 sens_eta2 sens_clamp100 \
             sens_pair sens_off sens_rho4 sens_speed01
PAPER_SCN_film90_j      = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_j      ?= vol_mode=j
PAPER_SCN_film90_fast_j = $(PAPER_DIR)/film90_fast.scene
PAPER_OVR_film90_fast_j = vol_mode=j
PAPER_SCN_disk_j        = $(PAPER_DIR)/disk.scene
PAPER_SCN_disk_grip4    = meshes/scenes/disk_grip4.scene
PAPER_SCN_disk_grip8    = meshes/scenes/disk_grip8.scene
PAPER_SCN_disk_grip16   = meshes/scenes/disk_grip16.scene
PAPER_OVR_disk_j        = vol_mode=j
PAPER_SCN_film90_half   = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_half   = $(PAPER_HALF) images_at=0.09,0.15 vtk_at=none
PAPER_SCN_film90_fine   = $(PAPER_DIR)/film90.scene
PAPER_OVR_film90_fine   = $(PAPER_FINE) images_at=0.09,0.12,0.15 vtk_at=none
PAPER_SENS_SCN          = meshes/scenes/paper/sens.scene
PAPER_OVR_sens_S08      = S=0.8
PAPER_OVR_sens_eta025   = eta=0.25
PAPER_OVR_sens_eta2     = eta=2
PAPER_OVR_sens_clamp100 = clamp_depth=1e-4
PAPER_OVR_sens_pair     = frank_mode=pair
PAPER_OVR_sens_off      = frank_mode=off
PAPER_OVR_sens_rho4     = rho=4000
PAPER_OVR_sens_speed01  = speed=0.1
paper_scene = $(if $(PAPER_SCN_$(1)),$(PAPER_SCN_$(1)),$(if \
              $(filter sens_%,$(1)),$(PAPER_SENS_SCN),$(PAPER_DIR)/$(1).scene))

# Each run's exit status goes to $(PAPER_OUT)/<run>/exit_code (the report
# marks a run without results "failed (exit N)"); after the report, make
# paper fails if a run ended with anything but 0 (ok) or 1 (unstable): a
# usage or I/O error (2, 3) is not a result.  A run with a summary.txt and
# no exit_code (made before the file existed) counts as 0.
paper: paper-runs
	$(BUILD)/lce report $(PAPER_OUT)
	@bad=0; for r in $(PAPER_MAIN) $(PAPER_SENS); do \
	    c=$$(cat $(PAPER_OUT)/$$r/exit_code 2>/dev/null); \
	    [ -n "$$c" ] || { [ -f $(PAPER_OUT)/$$r/summary.txt ] && c=0; }; \
	    case "$$c" in 0|1) ;; *) bad=1; echo "make paper: run $$r" \
	        "failed (exit $${c:-unknown}); see $(PAPER_OUT)/report.md" >&2;; \
	    esac; done; exit $$bad
# After each run, one line: its exit status and wall time, how many of the
# runs have finished, and the time left at the mean wall time of the
# finished runs (summary.txt's wall_time_s) times the runs still to do
# (one after another: less with -j).  POSIX sh arithmetic only.
PAPER_ALL = $(PAPER_MAIN) $(PAPER_SENS)
define paper_progress
n=0; k=0; s=0; m=0; for r in $(PAPER_ALL); do n=$$((n + 1)); \
    [ -f $(PAPER_OUT)/$$r/exit_code ] || continue; k=$$((k + 1)); \
    w=$$(sed -n 's/^wall_time_s: \([0-9]*\)$$/\1/p' \
        $(PAPER_OUT)/$$r/summary.txt 2>/dev/null); \
    [ -n "$$w" ] && { s=$$((s + w)); m=$$((m + 1)); }; done; \
    me=$$(sed -n 's/^wall_time_s: \([0-9]*\)$$/\1/p' \
        $(PAPER_OUT)/$(1)/summary.txt 2>/dev/null); \
    if [ $$m -gt 0 ]; then l=$$((s / m * (n - k))); \
        left=$$(printf '%d:%02d:%02d' $$((l / 3600)) $$((l / 60 % 60)) \
            $$((l % 60))); else left=unknown; fi; \
    echo "make paper: $(1) finished (exit $$rc, $${me:-?} s); $$k of $$n" \
        "runs done, about $$left left"
endef
paper-runs: $(PAPER_MAIN:%=$(PAPER_OUT)/%/summary.txt) \
            $(PAPER_SENS:%=$(PAPER_OUT)/%/summary.txt)
.SECONDEXPANSION:
$(PAPER_OUT)/%/summary.txt: $$(call paper_scene,$$*) | all
	-nice $(BUILD)/lce run $< $(PAPER_OVR_$*) \
	    $(if $(filter disk disk_j disk_grip% sens_% film90_fine,$*),,$(PAPER_MESH)) \
	    --out $(PAPER_OUT)/$* --force --quiet; rc=$$?; \
	    mkdir -p $(PAPER_OUT)/$* && echo $$rc > $(PAPER_OUT)/$*/exit_code; \
	    $(call paper_progress,$*); exit $$rc
paper-clean:
	rm -rf $(PAPER_OUT)
.PHONY: paper paper-runs paper-clean

# Issue 20's stripe study as a job list (tools/stripes_jobs.sh: one
# self-contained command per line, each in its own directory under
# STRIPES_OUT, skipped when its result exists).  make stripes runs the
# reduced list (tools/stripes_core.txt, ~2.8 h on 2 cores: the converged
# setting's width against K, film size and angle on film_s r = 2-4) on
# STRIPES_JOBS workers, make stripes-all the full one (tools/stripes_jobs.txt,
# days here), both with a FAST=1 binary that holds film_s6 at 1.5 mm wide
# (1,166,400 tets, 229,327 nodes, a factor of 50,696,940 blocks: MAX_TETS =
# STRIPES_TETS, MAX_NODES = STRIPES_NODES, CHOL_BLOCKS = STRIPES_CHOL; pages
# a smaller mesh does not touch cost nothing), built in BUILD/stripes; then
# STRIPES_OUT/stripes.md (tools/stripes_table.sh) and the plots.  GNU
# parallel or a Slurm array can run the same lists.  make stripes-jobs
# regenerates the committed lists.
STRIPES_OUT  ?= out/stripes
STRIPES_JOBS ?= 2
STRIPES_CHOL ?= 57034057
STRIPES_TETS ?= 1310720
STRIPES_NODES ?= 327680
STRIPES_LIST ?= tools/stripes_core.txt
stripes:
	$(MAKE) --no-print-directory BUILD=$(BUILD)/stripes FAST=1 CHOL_BLOCKS=$(STRIPES_CHOL) \
	    MAX_TETS=$(STRIPES_TETS) MAX_NODES=$(STRIPES_NODES) \
	    $(BUILD)/stripes/lce $(BUILD)/stripes/msh2lce
	OUT=$(STRIPES_OUT) LCE=$(BUILD)/stripes/lce MSH2LCE=$(BUILD)/stripes/msh2lce \
	    JOBS=$(STRIPES_JOBS) sh tools/stripes_run.sh $(STRIPES_LIST)
stripes-all:
	$(MAKE) --no-print-directory stripes STRIPES_LIST=tools/stripes_jobs.txt
# the study's tables and plots into the docs: STRIPES_OUT/stripes.md as
# tools/stripes_tables.md (headed by the commit and the results' count),
# each plot it drew over its committed copy in tools/
stripes-docs:
	sh tools/stripes_docs.sh $(STRIPES_OUT)
stripes-jobs:
	sh tools/stripes_jobs.sh > tools/stripes_jobs.txt.tmp && \
	    mv tools/stripes_jobs.txt.tmp tools/stripes_jobs.txt
	sh tools/stripes_jobs.sh core > tools/stripes_core.txt.tmp && \
	    mv tools/stripes_core.txt.tmp tools/stripes_core.txt
.PHONY: stripes stripes-all stripes-docs stripes-jobs
