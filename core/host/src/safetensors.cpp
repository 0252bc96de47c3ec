#include "trajmicro/host/safetensors.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

namespace trajmicro::host {
namespace {

std::size_t dtype_size(const std::string& dtype) {
  static const std::map<std::string, std::size_t> sizes = {
      {"BOOL", 1}, {"U8", 1},  {"I8", 1},  {"F8_E5M2", 1}, {"F8_E4M3", 1}, {"I16", 2}, {"U16", 2}, {"F16", 2},
      {"BF16", 2}, {"I32", 4}, {"U32", 4}, {"F32", 4},     {"F64", 8},     {"I64", 8}, {"U64", 8}};
  const auto it = sizes.find(dtype);
  return it == sizes.end() ? 0 : it->second;
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw SafetensorsError(source + ": " + what);
}

}  // namespace

std::int64_t TensorInfo::elements() const {
  std::int64_t n = 1;
  for (const auto d : shape) n *= d;
  return n;
}

SafetensorsFile SafetensorsFile::load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), "cannot open");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse(std::move(bytes), path.string());
}

SafetensorsFile SafetensorsFile::parse(std::vector<unsigned char> bytes, const std::string& source) {
  SafetensorsFile file;
  file.source_ = source;
  if (bytes.size() < 8) fail(source, "shorter than the 8-byte header length");
  std::uint64_t header_len = 0;
  for (int i = 7; i >= 0; --i) header_len = (header_len << 8) | bytes[static_cast<std::size_t>(i)];
  if (header_len > bytes.size() - 8) {
    fail(source, "header length " + std::to_string(header_len) + " runs past the end of the file (" +
                     std::to_string(bytes.size()) + " bytes)");
  }
  const std::size_t data_start = 8 + static_cast<std::size_t>(header_len);
  const std::size_t data_size = bytes.size() - data_start;
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.begin() + 8, bytes.begin() + static_cast<std::ptrdiff_t>(data_start));
  } catch (const nlohmann::json::exception& e) {
    fail(source, std::string("header is not valid JSON: ") + e.what());
  }
  if (!header.is_object()) fail(source, "header is not a JSON object");

  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object()) fail(source, "__metadata__ is not an object");
      for (const auto& [key, value] : entry.items()) {
        if (!value.is_string()) fail(source, "__metadata__." + key + " is not a string");
        file.metadata_[key] = value.get<std::string>();
      }
      continue;
    }
    const std::string where = "tensor '" + name + "'";
    if (!entry.is_object()) fail(source, where + " is not an object");
    if (!entry.contains("dtype") || !entry["dtype"].is_string()) fail(source, where + " has no dtype string");
    if (!entry.contains("shape") || !entry["shape"].is_array()) fail(source, where + " has no shape array");
    if (!entry.contains("data_offsets") || !entry["data_offsets"].is_array() || entry["data_offsets"].size() != 2) {
      fail(source, where + " has no [begin, end] data_offsets");
    }
    TensorInfo info;
    info.dtype = entry["dtype"].get<std::string>();
    const std::size_t elem = dtype_size(info.dtype);
    if (elem == 0) fail(source, where + " has unknown dtype " + info.dtype);
    std::uint64_t count = 1;
    for (const auto& d : entry["shape"]) {
      if (!d.is_number_unsigned()) fail(source, where + " has a shape entry that is not a non-negative integer");
      const auto dim = d.get<std::uint64_t>();
      if (dim != 0 && count > std::numeric_limits<std::uint32_t>::max() / dim) fail(source, where + " is too large");
      count *= dim;
      info.shape.push_back(static_cast<std::int64_t>(dim));
    }
    for (const auto& o : entry["data_offsets"]) {
      if (!o.is_number_unsigned()) fail(source, where + " has a data offset that is not a non-negative integer");
    }
    const auto begin = entry["data_offsets"][0].get<std::uint64_t>();
    const auto end = entry["data_offsets"][1].get<std::uint64_t>();
    if (begin > end || end > data_size) {
      fail(source, where + " has data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) +
                       "] outside the data section of " + std::to_string(data_size) + " bytes");
    }
    if (end - begin != count * elem) {
      fail(source, where + " holds " + std::to_string(end - begin) + " bytes, but its shape and dtype need " +
                       std::to_string(count * elem));
    }
    info.begin = static_cast<std::size_t>(begin);
    info.end = static_cast<std::size_t>(end);
    ranges.emplace_back(info.begin, info.end);
    file.tensors_.emplace(name, std::move(info));
  }
  std::sort(ranges.begin(), ranges.end());
  std::size_t covered = 0;
  for (const auto& [b, e] : ranges) {
    if (b != covered) {
      fail(source, b < covered ? "two tensors overlap at byte " + std::to_string(b)
                               : "the data section has a gap at byte " + std::to_string(covered));
    }
    covered = e;
  }
  if (covered != data_size) {
    fail(source, std::to_string(data_size - covered) + " bytes after the last tensor belong to no tensor");
  }
  file.bytes_ = std::move(bytes);
  file.data_start_ = data_start;
  return file;
}

const TensorInfo& SafetensorsFile::info(const std::string& name) const {
  const auto it = tensors_.find(name);
  if (it == tensors_.end()) fail(source_, "no tensor '" + name + "'");
  return it->second;
}

std::vector<float> SafetensorsFile::f32(const std::string& name) const {
  const TensorInfo& t = info(name);
  if (t.dtype != "F32") fail(source_, "tensor '" + name + "' is " + t.dtype + ", not F32");
  std::vector<float> out(static_cast<std::size_t>(t.elements()));
  // Safetensors is little-endian; so is every host this tool runs on (checked at compile time).
  static_assert(std::endian::native == std::endian::little, "the safetensors reader assumes a little-endian host");
  std::memcpy(out.data(), bytes_.data() + data_start_ + t.begin, t.end - t.begin);
  return out;
}

std::vector<std::int32_t> SafetensorsFile::i32(const std::string& name) const {
  const TensorInfo& t = info(name);
  if (t.dtype != "I32") fail(source_, "tensor '" + name + "' is " + t.dtype + ", not I32");
  std::vector<std::int32_t> out(static_cast<std::size_t>(t.elements()));
  std::memcpy(out.data(), bytes_.data() + data_start_ + t.begin, t.end - t.begin);
  return out;
}

}  // namespace trajmicro::host
