// What ESPA checks before it acknowledges a command, after the parameter ranges: the table names one
// precondition per command (contract "preconditions"). Nothing changes here: CASCADE_SET and
// PROFILE_SET are checked on copies, applied only when the command commits.
#pragma once

#include <cstddef>

#include "context.h"
#include "float_common.h"
#include "settings.h"

namespace fs::espa {

// True when `spec`'s precondition holds for frame `f`; else false and `err` says why.
bool preconditionHolds(const Context& ctx, const CommandSpec& spec, const CommandFrame& f, char* err,
                       size_t cap);

// PROFILE_SET's parameters as a mission profile.
MissionProfile profileFrom(const CommandFrame& f);

}  // namespace fs::espa
