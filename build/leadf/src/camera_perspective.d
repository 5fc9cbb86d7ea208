build/leadf/src/camera_perspective.o: src/camera_perspective.c \
 src/camera_models.h include/vvs/camera.h include/vvs/types.h \
 include/vvs/config.h include/vvs/error.h
src/camera_models.h:
include/vvs/camera.h:
include/vvs/types.h:
include/vvs/config.h:
include/vvs/error.h:
