# lint.mk - static analysis of the core (issue 6).
#
#   make lint            the three gated analysers over the core (src/*.c with
#                        include/, the detectors included), each in double and
#                        in float (-DVVS_USE_FLOAT); fails on any finding:
#                          cppcheck 2.10  warning,style,performance,portability
#                                         (float as a 32-bit target, unix32)
#                          clang-tidy 14  the checks of .clang-tidy
#                          gcc -fanalyzer every core file, the build's
#                                         warnings, -Werror
#                        then cppcheck's MISRA C:2012 addon as information
#                        only (never fails): findings per rule in
#                        build/lint/misra-summary.txt
#   make lint-cppcheck | lint-tidy | lint-analyzer | lint-misra   one of them
#
# help: make lint      static analysis of the core (cppcheck, clang-tidy, gcc -fanalyzer; double+float), MISRA report
#
# Installs cppcheck and clang-tidy when missing (deps-lint, apt-get as
# deps-test does).  Results go to build/lint/ (LINT_DIR): one stamp per
# analysed file and precision, so a second run only redoes what changed;
# `make -j2 lint` runs the parts side by side.
#
# Suppressions, narrowest first: in the source (`cppcheck-suppress id`,
# NOLINT(check), a gcc diagnostic pragma), each with a comment saying why;
# for files that cannot carry one, tests/lint/cppcheck.supp (id:file).
LINT_DIR ?= build/lint
LINT_REALS := double float
# MISRA in double only by default: the float run gives the same findings
# (1987 in both, same rules, measured) for another 40 s of CPU
LINT_MISRA_REALS ?= double
LINT_CPPCHECK ?= cppcheck
LINT_TIDY ?= clang-tidy
LINT_GCC ?= gcc
VVS_PKGS_lint := cppcheck clang-tidy python3 gcc
LINT_SRC := $(patsubst ./%,%,$(VVS_CORE_SRC))
LINT_HDR := $(sort $(wildcard include/*.h include/vvs/*.h src/*.h))
LINT_SUPP := tests/lint/cppcheck.supp
LINT_MK := mk/lint.mk

# Pending: findings in files that were being edited elsewhere when lint
# landed (the solver split: solver.c, pose_engine.c,
# accumulate_pose.c), waived here per file and check until their fixes are
# applied (issue 6 hand-off); delete each entry with its fix.  The cppcheck
# ones are the "pending" block of tests/lint/cppcheck.supp.
#   LINT_TIDY_PENDING_<file stem> := checks turned off for that file
#   LINT_ANALYZER_PENDING_<file stem> := gcc flags added for that file

comma := ,
space := $(subst ,, )

# per precision: the defines of vvs.mk, and cppcheck's platform
LINT_DEFS_double :=
LINT_DEFS_float := -DVVS_USE_FLOAT
LINT_PLATFORM_double := native
LINT_PLATFORM_float := unix32

# gcc: the build's warnings, always as errors
LINT_WARN := $(filter-out -Werror,$(WARN)) -Werror
LINT_GCC_FLAGS := -std=c99 -O2 -fanalyzer -ffp-contract=off -fno-math-errno $(LINT_WARN)
# cppcheck: -D__STDC_VERSION__ makes it check that one configuration (as
# compiled) rather than every #ifdef combination
LINT_CPPCHECK_FLAGS := --std=c99 --language=c -Iinclude -D__STDC_VERSION__=199901L \
  -UVVS_CONFIG_FILE -U__cplusplus --inline-suppr --suppressions-list=$(LINT_SUPP) \
  --template='{file}:{line}:{column}: {severity}: {message} [{id}]' -q
LINT_GATE_FLAGS := --enable=warning,style,performance,portability --error-exitcode=1
LINT_TIDY_FLAGS := --quiet --config-file=.clang-tidy --warnings-as-errors='*'

.PHONY: lint lint-cppcheck lint-tidy lint-analyzer lint-misra

$(eval $(call vvs_deps,lint))

# $(call lint_real,real): the stamps of one precision
define lint_real
LINT_ANALYZER_OK += $(patsubst src/%.c,$(LINT_DIR)/analyzer-$(1)/%.o,$(LINT_SRC))
LINT_TIDY_OK += $(patsubst src/%.c,$(LINT_DIR)/tidy-$(1)/%.ok,$(LINT_SRC))
LINT_CPPCHECK_OK += $(LINT_DIR)/cppcheck-$(1).ok

# gcc -fanalyzer: the object is the stamp, -MMD tracks the headers
$(LINT_DIR)/analyzer-$(1)/%.o: src/%.c $(LINT_MK)
	@mkdir -p $$(@D)
	$(LINT_GCC) $(LINT_DEFS_$(1)) -Iinclude $(LINT_GCC_FLAGS) $$(LINT_ANALYZER_PENDING_$$*) -MMD -MP -c $$< -o $$@

# clang-tidy, one run per file; its stderr (clang's "N warnings generated",
# from the system headers) is shown on failure only
$(LINT_DIR)/tidy-$(1)/%.ok: src/%.c $(LINT_HDR) .clang-tidy $(LINT_MK) | deps-lint
	@mkdir -p $$(@D)
	$(LINT_TIDY) $(LINT_TIDY_FLAGS) $$(if $$(LINT_TIDY_PENDING_$$*),--checks=$$(subst $$(space),$$(comma),$$(addprefix -,$$(LINT_TIDY_PENDING_$$*)))) \
	  $$< -- $(LINT_DEFS_$(1)) -Iinclude -std=c99 -fno-math-errno \
	  $(filter-out -Werror,$(WARN)) 2>$$@.err || { cat $$@.err; exit 1; }
	@touch $$@

# whole program: one run over every core file; the report is kept
$(LINT_DIR)/cppcheck-$(1).ok: $(LINT_SRC) $(LINT_HDR) $(LINT_SUPP) $(LINT_MK) | deps-lint
	@mkdir -p $(LINT_DIR)/cppcheck-$(1)
	@echo "cppcheck ($(1)): $(LINT_DIR)/cppcheck-$(1).txt"
	@rm -f $$@; $(LINT_CPPCHECK) $(LINT_CPPCHECK_FLAGS) $(LINT_GATE_FLAGS) $(LINT_DEFS_$(1)) \
	  --platform=$(LINT_PLATFORM_$(1)) --cppcheck-build-dir=$(LINT_DIR)/cppcheck-$(1) \
	  $(LINT_SRC) 2>$(LINT_DIR)/cppcheck-$(1).txt; rc=$$$$?; \
	cat $(LINT_DIR)/cppcheck-$(1).txt; [ $$$$rc -eq 0 ] && touch $$@

# MISRA C:2012 (information): every finding, one per line
$(LINT_DIR)/misra-$(1).txt: $(LINT_SRC) $(LINT_HDR) $(LINT_MK) | deps-lint
	@mkdir -p $(LINT_DIR)/misra-$(1)
	@echo "cppcheck --addon=misra ($(1)): $$@"
	@rm -f $$@; $(LINT_CPPCHECK) $(LINT_CPPCHECK_FLAGS) --addon=misra $(LINT_DEFS_$(1)) \
	  --platform=$(LINT_PLATFORM_$(1)) --cppcheck-build-dir=$(LINT_DIR)/misra-$(1) \
	  $(LINT_SRC) 2>$(LINT_DIR)/misra-$(1).log || { cat $(LINT_DIR)/misra-$(1).log; exit 1; }; \
	grep 'misra-c2012-' $(LINT_DIR)/misra-$(1).log >$$@.tmp; mv $$@.tmp $$@
endef
$(foreach r,$(LINT_REALS),$(eval $(call lint_real,$(r))))

lint-analyzer: $(LINT_ANALYZER_OK)
lint-tidy: $(LINT_TIDY_OK)
lint-cppcheck: $(LINT_CPPCHECK_OK)
LINT_MISRA_TXT := $(patsubst %,$(LINT_DIR)/misra-%.txt,$(LINT_MISRA_REALS))

# findings per rule, most frequent first: rule, count per precision, files
$(LINT_DIR)/misra-summary.txt: $(LINT_MISRA_TXT)
	@awk 'FNR == 1 { real = FILENAME; sub(/.*misra-/, "", real); sub(/\.txt$$/, "", real); reals[++nr] = real } \
	  match($$0, /misra-c2012-[0-9.]+/) { \
	    r = substr($$0, RSTART + 12, RLENGTH - 12); n[r, real]++; rules[r] = 1; tot[real]++; \
	    f = $$0; sub(/:.*/, "", f); if (!((r, f) in seen)) { seen[r, f] = 1; nf[r]++ } } \
	  END { \
	    printf "MISRA C:2012, cppcheck 2.10 misra addon (information only, not gated)\n"; \
	    printf "findings:"; for (i = 1; i <= nr; i++) printf " %s %d", reals[i], tot[reals[i]]; \
	    printf "\n\n%-8s", "rule"; for (i = 1; i <= nr; i++) printf " %7s", reals[i]; printf " %6s\n", "files"; \
	    fflush(); s = "sort -k2,2nr -k1,1V"; \
	    for (r in rules) { line = sprintf("%-8s", r); \
	      for (i = 1; i <= nr; i++) line = line sprintf(" %7d", n[r, reals[i]]); \
	      print line sprintf(" %6d", nf[r]) | s } \
	    close(s) }' \
	  $(LINT_MISRA_TXT) >$@
lint-misra: $(LINT_DIR)/misra-summary.txt
	@head -n 14 $<; echo "... every rule: $<"

lint: lint-cppcheck lint-tidy lint-analyzer lint-misra
	@echo "lint: cppcheck, clang-tidy, gcc -fanalyzer clean ($(LINT_REALS)); MISRA (information) $(LINT_DIR)/misra-summary.txt"

-include $(foreach r,$(LINT_REALS),$(patsubst src/%.c,$(LINT_DIR)/analyzer-$(r)/%.d,$(LINT_SRC)))

# Part of `make check`: a clean serial run took 102 s (CPU 94 s, about: clang-tidy
# 42, MISRA 35, gcc -fanalyzer 18, cppcheck 10) on the shared 2-core
# machine; the packages are installed with the test suite's.
