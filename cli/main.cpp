// The `normals` program: one binary, one subcommand per job.
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

#include "commands.h"
#include "normals/io/file_io.h"
#include "normals/io/io_error.h"

namespace {

// First-touch page faults cost ~10 us per 4 KiB page on the machines this was measured on, and reading a
// large mesh touches hundreds of MiB of fresh memory: glibc's malloc can request transparent huge pages for
// its large chunks (tunable glibc.malloc.hugetlb=1, glibc >= 2.35), measured at 1.7 s -> 0.7 s end to end for
// a 655k-vertex PLY. Tunables are read at start-up, so the program restarts itself once with it set.
// NORMALS_HUGEPAGES=0 disables this.
void restart_with_huge_pages(char** argv) {
  const char* choice = std::getenv("NORMALS_HUGEPAGES");
  if (choice && std::string_view(choice) == "0") return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::string_view(tunables).find("glibc.malloc.hugetlb") != std::string_view::npos) return;
  const std::string value =
      tunables && *tunables ? std::string(tunables) + ":glibc.malloc.hugetlb=1" : "glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only on failure: then carry on without
  if (tunables)
    ::setenv("GLIBC_TUNABLES", tunables, 1);
  else
    ::unsetenv("GLIBC_TUNABLES");
}

// Every large block from the heap, and freed memory kept for the next one: glibc maps each block above 32 MiB
// afresh and unmaps it when freed, so that each step's arrays (the read buffer, the adjacency, the face
// terms, ...) are new pages the kernel clears first, which on these machines costs ~1 ms per MiB (perf:
// 40-45% of a crease-aware compute of a 1M-face PLY in clear_page_erms). Measured there: compute
// 56-64 -> 32-35 ms for vertex normals, 174-300 -> 76-190 ms with --crease 30, the peak the same.
void keep_freed_memory() {
#ifdef M_MMAP_MAX
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);  // the largest value: never give the top of the heap back
#endif
}

}  // namespace

int main(int argc, char** argv) {
  restart_with_huge_pages(argv);
  keep_freed_memory();
  normals::io::install_signal_cleanup();  // Ctrl-C during a write leaves no temporary file
  CLI::App app{"normals: accurate, robust and fast surface normals"};
  app.set_version_flag("--version", std::string("normals ") + NORMALS_VERSION);
  app.require_subcommand(1);
  std::map<std::string, normals::cli::Command> commands;
  commands["compute"] = normals::cli::add_compute_command(app);
  commands["generate"] = normals::cli::add_generate_command(app);
  commands["compare"] = normals::cli::add_compare_command(app);
  commands["accuracy"] = normals::cli::add_accuracy_command(app);
  commands["render"] = normals::cli::add_render_command(app);
  commands["preview"] = normals::cli::add_preview_command(app);
  commands["demo"] = normals::cli::add_demo_command(app);
  commands["implicit"] = normals::cli::add_implicit_command(app);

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
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: not enough memory for this input\n");
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // As every other message: the path, then what is wrong (not the library's "filesystem error: ...").
    std::fprintf(stderr, "error: %s\n",
                 normals::io::IoError::format(e.path1().string(), 0, -1, e.code().message()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
