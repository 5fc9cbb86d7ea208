build/lead/src/error.o: src/error.c include/vvs/error.h
include/vvs/error.h:
