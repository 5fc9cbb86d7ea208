build/leadf/src/linalg.o: src/linalg.c src/linalg.h include/vvs/types.h \
 include/vvs/config.h include/vvs/error.h src/vmath.h
src/linalg.h:
include/vvs/types.h:
include/vvs/config.h:
include/vvs/error.h:
src/vmath.h:
