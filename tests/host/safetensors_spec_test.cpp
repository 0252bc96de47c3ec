// The safetensors reader and the SGCN spec loader refuse every malformed input with a message that
// names the problem; well-formed inputs load.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/golden.hpp"
#include "trajmicro/host/safetensors.hpp"
#include "trajmicro/models/sgcn/spec.hpp"

namespace trajmicro {
namespace {

using host::SafetensorsError;
using host::SafetensorsFile;
using host::SgcnSpec;
using host::SpecError;

std::vector<unsigned char> image(const std::string& header, std::size_t data_bytes) {
  std::vector<unsigned char> out(8 + header.size() + data_bytes, 0);
  const std::uint64_t len = header.size();
  for (std::size_t i = 0; i < 8; ++i) out[i] = static_cast<unsigned char>(len >> (8 * i));
  for (std::size_t i = 0; i < header.size(); ++i) out[8 + i] = static_cast<unsigned char>(header[i]);
  return out;
}

// Expects parse() to throw a SafetensorsError whose message contains `needle`.
void expect_refused(const std::vector<unsigned char>& bytes, const std::string& needle) {
  try {
    SafetensorsFile::parse(bytes, "test.safetensors");
    ADD_FAILURE() << "accepted an image that should fail with '" << needle << "'";
  } catch (const SafetensorsError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Safetensors, ReadsAWellFormedImage) {
  auto bytes = image(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                     R"("b":{"dtype":"I32","shape":[1,1],"data_offsets":[8,12]},"__metadata__":{"k":"v"}})",
                     12);
  const float two[2] = {1.5f, -2.0f};
  const std::int32_t seven = 7;
  std::memcpy(bytes.data() + bytes.size() - 12, two, 8);
  std::memcpy(bytes.data() + bytes.size() - 4, &seven, 4);
  const SafetensorsFile f = SafetensorsFile::parse(bytes, "ok");
  EXPECT_EQ(f.f32("a"), (std::vector<float>{1.5f, -2.0f}));
  EXPECT_EQ(f.i32("b"), (std::vector<std::int32_t>{7}));
  EXPECT_EQ(f.metadata().at("k"), "v");
  EXPECT_THROW(f.f32("b"), SafetensorsError);  // wrong dtype
  EXPECT_THROW(f.f32("missing"), SafetensorsError);
}

TEST(Safetensors, RefusesMalformedImages) {
  expect_refused({1, 2, 3}, "shorter than");
  auto long_header = image("{}", 0);
  long_header[0] = 200;
  expect_refused(long_header, "runs past the end");
  expect_refused(image("{not json", 0), "not valid JSON");
  expect_refused(image("[1,2]", 0), "not a JSON object");
  expect_refused(image(R"({"a":{"dtype":"F33","shape":[1],"data_offsets":[0,4]}})", 4), "unknown dtype");
  expect_refused(image(R"({"a":{"dtype":"F32","shape":[-1],"data_offsets":[0,4]}})", 4), "not a non-negative integer");
  expect_refused(image(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,8]}})", 4), "outside the data section");
  expect_refused(image(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[4,0]}})", 4), "outside the data section");
  expect_refused(image(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,4]}})", 4), "need 8");
  expect_refused(image(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},)"
                       R"("b":{"dtype":"F32","shape":[1],"data_offsets":[2,6]}})",
                       6),
                 "overlap");
  expect_refused(image(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})", 8), "gap");
  expect_refused(image(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]}})", 6), "belong to no tensor");
  expect_refused(image(R"({"a":{"dtype":"F32","shape":[1]}})", 4), "data_offsets");
  expect_refused(image(R"({"__metadata__":{"k":1}})", 0), "not a string");
}

// Spec files: the committed ones load; edited copies fail on the edited field.
class SpecFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("trajmicro_spec_") + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ifstream in(test::source_dir() / "codegen" / "specs" / "mcsgcn_sdd_official.json");
    spec_ = nlohmann::json::parse(in);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const nlohmann::json& j) {
    const auto path = dir_ / "spec.json";
    std::ofstream(path) << j.dump();
    return path;
  }
  void expect_spec_refused(const nlohmann::json& j, const std::string& needle) {
    try {
      SgcnSpec::load(write(j));
      ADD_FAILURE() << "accepted a spec that should fail with '" << needle << "'";
    } catch (const SpecError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }

  std::filesystem::path dir_;
  nlohmann::json spec_;
};

TEST_F(SpecFiles, CommittedSpecsLoad) {
  const SgcnSpec official = SgcnSpec::load(test::source_dir() / "codegen" / "specs" / "mcsgcn_sdd_official.json");
  EXPECT_TRUE(official.class_features);
  EXPECT_EQ(official.mask, host::MaskKind::kAdaptive);
  EXPECT_EQ(official.coordinate_divisor, 10.0f);
  EXPECT_EQ(official.unused_tensors.size(), 4u);
  const SgcnSpec ours = SgcnSpec::load(test::source_dir() / "weights" / "sgcn_eth.json");
  EXPECT_FALSE(ours.class_features);
  EXPECT_EQ(ours.mask, host::MaskKind::kFixed);
  EXPECT_EQ(ours.weights, test::source_dir() / "weights" / "sgcn_eth.safetensors");
  // The released checkpoint stores 27,673 values (docs/models.md); the forward uses all but the two
  // unused 'embedding' layers (8 -> 64 spatial, 9 -> 64 temporal).
  std::int64_t used = 0;
  for (const auto& [name, shape] : official.tensors) {
    std::int64_t n = 1;
    for (auto d : shape) n *= d;
    used += n;
  }
  EXPECT_EQ(used, 27673 - (64 * 8 + 64) - (64 * 9 + 64));
}

TEST_F(SpecFiles, RefusesBadSpecs) {
  auto j = spec_;
  j["format"] = "other";
  expect_spec_refused(j, "format");
  j = spec_;
  j["config"]["heads"] = 8;
  expect_spec_refused(j, "config.heads must be 4");
  j = spec_;
  j["config"]["mask"] = "binary";
  expect_spec_refused(j, "config.mask");
  j = spec_;
  j["tensors"].erase("output.bias");
  expect_spec_refused(j, "lacks 'output.bias'");
  j = spec_;
  j["tensors"]["output.bias"] = {6};
  expect_spec_refused(j, "expected [5]");
  j = spec_;
  j["tensors"]["extra.weight"] = {1};
  expect_spec_refused(j, "'extra.weight', which the architecture does not use");
  j = spec_;
  j["sha256"] = "ABC";
  expect_spec_refused(j, "sha256");
  // A divisor the generated header cannot state as a normal float is refused too (it once
  // became 0x0p+0f at 1e-50 and a denormal at 1e-40).
  for (double bad : {0.0, -1.0, 1e-50, 1e-40, 1e-7, 2e6}) {
    j = spec_;
    j["coordinate_divisor"] = bad;
    expect_spec_refused(j, "coordinate_divisor must be in [1e-6, 1e6]");
  }
  // The input range is required: the longest observed step the model accepts, from its data.
  j = spec_;
  j.erase("input_range");
  expect_spec_refused(j, "needs an object 'input_range'");
  j = spec_;
  j["input_range"].erase("max_step");
  expect_spec_refused(j, "input_range.max_step");
  for (double bad : {0.0, -1.0, 3e6}) {
    j = spec_;
    j["input_range"]["max_step"] = bad;
    expect_spec_refused(j, "input_range.max_step must be in (0, 2e6]");
  }
  j = spec_;
  j["stored_names"]["nothing"] = "x";
  expect_spec_refused(j, "stored_names maps 'nothing'");
  std::ofstream(dir_ / "broken.json") << "{";
  EXPECT_THROW(SgcnSpec::load(dir_ / "broken.json"), SpecError);
  EXPECT_THROW(SgcnSpec::load(dir_ / "absent.json"), SpecError);
}

// Weights that do not fit their spec are refused: an unlisted stored tensor, a wrong dtype.
TEST_F(SpecFiles, RefusesWeightsThatDoNotFit) {
  const SgcnSpec spec = SgcnSpec::load(test::source_dir() / "weights" / "sgcn_eth.json");
  const SafetensorsFile real = SafetensorsFile::load(spec.weights);
  EXPECT_NO_THROW(host::load_sgcn_weights(spec, real));
  // Rebuild the file with one extra tensor, then with one tensor stored as I32.
  for (const bool extra : {true, false}) {
    nlohmann::json header;
    std::vector<unsigned char> data;
    for (const auto& [name, info] : real.tensors()) {
      const auto values = real.f32(name);
      const std::size_t begin = data.size();
      data.resize(begin + values.size() * 4);
      std::memcpy(data.data() + begin, values.data(), values.size() * 4);
      const bool retype = !extra && name == "output.bias";
      header[name] = {{"dtype", retype ? "I32" : "F32"}, {"shape", info.shape}, {"data_offsets", {begin, data.size()}}};
    }
    if (extra) {
      header["stray.weight"] = {{"dtype", "F32"}, {"shape", {1}}, {"data_offsets", {data.size(), data.size() + 4}}};
      data.resize(data.size() + 4);
    }
    auto bytes = image(header.dump(), data.size());
    std::copy(data.begin(), data.end(), bytes.end() - static_cast<std::ptrdiff_t>(data.size()));
    const SafetensorsFile edited = SafetensorsFile::parse(bytes, "edited");
    try {
      host::load_sgcn_weights(spec, edited);
      ADD_FAILURE() << "accepted weights that do not fit";
    } catch (const SpecError& e) {
      EXPECT_NE(std::string(e.what()).find(extra ? "neither maps nor lists" : "not F32"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace trajmicro
