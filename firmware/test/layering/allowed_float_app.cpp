// Allowed: ESPA's app uses every layer below it.
#include "control/pid.h"
#include "float_app/float_app.h"
#include "hal/radio.h"
#include "mission/sequencer.h"
#include "mission_log/mission_log.h"
#include "motion/motion.h"
#include "protocol/signals.h"
#include "sim/plant.h"
