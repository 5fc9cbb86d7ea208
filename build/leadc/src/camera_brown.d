build/leadc/src/camera_brown.o: src/camera_brown.c src/camera_models.h \
  include/vvs/camera.h include/vvs/types.h include/vvs/config.h \
  include/vvs/error.h src/vmath.h

src/camera_models.h:

include/vvs/camera.h:

include/vvs/types.h:

include/vvs/config.h:

include/vvs/error.h:

src/vmath.h:
