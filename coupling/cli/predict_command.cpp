// Placeholder until this subcommand lands: it says so instead of pretending to work.
#include "common/error.hpp"
#include "coupling/cli/commands.hpp"

namespace grainbridge::cli {

void add_predict_command(CLI::App& app, int& /*exit_code*/) {
  auto* sub = app.add_subcommand("predict", "(not available in this build yet)");
  sub->allow_extras();
  sub->callback([] { throw RunError("'grainbridge predict' is not available in this build yet"); });
}

}  // namespace grainbridge::cli
