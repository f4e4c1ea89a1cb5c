// Sideways: ESPB's bridge and ESPA's app share only the protocol.
#include "float_app/float_app.h"
