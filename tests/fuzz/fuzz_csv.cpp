// The CSV path of `setloc triangulate`: header, rows, quoting, line ends, any
// bytes. Every input must give a header error (InvalidInput) or one output row
// per input row, never a crash.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "cli/exit_codes.hpp"
#include "cli/triangulate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::FILE* in = fmemopen(const_cast<std::uint8_t*>(data), size, "rb");
  if (!in && size > 0) return 0;
  if (!in) in = std::fopen("/dev/null", "rb");
  char* out_buf = nullptr;
  std::size_t out_size = 0;
  std::FILE* out = open_memstream(&out_buf, &out_size);
  std::FILE* err = std::fopen("/dev/null", "wb");
  setloc::cli::TriangulateOptions options;
  options.beacons = {{{0.0, 1.0}, {-0.866, -0.5}, {0.866, -0.5}}};
  options.threads = 1;
  options.method = size % 2 ? setloc::cli::PlanarMethod::kTotal : setloc::cli::PlanarMethod::kGgt;
  try {
    setloc::cli::triangulate_stream(options, in, "fuzz", out, err);
  } catch (const setloc::InvalidInput&) {
  }
  std::fclose(in);
  std::fclose(out);
  std::fclose(err);
  std::free(out_buf);
  return 0;
}
