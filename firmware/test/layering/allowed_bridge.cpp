// Allowed: ESPB's bridge uses the protocol and the hal.
#include "bridge/bridge_app.h"
#include "hal/radio.h"
#include "protocol/command_line.h"
