// Interactive float-sim: the World in (scaled) real time, ESPB's serial on a pty and TCP.
#pragma once

#include "cli.h"

namespace fs::sim {

int runInteractive(const CliOptions& options);

}  // namespace fs::sim
