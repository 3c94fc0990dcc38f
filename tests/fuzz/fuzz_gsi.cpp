// Any bytes to the Leica GSI reader of `setloc import` (words, lengths, unit
// codes, blocks, stops), then to the scene writer and reader: every input must
// give a recording or an InvalidInput naming FILE:LINE:COLUMN, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cli/gsi.hpp"
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const setloc::cli::Recording r =
        setloc::cli::read_gsi(text, "fuzz", setloc::cli::GsiOptions{static_cast<int>(size % 4)});
    setloc::fuzz::scene_of(r, static_cast<int>(size % 40));
  } catch (const setloc::InvalidInput&) {
  }
  return 0;
}
