// Reader for .safetensors files (host only): an 8-byte little-endian header length, a JSON header
// {name: {dtype, shape, data_offsets: [begin, end]}, "__metadata__": {...}}, then the raw bytes.
//
// Everything is validated before a byte is used: header length within the file, well-formed JSON,
// known dtypes, non-negative shapes, offsets inside the data section, byte length == element count
// x element size, and the tensors tiling the data section exactly (no overlap, no gap, nothing
// trailing). Any violation is a SafetensorsError naming the file and the offending entry.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace trajmicro::host {

class SafetensorsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TensorInfo {
  std::string dtype;                // "F32", "I32", ...
  std::vector<std::int64_t> shape;  // outer to inner
  std::size_t begin = 0, end = 0;   // byte range in the data section
  std::int64_t elements() const;
};

class SafetensorsFile {
 public:
  // Reads and validates the whole file; throws SafetensorsError.
  static SafetensorsFile load(const std::filesystem::path& path);
  // Parses and validates an in-memory image (the same rules); `source` names it in messages.
  static SafetensorsFile parse(std::vector<unsigned char> bytes, const std::string& source);

  const std::map<std::string, TensorInfo>& tensors() const { return tensors_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  bool contains(const std::string& name) const { return tensors_.count(name) != 0; }
  const TensorInfo& info(const std::string& name) const;
  // The tensor's values; throws unless its dtype is F32 (resp. I32).
  std::vector<float> f32(const std::string& name) const;
  std::vector<std::int32_t> i32(const std::string& name) const;
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<unsigned char> bytes_;
  std::size_t data_start_ = 0;
  std::map<std::string, TensorInfo> tensors_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace trajmicro::host
