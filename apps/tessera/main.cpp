// tessera: the command-line front end. Exit codes: 0 success; 1 input, validation or render error
// (one line naming the file and the problem); 2 usage error.
#include "cli_util.hpp"
#include "commands.hpp"

#include "core/image.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"Tessera: a tile-based CPU rasterizer with exact WebGPU render semantics",
               "tessera"};
  app.set_version_flag("--version", std::string("tessera ") + TESSERA_VERSION);
  app.require_subcommand(1);
  auto render = tessera::cli::addRenderCommand(app);
  auto batch = tessera::cli::addBatchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tessera: %s\nRun 'tessera --help' for usage.\n", e.what());
    return 2;
  }
  tessera::installInterruptCleanup();
  try {
    if (app.got_subcommand("render")) return render();
    if (app.got_subcommand("batch")) return batch();
  } catch (const tessera::cli::UsageError& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 1;
  }
  return 2;
}
