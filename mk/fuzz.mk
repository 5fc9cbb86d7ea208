# fuzz.mk - fuzz targets of the host parsers (.pts, camera YAML).
#
#   make fuzz-replay          replay main() over tests/fuzz/corpus (any C compiler; runs in check)
#   make fuzz FUZZ_TIME=60    libFuzzer + ASan/UBSan with clang, FUZZ_TIME seconds per target
FUZZ_TARGETS := pts camfile
FUZZ_TIME ?= 60
FUZZ_REPLAY := $(patsubst %,$(BUILDDIR)/fuzz/replay_%,$(FUZZ_TARGETS))

$(BUILDDIR)/fuzz/replay_%: tests/fuzz/fuzz_%.c $(HOSTLIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) -Iexamples/common $(CFLAGS) $< $(HOSTLIB) $(LIB) $(LDFLAGS) $(LDLIBS) -o $@

.PHONY: fuzz fuzz-replay
fuzz-replay: $(FUZZ_REPLAY)
	@for t in $(FUZZ_TARGETS); do $(EXEC) $(BUILDDIR)/fuzz/replay_$$t tests/fuzz/corpus/*/* || exit 1; done

fuzz:
	@mkdir -p build/fuzz
	@for t in $(FUZZ_TARGETS); do \
	  clang -std=c99 -g -O1 -fsanitize=fuzzer,address,undefined -DVVS_LIBFUZZER $(VVS_CFLAGS) \
	    -Iexamples/common tests/fuzz/fuzz_$$t.c $(HOST_SRC) $(VVS_CORE_SRC) -lm \
	    -o build/fuzz/fuzz_$$t || exit 1; \
	  mkdir -p build/fuzz/corpus_$$t; \
	  dict=""; [ -f tests/fuzz/$$t.dict ] && dict="-dict=tests/fuzz/$$t.dict"; \
	  build/fuzz/fuzz_$$t -max_total_time=$(FUZZ_TIME) -max_len=4096 $$dict \
	    build/fuzz/corpus_$$t tests/fuzz/corpus/$$t || exit 1; \
	done

CHECK_EXTRA += fuzz-replay
