// semex: semantic visual exploration that builds image-based hybrid maps.
#include <CLI/CLI.hpp>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cstdio>
#include <exception>
#include <new>

#include "apps/semex/commands.hpp"
#include "apps/semex/exit_status.hpp"
#include "semex/base/error.hpp"

namespace {

// glibc hands every allocation above its mmap threshold (128 kB at start) to the kernel and
// back, and raises that threshold only when it frees such a block of at most 32 MB. The
// simulator allocates and frees megabyte images and depth maps at every frame: with the
// threshold left at 128 kB (which loading the model with fewer copies did) each one came as
// fresh pages, and `semex explore paper-floor` spent 2.8 s instead of 1.1 s in page faults
// (10.4 s wall against 7.4 s). Fixed thresholds keep such blocks in the heap for reuse: 32 MB,
// where glibc's own adjustment stops, and a trim threshold above the peak so the heap's top
// is not given back between frames. Measured: 6.7 s wall, 251 MB peak (docs/benchmarks.md).
void KeepMegabyteBlocksInTheHeap() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  KeepMegabyteBlocksInTheHeap();
  CLI::App app{"semex: semantic visual exploration that builds image-based hybrid maps"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "semex 0.1.0");
  semex::app::AddWorldCommands(app);
  semex::app::AddSimCommands(app);
  semex::app::AddGapsCommand(app);
  semex::app::AddClassifierCommands(app);
  semex::app::AddRelaxCommand(app);
  semex::app::AddExploreCommand(app);
  semex::app::AddLocalizeCommands(app);
  semex::app::AddSimilarityCommand(app);
  semex::app::AddLoopsCommand(app);
  semex::app::AddBenchCommand(app);
  semex::app::AddLabelCommands(app);
  semex::app::AddViewCommand(app);
  semex::app::AddSegmentationCommands(app);
  semex::app::AddConfigCommand(app);
  using semex::app::ExitCode;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // 0 for --help and --version
    return code == 0 ? 0 : static_cast<int>(ExitCode::kBadInput);
  } catch (const semex::app::Degraded& e) {
    std::fprintf(stderr, "semex: degraded: %s\n", e.what());
    return static_cast<int>(ExitCode::kDegraded);
  } catch (const semex::Error& e) {
    std::fprintf(stderr, "semex: error: %s\n", e.what());
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "semex: internal error: out of memory (an input passed the limits but needed more; please report it)\n");
    return static_cast<int>(ExitCode::kInternalError);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semex: internal error: %s\n", e.what());
    return static_cast<int>(ExitCode::kInternalError);
  }
  return static_cast<int>(ExitCode::kComplete);
}
