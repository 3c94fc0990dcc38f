// Any bytes to the CSV recording reader of `setloc import` (header, columns,
// stops, odometry, quoting), then to the scene writer and reader: every input
// must give a recording or an InvalidInput naming FILE:LINE:COLUMN, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cli/recording_csv.hpp"
#include "fuzz_recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const setloc::cli::Recording r = setloc::cli::read_csv_recording(text, "fuzz");
    setloc::fuzz::scene_of(r, static_cast<int>(size % 40));
  } catch (const setloc::InvalidInput&) {
  }
  return 0;
}
