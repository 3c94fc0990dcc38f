#include "cli/drawing.hpp"

#include <dlfcn.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <system_error>

#include "cli/charts.hpp"
#include "cli/picture.hpp"

namespace setloc::cli {
namespace {

constexpr const char* kModule = "libsetloc_figures.so";

std::filesystem::path executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

std::vector<std::string> candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("SETLOC_FIGURES_MODULE"); env && *env) out.emplace_back(env);
  const std::filesystem::path dir = executable_dir();
  if (!dir.empty()) {
    out.push_back((dir / kModule).string());
    out.push_back((dir / ".." / SETLOC_INSTALL_LIBDIR / "setloc" / kModule).string());
  }
  return out;
}

const DrawingModule* load() {
  std::string tried;
  for (const std::string& path : candidates()) {
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const std::string why = ::dlerror();
      // The module is there but does not fit under the process's memory limit: a resource
      // limit (exit 3), not a broken installation.
      if (why.find("failed to map segment") != std::string::npos ||
          why.find("Cannot allocate memory") != std::string::npos)
        throw std::bad_alloc();
      tried += "\n  " + path + ": " + why;
      continue;
    }
    using Entry = const DrawingModule* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "setloc_figures_v1"));
    const DrawingModule* m = entry ? entry() : nullptr;
    if (m && m->version == 1) return m;  // the handle stays open for the process
    tried += "\n  " + path + ": not a setloc figures module of version 1";
    ::dlclose(handle);
  }
  throw std::runtime_error("cannot load the figures module " + std::string(kModule) +
                           ", looked in:" + tried);
}

}  // namespace

// The font libraries a picture draws its text with (fontconfig through cairo) do not survive
// memory running out: under an address-space limit they crashed (a hunt: segmentation faults at
// 32 and 37 MB) where the rest of the command reports exit 3. So a picture is begun only with
// kDrawingHeadroom of address space to spare (reserved and given back at once, no memory
// touched); else it is a resource limit like any other (std::bad_alloc, exit 3).
constexpr std::size_t kDrawingHeadroom = std::size_t{64} << 20;

const DrawingModule& drawing_module() {
  void* room = ::mmap(nullptr, kDrawingHeadroom, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (room == MAP_FAILED) throw std::bad_alloc();
  ::munmap(room, kDrawingHeadroom);
  static const DrawingModule* module = load();  // a throw leaves it to the next call
  return *module;
}

void write_map(const MapFigure& map, const std::string& path, FigureFormat format,
               const PngOptions& png, int min_map_pixels) {
  drawing_module().write_map(map, path, format, png, min_map_pixels);
}

void write_locate_picture(const std::string& path, FigureFormat format, const Scene& scene,
                          const LocateResult& result) {
  drawing_module().write_locate_picture(path, format, scene, result);
}

void write_bar_chart(const std::vector<int>& values, const std::string& title,
                     const std::string& xlabel, const std::string& path) {
  drawing_module().write_bar_chart(values, title, xlabel, path);
}

void write_scatter(const std::vector<double>& xs, const std::vector<double>& ys,
                   const std::string& title, const std::string& xlabel, const std::string& ylabel,
                   const std::string& path) {
  drawing_module().write_scatter(xs, ys, title, xlabel, ylabel, path);
}

}  // namespace setloc::cli
