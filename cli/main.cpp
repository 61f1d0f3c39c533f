// The `normals` program: one binary, one subcommand per job.
#include <cstdio>
#include <map>
#include <stdexcept>

#include "commands.h"
#include "normals/io/io_error.h"

int main(int argc, char** argv) {
  CLI::App app{"normals: accurate, robust and fast surface normals"};
  app.set_version_flag("--version", std::string("normals ") + NORMALS_VERSION);
  app.require_subcommand(1);
  std::map<std::string, normals::cli::Command> commands;
  commands["compute"] = normals::cli::add_compute_command(app);

  try {
    app.parse(argc, argv);
    for (auto& [name, run] : commands)
      if (app.got_subcommand(name)) return run();
    return 2;
  } catch (const CLI::CallForHelp&) {
    return app.exit(CLI::CallForHelp());
  } catch (const CLI::CallForAllHelp&) {
    return app.exit(CLI::CallForAllHelp());
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "error: %s\nRun with --help for usage.\n", e.what());
    return 2;
  } catch (const normals::io::IoError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
