# libadcs: the one build entry for the host, the OBC cross build and the tests.
# `make help` lists the targets.

.DEFAULT_GOAL := all
.SUFFIXES:
.DELETE_ON_ERROR:
.SECONDARY:

BUILD      ?= build
HOST_CC    ?= gcc
CROSS_CC   ?= arm-none-eabi-gcc
QEMU       ?= qemu-system-arm
PYTHON     ?= python3

# ---- flags ------------------------------------------------------------------

WARN := -std=c99 -pedantic -Wall -Wextra -Werror -Wconversion -Wdouble-promotion \
        -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wundef -Wvla
# Flight code: no FMA contraction (host and target round alike), libm does not
# write errno (a hidden global), so sqrt is one instruction on the M7.
FLIGHT   := -ffp-contract=off -fno-math-errno
HOST_OPT := -O2 -g
ASAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
DEPFLAGS  = -MMD -MP
INC      := -Iinc
# tests also see the library's private headers (the IGRF table) and find their data
TEST_INC  = -Itest/support -Itest/target -Isim -Isim/lab -Isrc -I$(BUILD)/lcm -DADCS_TEST_DATA=\"$(CURDIR)/test/data\" \
            -DADCS_SIM_SCENARIOS=\"$(CURDIR)/sim/scenarios\"

CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka 2>/dev/null)
CMOCKA_LIBS   = $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)

M7_ARCH := -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16
M4_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
CROSS_OPT := -Os -ffunction-sections -fdata-sections
# The OBC keeps the IGRF epochs from this year on (a multiple of 5; the model then
# covers OBC_IGRF_FIRST_EPOCH..2030). `make size` shows the table both ways.
OBC_IGRF_FIRST_EPOCH ?= 2020
CROSS_DEFS := -DADCS_IGRF_FIRST_EPOCH=$(OBC_IGRF_FIRST_EPOCH)
CROSS_LD  := -nostartfiles --specs=nano.specs --specs=nosys.specs -T test/target/mps2.ld \
             -Wl,--fatal-warnings

# ---- sources ----------------------------------------------------------------

LIB_SRC     := $(sort $(wildcard src/*.c))
LIB_HDR     := $(sort $(wildcard inc/adcs/*.h))
TEST_SRC    := $(sort $(wildcard test/test_*.c))
TESTS       := $(patsubst test/%.c,%,$(TEST_SRC))
SIM_SRC     := sim/sim_rng.c sim/sim_plant.c sim/sim_sensors.c sim/sim_scenario.c sim/sim_run.c
SUPPORT_SRC := test/support/test_util.c $(SIM_SRC)
TARGET_DIR  := test/target
SELFCHECK_SRC := $(TARGET_DIR)/selfcheck.c $(TARGET_DIR)/replay.c sim/sim_rng.c
REPLAY_DATA   := $(BUILD)/replay_data.c
HOST_PROGS  := adcs-env adcs-bench adcs-sim
# the distributed lab (sim/lab): the LCM messages (sim/lab/types/*.lcm) and lcm-gen's C for them, generated into build/lcm (not committed)
LCM_TYPES   := $(sort $(wildcard sim/lab/types/*.lcm))
LCM_GEN_C   := $(patsubst sim/lab/types/%.lcm,$(BUILD)/lcm/adcs_%.c,$(LCM_TYPES))
LCM_GEN_H   := $(LCM_GEN_C:.c=.h)
LCM_CFLAGS   = $(shell pkg-config --cflags lcm 2>/dev/null)
LCM_LIBS     = $(shell pkg-config --libs lcm 2>/dev/null || echo -llcm) -lsodium
# the lab's glue: conversions, the link's security, the table and OBC nodes
LCM_SIM_SRC := sim/lab/sim_lcm.c sim/lab/sim_link.c sim/lab/sim_node.c
LCM_TESTS   := test_sim_lcm test_sim_node
LCM_PROGS   := adcs-table adcs-obc adcs-ground adcs-log2csv

# ---- host build: build/lib/libadcs.a, build/bin/*, build/test/* --------------

define host_variant
# $(1) output root, $(2) extra compile and link flags
$(1)/obj/%.o: %.c
	@mkdir -p $$(@D)
	$$(HOST_CC) $$(WARN) $$(FLIGHT) $$(HOST_OPT) $(2) $$(DEPFLAGS) $$(INC) $$(TEST_INC) $$(CMOCKA_CFLAGS) -c $$< -o $$@

$(1)/lib/libadcs.a: $$(LIB_SRC:%.c=$(1)/obj/%.o)
	@mkdir -p $$(@D)
	rm -f $$@ && ar rcs $$@ $$^

$(1)/test/test_%: $(1)/obj/test/test_%.o $$(SUPPORT_SRC:%.c=$(1)/obj/%.o) $(1)/lib/libadcs.a
	@mkdir -p $$(@D)
	$$(HOST_CC) $(2) $$^ $$(CMOCKA_LIBS) -lm -o $$@

# lcm-gen's C is not warning-clean under the project's flags: its own, relaxed ones
$(1)/obj/$(BUILD)/lcm/%.o: $(BUILD)/lcm/%.c $(BUILD)/lcm/%.h
	@mkdir -p $$(@D)
	$$(HOST_CC) -std=gnu99 -O2 -g $(2) $$(LCM_CFLAGS) -I$(BUILD)/lcm -c $$< -o $$@

$$(LCM_SIM_SRC:%.c=$(1)/obj/%.o) $$(LCM_TESTS:%=$(1)/obj/test/%.o) \
$$(LCM_PROGS:adcs-%=$(1)/obj/sim/lab/adcs_%.o): | $$(LCM_GEN_H)

$$(LCM_TESTS:%=$(1)/test/%): $(1)/test/test_%: $(1)/obj/test/test_%.o $$(SUPPORT_SRC:%.c=$(1)/obj/%.o) \
                        $$(LCM_SIM_SRC:%.c=$(1)/obj/%.o) $$(LCM_GEN_C:%.c=$(1)/obj/%.o) $(1)/lib/libadcs.a
	@mkdir -p $$(@D)
	$$(HOST_CC) $(2) $$^ $$(CMOCKA_LIBS) $$(LCM_LIBS) -lm -o $$@

# the PIL protocol's test links the protocol and its generated field tables
$(1)/test/test_pil_frame: $(1)/obj/doc/examples/pil_frame.o $(1)/obj/$(BUILD)/pil_fields.o
$(1)/obj/test/test_pil_frame.o $(1)/obj/doc/examples/pil_frame.o $(1)/obj/$(BUILD)/pil_fields.o: TEST_INC += -Idoc/examples

$(1)/test/selfcheck: $(1)/obj/$(TARGET_DIR)/main_host.o $$(SELFCHECK_SRC:%.c=$(1)/obj/%.o) \
                     $(1)/obj/$(BUILD)/replay_data.o $(1)/lib/libadcs.a
	@mkdir -p $$(@D)
	$$(HOST_CC) $(2) $$^ -lm -o $$@

$(1)/test/make_replay: $(1)/obj/$(TARGET_DIR)/make_replay.o $(1)/obj/$(TARGET_DIR)/replay.o \
                       $$(SIM_SRC:%.c=$(1)/obj/%.o) $(1)/lib/libadcs.a
	@mkdir -p $$(@D)
	$$(HOST_CC) $(2) $$^ -lm -o $$@
endef

$(BUILD)/lcm/adcs_%.c $(BUILD)/lcm/adcs_%.h: sim/lab/types/%.lcm
	@mkdir -p $(@D)
	lcm-gen -c --c-cpath $(BUILD)/lcm --c-hpath $(BUILD)/lcm $<

# the recorded adcs_step sequence of the target-equivalence check (generated, not committed)
$(REPLAY_DATA): $(BUILD)/test/make_replay
	$(BUILD)/test/make_replay $@

$(eval $(call host_variant,$(BUILD),))

# host programs: build/bin/adcs-NAME from tools/adcs_NAME.c
$(BUILD)/bin/adcs-%: $(BUILD)/obj/tools/adcs_%.o $(BUILD)/lib/libadcs.a
	@mkdir -p $(@D)
	$(HOST_CC) $^ -lm -o $@
# the host example of doc/examples (built so that it cannot rot)
$(BUILD)/bin/example-replay-csv: $(BUILD)/obj/doc/examples/replay_csv.o $(BUILD)/lib/libadcs.a
	@mkdir -p $(@D)
	$(HOST_CC) $^ -lm -o $@

# adcs-env reads its rows with the simulator's line reader (sim_read_line)
$(BUILD)/bin/adcs-env: $(BUILD)/obj/tools/adcs_env.o $(SIM_SRC:%.c=$(BUILD)/obj/%.o) $(BUILD)/lib/libadcs.a
	@mkdir -p $(@D)
	$(HOST_CC) $^ -lm -o $@
# the simulator: build/bin/adcs-sim
$(BUILD)/bin/adcs-sim: $(BUILD)/obj/sim/adcs_sim.o $(SIM_SRC:%.c=$(BUILD)/obj/%.o) $(BUILD)/lib/libadcs.a
	@mkdir -p $(@D)
	$(HOST_CC) $^ -lm -o $@
# the lab's programs: build/bin/adcs-table, adcs-obc, adcs-ground, adcs-log2csv from sim/lab/adcs_NAME.c
LCM_PROG_OBJ = $(BUILD)/obj/sim/lab/$(subst -,_,$(1)).o
$(foreach p,$(LCM_PROGS),$(eval $(BUILD)/bin/$(p): $(call LCM_PROG_OBJ,$(p)) $(SIM_SRC:%.c=$(BUILD)/obj/%.o) \
    $(LCM_SIM_SRC:%.c=$(BUILD)/obj/%.o) $(LCM_GEN_C:%.c=$(BUILD)/obj/%.o) $(BUILD)/lib/libadcs.a))
$(LCM_PROGS:%=$(BUILD)/bin/%):
	@mkdir -p $(@D)
	$(HOST_CC) $^ $(LCM_LIBS) -lm -o $@
# adcs-ground serve: the browser ground station (libmicrohttpd; the page embedded from sim/lab/ground_page.html)
MHD_LIBS = $(shell pkg-config --libs libmicrohttpd 2>/dev/null || echo -lmicrohttpd) -pthread
$(BUILD)/ground_page.c: sim/lab/ground_page.html tools/embed_text.py
	@mkdir -p $(@D)
	$(PYTHON) tools/embed_text.py $< $@ GROUND_PAGE_HTML
$(BUILD)/obj/sim/lab/ground_serve.o: | $(LCM_GEN_H)
$(BUILD)/bin/adcs-ground: $(BUILD)/obj/sim/lab/ground_serve.o $(BUILD)/obj/$(BUILD)/ground_page.o
$(BUILD)/bin/adcs-ground: LCM_LIBS += $(MHD_LIBS)
# processor in the loop: build/bin/adcs-pil (sim/pil) flies the simulated table with the M7 image
# build/m7/pil.elf (doc/examples/obc_main.c over the UART HAL hal_mps2_uart.c) under QEMU
# (the protocol's field tables, build/pil_fields.c, written from the public headers by tools/pil_fields.py)
PIL_SRC := doc/examples/pil_frame.c $(BUILD)/pil_fields.c
$(BUILD)/pil_fields.c: tools/pil_fields.py $(LIB_HDR)
	@mkdir -p $(@D)
	$(PYTHON) tools/pil_fields.py $@ $(LIB_HDR)
$(BUILD)/obj/sim/pil/adcs_pil.o: TEST_INC += -Idoc/examples -DADCS_PIL_IMAGE=\"$(CURDIR)/$(BUILD)/m7/pil.elf\"
$(BUILD)/bin/adcs-pil: $(BUILD)/obj/sim/pil/adcs_pil.o $(PIL_SRC:%.c=$(BUILD)/obj/%.o) $(SIM_SRC:%.c=$(BUILD)/obj/%.o) \
                       $(BUILD)/lib/libadcs.a
	@mkdir -p $(@D)
	$(HOST_CC) $^ -lm -o $@
$(eval $(call host_variant,$(BUILD)/asan,$(ASAN)))
# the coverage build (make coverage): -O0, so that a line and a branch are the source's
$(eval $(call host_variant,$(BUILD)/cov,--coverage -O0))

HOST_TESTS := $(TESTS:%=$(BUILD)/test/%)
ASAN_TESTS := $(TESTS:%=$(BUILD)/asan/test/%)

.PHONY: all lib tests asan-tests
all: $(BUILD)/lib/libadcs.a $(HOST_PROGS:%=$(BUILD)/bin/%) $(LCM_PROGS:%=$(BUILD)/bin/%) $(HOST_TESTS) \
     $(BUILD)/bin/adcs-pil \
     $(BUILD)/test/selfcheck \
     $(BUILD)/bin/example-replay-csv
lib: $(BUILD)/lib/libadcs.a
tests: $(HOST_TESTS) $(BUILD)/test/selfcheck
asan-tests: $(ASAN_TESTS)

# ---- OBC cross build: build/m7, build/m4 --------------------------------------

define cross_variant
# $(1) target name (m7, m4), $(2) architecture flags
$(BUILD)/$(1)/obj/%.o: %.c
	@mkdir -p $$(@D)
	$$(CROSS_CC) $(2) $$(CROSS_OPT) $$(WARN) $$(FLIGHT) $$(CROSS_DEFS) $$(DEPFLAGS) $$(INC) -Isrc \
	    -Itest/support -Itest/target -Isim -Isim/lab -fstack-usage -fcallgraph-info=su -c $$< -o $$@

# the whole IGRF table (1900-2030), only to show its size beside the configured one
$(BUILD)/$(1)/igrf_table_full.o: src/adcs_igrf_table.c src/adcs_igrf_table.h
	@mkdir -p $$(@D)
	$$(CROSS_CC) $(2) $$(CROSS_OPT) $$(WARN) $$(INC) -Isrc -c $$< -o $$@

$(BUILD)/$(1)/lib/libadcs.a: $$(LIB_SRC:%.c=$(BUILD)/$(1)/obj/%.o)
	@mkdir -p $$(@D)
	rm -f $$@ && arm-none-eabi-ar rcs $$@ $$^

# the whole library, kept whole: a missing symbol fails here
$(BUILD)/$(1)/obc.elf: $(BUILD)/$(1)/obj/$(TARGET_DIR)/startup.o $(BUILD)/$(1)/obj/$(TARGET_DIR)/obc_main.o $(BUILD)/$(1)/lib/libadcs.a $(TARGET_DIR)/mps2.ld
	$$(CROSS_CC) $(2) $$(CROSS_LD) $$(filter %.o,$$^) -Wl,--whole-archive $(BUILD)/$(1)/lib/libadcs.a \
	    -Wl,--no-whole-archive -lm -Wl,-Map=$$@.map -o $$@

# the example OBC loop of doc/examples with its stub HAL, linked against the archive
$(BUILD)/$(1)/example_obc.elf: $$(addprefix $(BUILD)/$(1)/obj/,$(TARGET_DIR)/startup.o doc/examples/obc_main.o \
                               doc/examples/hal_stub.o) $(BUILD)/$(1)/lib/libadcs.a $(TARGET_DIR)/mps2.ld
	$$(CROSS_CC) $(2) $$(CROSS_LD) -Wl,--gc-sections $$(filter-out %.ld,$$^) -lm -o $$@

# the same loop over the UART HAL of the emulated board: the image adcs-pil flies
$(BUILD)/$(1)/obj/$(BUILD)/pil_fields.o: INC += -Idoc/examples
$(BUILD)/$(1)/pil.elf: $$(addprefix $(BUILD)/$(1)/obj/,$(TARGET_DIR)/startup.o $(TARGET_DIR)/semihost.o \
                       doc/examples/obc_main.o doc/examples/hal_mps2_uart.o doc/examples/pil_frame.o \
                       $(BUILD)/pil_fields.o) \
                       $(BUILD)/$(1)/lib/libadcs.a $(TARGET_DIR)/mps2.ld
	$$(CROSS_CC) $(2) $$(CROSS_LD) -Wl,--gc-sections $$(filter-out %.ld,$$^) -lm -o $$@

$(BUILD)/$(1)/selfcheck.elf: $$(addprefix $(BUILD)/$(1)/obj/$(TARGET_DIR)/,startup.o semihost.o main_target.o) \
                             $$(SELFCHECK_SRC:%.c=$(BUILD)/$(1)/obj/%.o) $(BUILD)/$(1)/obj/$(BUILD)/replay_data.o \
                             $(BUILD)/$(1)/lib/libadcs.a $(TARGET_DIR)/mps2.ld
	$$(CROSS_CC) $(2) $$(CROSS_LD) -Wl,--gc-sections $$(filter-out %.ld,$$^) -lm -o $$@
endef

$(eval $(call cross_variant,m7,$(M7_ARCH)))
$(eval $(call cross_variant,m4,$(M4_ARCH)))

CROSS_OUT := $(foreach t,m7 m4,$(BUILD)/$(t)/lib/libadcs.a $(BUILD)/$(t)/obc.elf \
                $(BUILD)/$(t)/selfcheck.elf $(BUILD)/$(t)/igrf_table_full.o $(BUILD)/$(t)/example_obc.elf) \
             $(BUILD)/m7/pil.elf

.PHONY: cross
cross: $(CROSS_OUT)

# ---- fuzzing (clang-14 libFuzzer) -----------------------------------------------

FUZZ_CC      ?= clang-14
FUZZ_SECONDS ?= 60
# the doc whose fuzzing table a run without a finding rewrites with its counts (empty: none; the gate's)
FUZZ_DOC     ?= doc/reliability.md
FUZZERS      := $(patsubst test/fuzz/%.c,%,$(sort $(wildcard test/fuzz/fuzz_*.c)))
FUZZ_FLAGS   := -std=c99 -g -O1 -ffp-contract=off -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
# the configuration harness writes raw bytes over the struct, bools included: a bool that is
# neither 0 nor 1 is the harness's doing, not the library's
FUZZ_EXTRA_fuzz_config := -fno-sanitize=bool
# the adcs-env harness compiles the program itself in, as C (its POSIX define included)
FUZZ_EXTRA_fuzz_env_row := -std=gnu99

$(BUILD)/fuzz/%: test/fuzz/%.c test/fuzz/fuzz_util.h $(LIB_SRC) $(SIM_SRC) $(LIB_HDR)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) $(FUZZ_EXTRA_$*) $(INC) -Isrc -Isim -Isim/lab -Itest/fuzz $< $(LIB_SRC) $(SIM_SRC) $(FUZZ_LIBS_$*) -lm -o $@
$(BUILD)/fuzz/fuzz_env_row: tools/adcs_env.c
# the LCM harnesses: the nodes, the link and lcm-gen's C, linked with LCM and libsodium
FUZZ_EXTRA_fuzz_lcm = -std=gnu99 -I$(BUILD)/lcm $(LCM_CFLAGS)
FUZZ_LIBS_fuzz_lcm = $(LCM_SIM_SRC) $(LCM_GEN_C) $(LCM_LIBS)
$(BUILD)/fuzz/fuzz_lcm: $(LCM_SIM_SRC) $(LCM_GEN_C) $(LCM_GEN_H)
FUZZ_EXTRA_fuzz_link_seq = $(FUZZ_EXTRA_fuzz_lcm)
FUZZ_LIBS_fuzz_link_seq = $(FUZZ_LIBS_fuzz_lcm)
$(BUILD)/fuzz/fuzz_link_seq: $(LCM_SIM_SRC) $(LCM_GEN_C) $(LCM_GEN_H)

# ---- coverage (gcovr) -----------------------------------------------------------

# the flight library's line and branch coverage under the host tests (those of the flight library
# and the simulator's: the LCM nodes and the soak add nothing of src/ that these do not reach)
COV_TESTS := $(filter-out $(LCM_TESTS) test_sim_soak,$(TESTS))
.PHONY: coverage
coverage: $(COV_TESTS:%=$(BUILD)/cov/test/%)
	@sh tools/coverage.sh $(BUILD) $(COV_TESTS)

.PHONY: soak
# the soak for a full simulated day (make test runs an hour of it)
soak: $(BUILD)/test/test_sim_soak
	ADCS_SOAK_S=86400 $(BUILD)/test/test_sim_soak 2>&1

.PHONY: fuzz
# every harness for FUZZ_SECONDS each; non-zero on any finding
fuzz: $(FUZZERS:%=$(BUILD)/fuzz/%)
	@tools/fuzz.sh $(BUILD) $(FUZZ_SECONDS) $(FUZZ_DOC)

# ---- install, API reference ---------------------------------------------------

VERSION ?= $(shell sed -n 's/^\#define ADCS_VERSION "\(.*\)"/\1/p' inc/adcs/adcs.h)
PREFIX  ?= /usr/local
DESTDIR ?=
INSTALL_ROOT := $(DESTDIR)$(PREFIX)
INSTALL_BINS := adcs-sim adcs-env $(LCM_PROGS)
# everything `make install` writes, relative to the prefix; `make uninstall` removes exactly these
SCENARIOS := $(sort $(wildcard sim/scenarios/*.scn))
INSTALLED := $(LIB_HDR:inc/%=include/%) lib/libadcs.a lib/arm-none-eabi/cortex-m7/libadcs.a \
             lib/arm-none-eabi/cortex-m4f/libadcs.a lib/pkgconfig/adcs.pc $(INSTALL_BINS:%=bin/%) \
             $(SCENARIOS:sim/%=share/adcs/%) share/adcs/plot_sim.sh share/adcs/hil-run
# the directories it creates, deepest first: uninstall removes those left empty
INSTALLED_DIRS := include/adcs include lib/arm-none-eabi/cortex-m7 lib/arm-none-eabi/cortex-m4f lib/arm-none-eabi \
                  lib/pkgconfig lib bin share/adcs/scenarios share/adcs share

.PHONY: install uninstall doc
install: $(BUILD)/lib/libadcs.a $(INSTALL_BINS:%=$(BUILD)/bin/%) $(BUILD)/m7/lib/libadcs.a $(BUILD)/m4/lib/libadcs.a
	install -d $(INSTALL_ROOT)/include/adcs $(INSTALL_ROOT)/lib/pkgconfig $(INSTALL_ROOT)/bin \
	    $(INSTALL_ROOT)/lib/arm-none-eabi/cortex-m7 $(INSTALL_ROOT)/lib/arm-none-eabi/cortex-m4f
	install -m 644 $(LIB_HDR) $(INSTALL_ROOT)/include/adcs/
	install -m 644 $(BUILD)/lib/libadcs.a $(INSTALL_ROOT)/lib/libadcs.a
	install -m 644 $(BUILD)/m7/lib/libadcs.a $(INSTALL_ROOT)/lib/arm-none-eabi/cortex-m7/libadcs.a
	install -m 644 $(BUILD)/m4/lib/libadcs.a $(INSTALL_ROOT)/lib/arm-none-eabi/cortex-m4f/libadcs.a
	install -m 755 $(INSTALL_BINS:%=$(BUILD)/bin/%) $(INSTALL_ROOT)/bin/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' tools/adcs.pc.in > $(INSTALL_ROOT)/lib/pkgconfig/adcs.pc
	install -d $(INSTALL_ROOT)/share/adcs/scenarios
	install -m 644 $(SCENARIOS) $(INSTALL_ROOT)/share/adcs/scenarios/
	install -m 755 tools/plot_sim.sh sim/lab/hil-run $(INSTALL_ROOT)/share/adcs/

uninstall:
	rm -f $(addprefix $(INSTALL_ROOT)/,$(INSTALLED))
	for d in $(INSTALLED_DIRS); do rmdir $(INSTALL_ROOT)/$$d 2>/dev/null || true; done

# the API reference from the public headers, build/doc/html; any warning fails
doc:
	@mkdir -p $(BUILD)/doc
	doxygen doc/Doxyfile

# the mutation gate: each mutant of test/mutants/mutants.txt planted alone, its tests must fail
# (make test runs the "fast" set)
.PHONY: mutate mutate-fast
mutate:
	@sh tools/mutate.sh $(BUILD) full
mutate-fast:
	@sh tools/mutate.sh $(BUILD) fast

# every path into the tree that the docs and the source comments name, and every relative link, exists
.PHONY: links docs docs-check figures figures-check variants
links:
	@$(PYTHON) tools/check_links.py

# the docs' generated parts (doc/scenarios.md's key table), rewritten from the programs; docs-check fails
# when one is stale
docs: $(BUILD)/bin/adcs-sim
	@sh tools/gen_docs.sh $(BUILD)
docs-check: $(BUILD)/bin/adcs-sim
	@sh tools/gen_docs.sh $(BUILD) --check
# the figures the docs quote (test/doc_figures.txt) against the commands that produce them: figures-check
# (make test) every one but the 1,000-run campaigns', figures all (about 20 minutes on 2 cores)
figures-check: $(BUILD)/bin/adcs-sim $(BUILD)/bin/adcs-env $(BUILD)/bin/adcs-pil $(BUILD)/m7/pil.elf
	@$(PYTHON) tools/doc_figures.py $(BUILD) test/doc_figures.txt
figures: $(BUILD)/bin/adcs-sim $(BUILD)/bin/adcs-env $(BUILD)/bin/adcs-pil $(BUILD)/m7/pil.elf
	@$(PYTHON) tools/doc_figures.py $(BUILD) test/doc_figures.txt --all --list
# the maneuver at random sites, dates and targets that no scenario file holds (doc/validation.md,
# "Random variants"); VARIANTS="N SEED" (300 1)
VARIANTS ?= 300 1
variants: $(BUILD)/bin/adcs-sim $(BUILD)/bin/adcs-env
	@$(PYTHON) tools/variants.py $(BUILD) $(VARIANTS)

# ---- reports ------------------------------------------------------------------

.PHONY: bench bench-check size sim pil
# processor in the loop, the whole maneuver and faults runs (make test runs shortened ones)
pil: $(BUILD)/bin/adcs-pil $(BUILD)/bin/adcs-sim $(BUILD)/m7/pil.elf
	@sh test/cli/pil.sh $(BUILD) full
# instructions per call (callgrind, deterministic) and ns per call (this machine),
# and the simulator's speed over a simulated hour
# (glibc's libm and string functions pinned to their baseline x86-64 code, so that an instruction count
# is the same on every x86-64 machine: its FMA and AVX variants take other paths); bench-check (make
# test) measures the deterministic figures again and fails when doc/performance.md or the README differs
BENCH_ENV := GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX,-AVX2,-FMA,-FMA4,-AVX512F,-AVX512VL,-AVX512BW,-AVX512DQ,-ERMS,-FSRM,-BMI1,-BMI2,-LZCNT,-MOVBE,-SSE4_1,-SSE4_2,-SSSE3,-POPCNT,-AVX_Fast_Unaligned_Load,-Fast_Unaligned_Load,-Fast_Unaligned_Copy
bench: $(BUILD)/bin/adcs-bench $(BUILD)/bin/adcs-sim $(LCM_PROGS:%=$(BUILD)/bin/%) cross
	@mkdir -p $(BUILD)/bench
	@$(BENCH_ENV) $(BUILD)/bin/adcs-bench | tee $(BUILD)/bench/bench.log
	@$(BENCH_ENV) tools/cycle_breakdown.sh $(BUILD) | tee -a $(BUILD)/bench/bench.log
	@$(BENCH_ENV) tools/sim_bench.sh $(BUILD) | tee $(BUILD)/bench/sim.log
	@tools/lcm_bench.sh $(BUILD) | tee $(BUILD)/bench/lcm.log
	@$(MAKE) -s size > $(BUILD)/bench/size.log
	@$(PYTHON) tools/perf_report.py $(BUILD)/bench/bench.log $(BUILD)/bench/sim.log $(BUILD)/bench/size.log \
	    $(BUILD)/bench/lcm.log doc/performance.md README.md
bench-check: $(BUILD)/bin/adcs-bench $(BUILD)/bin/adcs-sim cross
	@mkdir -p $(BUILD)/bench-check
	@$(BENCH_ENV) $(BUILD)/bin/adcs-bench --instructions > $(BUILD)/bench-check/bench.log
	@$(BENCH_ENV) tools/cycle_breakdown.sh $(BUILD) >> $(BUILD)/bench-check/bench.log
	@$(BENCH_ENV) tools/sim_bench.sh $(BUILD) --instructions > $(BUILD)/bench-check/sim.log
	@$(MAKE) -s size > $(BUILD)/bench-check/size.log
	@$(PYTHON) tools/perf_report.py --check $(BUILD)/bench-check/bench.log $(BUILD)/bench-check/sim.log \
	    $(BUILD)/bench-check/size.log doc/performance.md README.md

# the simulator's scenario suite: CSV logs, summaries, plots and a table under out/
# (what is missing installed first; then every program the README uses after make sim, then the scenarios)
sim:
	@sh tools/deps.sh
	@$(MAKE) -s $(HOST_PROGS:%=$(BUILD)/bin/%) $(LCM_PROGS:%=$(BUILD)/bin/%)
	@tools/sim_suite.sh $(BUILD) out

# the worst-case stack budgets met so far (doc/performance.md): make size fails above them
STACK_BUDGETS = --stack-budget adcs_init=2048

size: cross
	@$(PYTHON) tools/size_report.py --target M7 --build $(BUILD)/m7 --cc "$(CROSS_CC) $(M7_ARCH) $(CROSS_OPT) $(CROSS_DEFS) $(INC)" --headers inc/adcs $(STACK_BUDGETS)
	@$(PYTHON) tools/size_report.py --target M4 --build $(BUILD)/m4 --cc "$(CROSS_CC) $(M4_ARCH) $(CROSS_OPT) $(CROSS_DEFS) $(INC)" --headers inc/adcs $(STACK_BUDGETS)

# ---- checks -------------------------------------------------------------------

# Frama-C's EVA over adcs_init and adcs_step (doc/proof.md): fails on an alarm test/proof/alarms.txt lacks
.PHONY: proof
proof:
	@sh tools/deps.sh
	@PROOF_DEFS="$(CROSS_DEFS)" $(PYTHON) tools/proof.py $(BUILD)

.PHONY: deps symcheck lint cppcheck tidy target-test test igrf-table igrf-check
deps:
	@sh tools/deps.sh

symcheck: $(BUILD)/lib/libadcs.a
	@sh tools/symcheck.sh $<

# the IGRF coefficient table: generated from tools/igrf/igrf14coeffs.txt, committed
IGRF_GEN := $(PYTHON) tools/igrf/gen_igrf_table.py tools/igrf/igrf14coeffs.txt
igrf-table:
	$(IGRF_GEN) src
igrf-check:
	@mkdir -p $(BUILD)/igrf && $(IGRF_GEN) $(BUILD)/igrf
	@diff -u src/adcs_igrf_table.h $(BUILD)/igrf/adcs_igrf_table.h
	@diff -u src/adcs_igrf_table.c $(BUILD)/igrf/adcs_igrf_table.c
	@echo "igrf-check: src/adcs_igrf_table.[ch] are what the generator writes"

# every finding goes to build/cppcheck/findings.txt; tools/misra_filter.py lets through only
# the recorded deviations' exact shapes (doc/misra.md) and fails on anything else
CPPCHECK_FLAGS := --std=c99 --language=c --enable=warning,style,performance,portability \
    --inline-suppr --quiet --suppress=missingIncludeSystem \
    --addon=tools/misra.json --platform=unix64 -Iinc \
    --template='{file}:{line}:{column}: {severity}: {message} [{id}]'
# the build directory's cached analysis is dropped first: after a header changes, cppcheck's cache of
# the whole-program (CTU) information reported declarations that no longer exist (MISRA 8.5)
cppcheck:
	@rm -rf $(BUILD)/cppcheck && mkdir -p $(BUILD)/cppcheck
	cppcheck $(CPPCHECK_FLAGS) --cppcheck-build-dir=$(BUILD)/cppcheck $(LIB_SRC) 2> $(BUILD)/cppcheck/findings.txt
	@$(PYTHON) tools/misra_filter.py --api inc/adcs $(BUILD)/cppcheck/findings.txt

tidy:
	clang-tidy-14 --quiet $(LIB_SRC) -- -std=c99 $(INC)

lint: cppcheck tidy

target-test: cross $(BUILD)/test/selfcheck
	@sh tools/target-test.sh $(BUILD) "$(QEMU)" "$(PYTHON)"

test:
	@sh tools/deps.sh
	@sh tools/gate.sh

# ---- housekeeping ------------------------------------------------------------

.PHONY: clean help
clean:
	rm -rf $(BUILD) out

help:
	@echo "make             build build/lib/libadcs.a, the host programs and the host tests"
	@echo "make test        the gate: installs what is missing (tools/deps.sh), then unit tests,"
	@echo "                 sanitizers, static analysis, cross build and target tests under QEMU;"
	@echo "                 ends with 'N passed, M failed'"
	@echo "make cross       the OBC build for Cortex-M7 (build/m7) and Cortex-M4F (build/m4)"
	@echo "make size        flash, RAM, struct sizes and worst-case stack per entry point, per target"
	@echo "make sim         run every scenario in sim/scenarios: CSV logs, summaries, PNG plots"
	@echo "                 and a summary table under out/ (build/bin/adcs-sim --help)"
	@echo "make bench       instructions (callgrind) and ns per call of the hot functions, the"
	@echo "                 simulator's speed (a simulated hour of the maneuver), the LCM lockstep"
	@echo "                 round trip (in a private network namespace), and the summary"
	@echo "                 table of doc/performance.md rewritten with every figure, and where one"
	@echo "                 estimator cycle of adcs_step goes, file by file (tools/cycle_breakdown.sh)"
	@echo "make pil         the M7 OBC image in the loop under QEMU (adcs-pil), the whole maneuver and"
	@echo "                 faults runs against the in-process ones (make test runs shortened ones)"
	@echo "make bench-check the deterministic figures (instructions, bytes) measured again and compared"
	@echo "                 with doc/performance.md's table and the README's sentences (in make test)"
	@echo "make lint        cppcheck with the MISRA C:2012 addon, and clang-tidy-14"
	@echo "make coverage    the flight library's line and branch coverage under the host tests (gcovr):"
	@echo "                 build/cov/coverage.txt, per file; fails below the floors in tools/coverage.sh"
	@echo "make target-test run the self-checks on QEMU (mps2-an500, mps2-an386) and compare with the host"
	@echo "make igrf-table  regenerate src/adcs_igrf_table.[ch] from tools/igrf/igrf14coeffs.txt"
	@echo "make install     headers, libadcs.a (host, and the M7/M4F archives under lib/arm-none-eabi/),"
	@echo "                 the programs (adcs-sim, adcs-env, the LCM nodes) and adcs.pc into PREFIX"
	@echo "                 (/usr/local) under DESTDIR"
	@echo "make uninstall   remove exactly what make install wrote"
	@echo "make doc         the API reference (doxygen) in build/doc/html; warnings are errors"
	@echo "make links       every path the docs and source comments name, and every relative link, exists"
	@echo "make proof       Frama-C EVA over adcs_init and adcs_step for every input (doc/proof.md); fails"
	@echo "                 on an alarm that test/proof/alarms.txt does not list, or one it lists and is gone"
	@echo "make mutate      every mutant of test/mutants/mutants.txt must be killed by its tests (mutate-fast: the gate's set)"
	@echo "make variants    the maneuver at 300 random sites, dates and targets with each estimator; failed"
	@echo "                 runs and the pass counts (VARIANTS=\"N SEED\", default 300 1)"
	@echo "make figures     every figure the docs quote (test/doc_figures.txt) measured again by its"
	@echo "                 command, the 1,000-run campaigns included; make figures-check: the rest"
	@echo "make docs        rewrite the docs' generated parts (doc/scenarios.md's keys); make docs-check: stale?"
	@echo "make soak        the soak test for 24 simulated hours (make test runs one hour)"
	@echo "make fuzz        each libFuzzer harness (test/fuzz) for FUZZ_SECONDS (60); fails on a finding,"
	@echo "                 else writes the counts into doc/reliability.md's table (FUZZ_DOC=: not)"
	@echo "make clean       remove build/ and out/"

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
