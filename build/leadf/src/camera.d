build/leadf/src/camera.o: src/camera.c include/vvs/camera.h \
 include/vvs/types.h include/vvs/config.h include/vvs/error.h \
 src/camera_models.h src/vmath.h
include/vvs/camera.h:
include/vvs/types.h:
include/vvs/config.h:
include/vvs/error.h:
src/camera_models.h:
src/vmath.h:
