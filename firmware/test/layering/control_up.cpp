// Wrong way: the depth controller must not know ESPA's app.
#include "float_app/float_app.h"
