// libFuzzer harness: the safetensors reader on arbitrary bytes. A malformed image must end in
// SafetensorsError (or another std::exception), never in a crash, a sanitizer report or an
// unbounded allocation; an accepted one must hold tensors whose byte ranges lie in the file and
// whose F32 / I32 values can be read back.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <vector>

#include "fuzz_check.hpp"
#include "trajmicro/host/safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using trajmicro::host::SafetensorsFile;
  try {
    const SafetensorsFile file = SafetensorsFile::parse(std::vector<unsigned char>(data, data + size), "fuzz");
    for (const auto& [name, info] : file.tensors()) {
      TRAJMICRO_FUZZ_CHECK(info.begin <= info.end && info.end <= size);
      if (info.dtype == "F32") {
        const auto values = file.f32(name);
        TRAJMICRO_FUZZ_CHECK(static_cast<std::int64_t>(values.size()) == info.elements());
      } else if (info.dtype == "I32") {
        const auto values = file.i32(name);
        TRAJMICRO_FUZZ_CHECK(static_cast<std::int64_t>(values.size()) == info.elements());
      }
    }
  } catch (const std::exception&) {
    // A refusal: what malformed input must get.
  }
  return 0;
}
