// The commands applied at once when they commit (contract runs = "instant"): one handler each,
// InstantCommands::on<Name>, listed by FS_INSTANT_COMMANDS (commands_gen.h) so a command added to
// the contract fails to link until its handler exists. Parameters are read with args::<Name>.
#pragma once

#include "auto_mode.h"
#include "context.h"
#include "float_common.h"

namespace fs::espa {

class InstantCommands {
 public:
  InstantCommands(Context& ctx, AutoMode& auto_mode) : ctx_(ctx), auto_(auto_mode) {}
  // Runs the handler of `spec` (an instant command) on its committed frame.
  void apply(const CommandSpec& spec, const CommandFrame& f);

 private:
#define FS_DECLARE_INSTANT(Name) void on##Name(const CommandFrame& f);
  FS_INSTANT_COMMANDS(FS_DECLARE_INSTANT)
#undef FS_DECLARE_INSTANT

  Context& ctx_;
  AutoMode& auto_;
};

}  // namespace fs::espa
