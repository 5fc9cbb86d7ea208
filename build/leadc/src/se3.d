build/leadc/src/se3.o: src/se3.c include/vvs/se3.h include/vvs/types.h \
  include/vvs/config.h include/vvs/error.h src/linalg.h src/vmath.h

include/vvs/se3.h:

include/vvs/types.h:

include/vvs/config.h:

include/vvs/error.h:

src/linalg.h:

src/vmath.h:
