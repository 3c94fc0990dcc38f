// The setloc command: parses arguments, calls the library, prints.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iterator>
#include <new>
#include <string_view>
#include <system_error>

#include <CLI/CLI.hpp>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#endif

#include "cli/exit_codes.hpp"
#include "cli/gdop_map.hpp"
#include "cli/help_topics.hpp"
#include "cli/import.hpp"
#include "cli/locate.hpp"
#include "cli/memory_reserve.hpp"
#include "cli/simulate2d.hpp"
#include "cli/study3d.hpp"
#include "cli/triangulate.hpp"
#include "setloc/interval.hpp"
#include "setloc/version.hpp"
#include "sivia/paving.hpp"

namespace {

constexpr std::string_view kSubcommands[] = {"triangulate", "locate",  "import", "simulate2d",
                                             "gdop",        "study3d", "help"};

// The version and whether this build's floating-point assumptions hold: the
// guarantee rests on them (setloc::interval_self_check).
int print_version() {
  const char* why = nullptr;
  const bool ok = setloc::interval_self_check(&why);
  std::printf("setloc %s\n", setloc::version());
  if (ok) {
    std::printf(
        "rounding self-check: passed (outward rounding effective, no flush-to-zero, no excess "
        "precision)\n");
    return setloc::cli::kExitOk;
  }
  std::printf("rounding self-check: FAILED: %s (no result of this build can be trusted)\n", why);
  return setloc::cli::kExitInternal;
}

// The first write to a fresh 4 KiB page is a page fault, dear on some virtual machines (this
// project's CI among them), while populating many pages in one madvise(MADV_POPULATE_WRITE) is
// cheap per page; a small `locate` would otherwise fault its heap in page by page. So the
// heap's first kWarmHeap bytes are populated at once and kept: allocations below
// kMmapThreshold come from the heap, and its top is not given back while below kTrimThreshold.
// Where the call is unknown (Linux before 5.14) the advice fails and nothing changes but the two
// thresholds. Figures: docs/benchmarks.md, "A fresh process on a quiet machine".
void warm_heap() {
#if defined(__linux__) && defined(__GLIBC__) && defined(MADV_POPULATE_WRITE)
  constexpr std::size_t kWarmHeap = std::size_t{512} << 10;
  constexpr int kMmapThreshold = 1 << 20, kTrimThreshold = 4 << 20;
  if (mallopt(M_MMAP_THRESHOLD, kMmapThreshold) != 1) return;
  if (mallopt(M_TRIM_THRESHOLD, kTrimThreshold) != 1) return;
  void* block = std::malloc(kWarmHeap);
  if (block == nullptr) return;
  constexpr std::uintptr_t kPage = 4096;
  const auto at = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t begin = (at + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t end = (at + kWarmHeap) & ~(kPage - 1);
  (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);  // advice
  std::free(block);
#endif
}

// Under an address-space limit (ulimit -v), threads share malloc arenas: glibc gives each thread
// that allocates an arena of its own, reserving 64 MiB of address space for it, and a thread
// whose arena finds no room takes every allocation from the system, one mapping each. A --jsonl
// batch on two threads lost 19 of its 20 lines at 40 MB that way
// (HostileResources.ABatchOnTwoThreadsUnderAMemoryLimitLosesNoLine). One arena for every 512 MiB
// of the limit, at least one; without a limit nothing changes. (A data limit, ulimit -d, does not
// count the reservation, which is not writable: the batch ran at 20 MB of it before.) A count the
// user set (MALLOC_ARENA_MAX, or glibc.malloc.arena_max in GLIBC_TUNABLES) stands when glibc takes
// it, a whole number above 0. Before any thread starts.
bool positive_count(const char* text) {
  if (text == nullptr || !(*text >= '1' && *text <= '9')) return false;
  while (*text >= '0' && *text <= '9') ++text;
  return *text == '\0' || *text == ':';  // the end of a variable, or of one tunable
}

bool user_sets_arenas() {
  if (positive_count(std::getenv("MALLOC_ARENA_MAX"))) return true;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  constexpr const char* kName = "glibc.malloc.arena_max=";
  for (const char* at = tunables; at != nullptr && (at = std::strstr(at, kName)) != nullptr;
       at += std::strlen(kName)) {
    if ((at == tunables || at[-1] == ':') && positive_count(at + std::strlen(kName))) return true;
  }
  return false;
}

void arenas_within_a_limit() {
#if defined(__linux__) && defined(__GLIBC__)
  if (user_sets_arenas()) return;
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return;
  const rlim_t arenas = limit.rlim_cur / (rlim_t{512} << 20);
  (void)mallopt(M_ARENA_MAX, arenas < 1 ? 1 : arenas > 1024 ? 1024 : static_cast<int>(arenas));
#endif
}

// What a command wrote to standard output must have reached it: a full disk or a closed
// descriptor would otherwise lose the results with exit 0. Exit 2, as for an --output FILE that
// cannot be written.
int checked_output(int code) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    std::fprintf(stderr, "setloc: standard output: cannot write the results: %s\n",
                 std::strerror(errno));
    return setloc::cli::kExitBadInput;
  }
  return code;
}

// A standard descriptor the caller closed (`setloc ... >&-`) is held by /dev/null opened the wrong
// way: the first file a command opens would otherwise take its number and receive what was meant
// for standard output, while a write to the held one fails as to a closed one (EBADF), and
// checked_output() reports it.
void hold_closed_standard_descriptors() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int held = ::open("/dev/null", fd == 0 ? O_WRONLY : O_RDONLY);  // lowest free: fd
    if (held >= 0 && held != fd) {
      (void)::dup2(held, fd);
      (void)::close(held);
    }
  }
}

// The exit code and message for an exception that ended a command. A thread TBB cannot start
// (sivia::thread_start_failed; even with --threads 1, from the command's own pipelines) is a
// resource limit (exit 3) like memory that runs out, not an internal error.
int report(const std::exception_ptr& e) {
  using namespace setloc::cli;
  try {
    std::rethrow_exception(e);
  } catch (const setloc::InvalidInput& x) {
    std::fprintf(stderr, "setloc: %s\n", x.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    // A resource limit: an address-space limit (ulimit -v) the work did not fit in.
    std::fprintf(stderr,
                 "setloc: out of memory: the run needed more memory than the process may use "
                 "(lower --max-boxes, --size or the input's size, or raise the limit); the "
                 "output is incomplete: it ends where the run stopped\n");
    return kExitIncomplete;
  } catch (const std::exception& x) {
    const auto* sys = dynamic_cast<const std::system_error*>(&x);
    if ((sys != nullptr && sys->code() == std::errc::resource_unavailable_try_again) ||
        setloc::sivia::thread_start_failed(x)) {
      std::fprintf(stderr,
                   "setloc: out of memory: cannot start a thread (%s); the output is incomplete: "
                   "what was written before may be cut short (raise the process's memory "
                   "limit)\n",
                   x.what());
      return kExitIncomplete;
    }
    std::fprintf(stderr, "setloc: internal error: %s\n", x.what());
    return kExitInternal;
  } catch (...) {
    std::fprintf(stderr, "setloc: internal error: an exception of unknown type\n");
    return kExitInternal;
  }
}

// An exception that reaches no handler ends the process here: TBB's (above) is thrown inside
// its scheduler, beyond run()'s handlers. What was written so far is flushed.
[[noreturn]] void on_terminate() {
  std::fflush(nullptr);  // standard output and every open --output file
  const std::exception_ptr e = std::current_exception();
  if (!e) {
    std::fprintf(stderr, "setloc: internal error: terminated\n");
    std::_Exit(setloc::cli::kExitInternal);
  }
  std::_Exit(report(e));
}

int run(int argc, char** argv) {
  using namespace setloc::cli;
  arenas_within_a_limit();
  hold_memory_reserve();  // first: warm_heap()'s populated pages are for the work, not the reserve
  warm_heap();
  CLI::App app{
      "setloc: guaranteed localization of vehicles from beacon angles.\n"
      "Exit codes: 0 success, 2 unusable input or arguments, 3 resource limit hit\n"
      "(partial results printed, marked incomplete), 1 internal error.\n"
      "setloc help lists short help topics; the full description is docs/cli.md.",
      "setloc"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();
  int version_exit = kExitOk;
  app.add_flag_callback(
         "--version",
         [&version_exit] {
           version_exit = print_version();
           throw CLI::Success();
         },
         "Print the version and the result of the build's rounding self-check, then exit")
      ->trigger_on_parse();

  // Only the subcommand the first argument names is built: each builds dozens of options, a
  // good part of the start of a small run. Without such a name (no argument, --help, a typo)
  // all are, so that help and errors list them all.
  const std::string_view first = argc > 1 ? argv[1] : "";
  const bool named =
      std::find(std::begin(kSubcommands), std::end(kSubcommands), first) != std::end(kSubcommands);
  const auto wanted = [&](std::string_view name) { return !named || first == name; };
  if (!named && !first.empty() && first.front() != '-') {
    std::string names;
    for (const auto& n : kSubcommands) names += (names.empty() ? "" : ", ") + std::string(n);
    std::fprintf(stderr, "setloc: '%.*s' is not a command; the commands are %s (setloc --help)\n",
                 static_cast<int>(first.size()), first.data(), names.c_str());
    return kExitBadInput;
  }
  if (first == "--version" && argc > 2) {  // the flag acts as it is read: the rest would be lost
    std::fprintf(stderr, "setloc: --version takes no other argument (got '%s')\n", argv[2]);
    return kExitBadInput;
  }
  auto parsed = [](const CLI::App* cmd) { return cmd != nullptr && cmd->parsed(); };

  TriangulateOptions triangulate;
  CLI::App* triangulate_cmd =
      wanted("triangulate") ? add_triangulate_command(app, &triangulate) : nullptr;
  LocateCommandOptions locate;
  CLI::App* locate_cmd = wanted("locate") ? add_locate_command(app, &locate) : nullptr;
  ImportOptions import_options;
  CLI::App* import_cmd = wanted("import") ? add_import_command(app, &import_options) : nullptr;
  Simulate2dOptions simulate2d;
  CLI::App* simulate2d_cmd =
      wanted("simulate2d") ? add_simulate2d_command(app, &simulate2d) : nullptr;
  GdopOptions gdop;
  CLI::App* gdop_cmd = wanted("gdop") ? add_gdop_command(app, &gdop) : nullptr;
  Study3dOptions study3d;
  CLI::App* study3d_cmd = wanted("study3d") ? add_study3d_command(app, &study3d) : nullptr;
  HelpOptions help;
  CLI::App* help_cmd = wanted("help") ? add_help_command(app, &help) : nullptr;

  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      const int code = app.exit(e);
      return code == 0 ? version_exit : kExitBadInput;
    }
    const char* why = nullptr;
    if (!setloc::interval_self_check(&why)) {
      std::fprintf(stderr, "setloc: internal error: floating-point guarantee broken: %s\n", why);
      return kExitInternal;
    }
    if (parsed(triangulate_cmd)) return run_triangulate(triangulate);
    if (parsed(locate_cmd)) return run_locate(locate);
    if (parsed(import_cmd)) return run_import(import_options);
    if (parsed(simulate2d_cmd)) return run_simulate2d(simulate2d);
    if (parsed(gdop_cmd)) return run_gdop(gdop);
    if (parsed(study3d_cmd)) return run_study3d(study3d);
    if (parsed(help_cmd)) return run_help(help);
  } catch (...) {
    return report(std::current_exception());
  }
  return kExitInternal;
}

}  // namespace

int main(int argc, char** argv) {
  hold_closed_standard_descriptors();
  std::set_terminate(on_terminate);
  return checked_output(run(argc, argv));
}
