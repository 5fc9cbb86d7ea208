build/leadf/src/image.o: src/image.c include/vvs/image.h \
 include/vvs/error.h
include/vvs/image.h:
include/vvs/error.h:
