build/lead/src/camera_radial.o: src/camera_radial.c src/camera_models.h \
 include/vvs/camera.h include/vvs/types.h include/vvs/config.h \
 include/vvs/error.h src/vmath.h
src/camera_models.h:
include/vvs/camera.h:
include/vvs/types.h:
include/vvs/config.h:
include/vvs/error.h:
src/vmath.h:
