// A board header in the portable core.
#include <Arduino.h>
