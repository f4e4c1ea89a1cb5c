// Wrong way: the protocol is below both apps.
#include "bridge/bridge_app.h"
