// Sideways: the flash log does not drive the motor.
#include "motion/motion.h"
