#include "trajmicro/models/sgcn/spec.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <set>

namespace trajmicro::host {
namespace {

using Shape = std::vector<std::int64_t>;

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw SpecError(path.string() + ": " + what);
}

std::string shape_text(const Shape& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

}  // namespace

std::vector<std::pair<std::string, Shape>> sgcn_parameters(bool class_features) {
  const std::int64_t w = kSgcnWidth, h = kSgcnHeads, g = kSgcnGcnWidth, t = 8, p = 12;
  const std::int64_t x_features = class_features ? 8 : 2;  // (dx, dy[, one-hot])
  std::vector<std::pair<std::string, Shape>> out;
  for (const char* branch : {"spatial_attn", "temporal_attn"}) {
    const std::string b = branch;
    out.push_back({b + ".motion_embed.weight", {w, b == "spatial_attn" ? 2 : 3}});
    out.push_back({b + ".motion_embed.bias", {w}});
    if (class_features) {
      out.push_back({b + ".class_embed.weight", {w, 6}});
      out.push_back({b + ".class_embed.bias", {w}});
    }
    out.push_back({b + ".query.weight", {w, w}});
    out.push_back({b + ".query.bias", {w}});
    out.push_back({b + ".key.weight", {w, w}});
    out.push_back({b + ".key.bias", {w}});
  }
  out.push_back({"fusion_conv.weight", {t, t, 1, 1}});
  out.push_back({"fusion_conv.bias", {t}});
  out.push_back({"fusion_prelu.weight", {1}});
  for (const char* stack : {"spatial_mask_layers", "temporal_mask_layers"}) {
    for (int l = 0; l < kSgcnMaskLayers; ++l) {
      const std::string b = std::string(stack) + "." + std::to_string(l);
      out.push_back({b + ".conv3x1.weight", {h, h, 3, 1}});
      out.push_back({b + ".conv1x3.weight", {h, h, 1, 3}});
      out.push_back({b + ".conv1x3.bias", {h}});
      out.push_back({b + ".prelu.weight", {1}});
    }
  }
  for (const char* layer : {"gcn_st_spatial", "gcn_st_temporal", "gcn_ts_temporal", "gcn_ts_spatial"}) {
    const std::string b = layer;
    const bool first = b == "gcn_st_spatial" || b == "gcn_ts_temporal";
    out.push_back({b + ".linear.weight", {g, first ? x_features : g}});
    out.push_back({b + ".prelu.weight", {1}});
  }
  out.push_back({"head_mix.weight", {h, h, 1, 1}});
  for (int l = 0; l < kSgcnTcnLayers; ++l) {
    const std::string b = "tcn." + std::to_string(l);
    out.push_back({b + ".conv.weight", {p, l == 0 ? t : p, 3, 3}});
    out.push_back({b + ".conv.bias", {p}});
    out.push_back({b + ".prelu.weight", {1}});
  }
  out.push_back({"output.weight", {5, g}});
  out.push_back({"output.bias", {5}});
  return out;
}

const std::string& SgcnSpec::stored_name(const std::string& name) const {
  const auto it = stored_names.find(name);
  return it == stored_names.end() ? name : it->second;
}

SgcnSpec SgcnSpec::load(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    fail(path, std::string("not valid JSON: ") + e.what());
  }
  auto need = [&](const nlohmann::json& obj, const char* key, auto check, const char* kind) -> const nlohmann::json& {
    if (!obj.is_object() || !obj.contains(key) || !check(obj[key])) fail(path, std::string("needs ") + kind + " '" + key + "'");
    return obj[key];
  };
  const auto is_string = [](const nlohmann::json& v) { return v.is_string(); };
  const auto is_int = [](const nlohmann::json& v) { return v.is_number_integer(); };
  const auto is_bool = [](const nlohmann::json& v) { return v.is_boolean(); };
  const auto is_number = [](const nlohmann::json& v) { return v.is_number(); };
  const auto is_object = [](const nlohmann::json& v) { return v.is_object(); };

  if (need(j, "format", is_string, "a string") != "trajmicro-model-spec") fail(path, "format is not trajmicro-model-spec");
  if (need(j, "version", is_int, "an integer") != 1) fail(path, "only spec version 1 is understood");
  SgcnSpec spec;
  spec.path = path;
  spec.model = need(j, "model", is_string, "a string").get<std::string>();
  if (spec.model != "sgcn" && spec.model != "multiclass-sgcn") fail(path, "model '" + spec.model + "' is not sgcn or multiclass-sgcn");
  const auto& config = need(j, "config", is_object, "an object");
  spec.class_features = need(config, "class_features", is_bool, "a boolean").get<bool>();
  const std::string mask = need(config, "mask", is_string, "a string").get<std::string>();
  if (mask != "fixed" && mask != "adaptive") fail(path, "config.mask '" + mask + "' is not fixed or adaptive");
  spec.mask = mask == "fixed" ? MaskKind::kFixed : MaskKind::kAdaptive;
  const std::pair<const char*, int> fixed[] = {{"obs_len", 8},      {"pred_len", 12},        {"heads", kSgcnHeads},
                                               {"width", kSgcnWidth}, {"gcn_width", kSgcnGcnWidth},
                                               {"mask_layers", kSgcnMaskLayers}, {"tcn_layers", kSgcnTcnLayers}};
  for (const auto& [key, value] : fixed) {
    if (need(config, key, is_int, "an integer") != value) {
      fail(path, std::string("config.") + key + " must be " + std::to_string(value) + " (the architecture the kernels implement)");
    }
  }
  const double divisor = need(j, "coordinate_divisor", is_number, "a number").get<double>();
  if (!(divisor > 0.0 && divisor < 1e6)) fail(path, "coordinate_divisor must be positive");
  spec.coordinate_divisor = static_cast<float>(divisor);
  spec.weights = path.parent_path() / need(j, "weights", is_string, "a string").get<std::string>();
  spec.sha256 = need(j, "sha256", is_string, "a string").get<std::string>();
  if (spec.sha256.size() != 64 || spec.sha256.find_first_not_of("0123456789abcdef") != std::string::npos) {
    fail(path, "sha256 must be 64 lowercase hex digits");
  }
  for (const auto& [name, shape] : need(j, "tensors", is_object, "an object").items()) {
    Shape s;
    if (!shape.is_array()) fail(path, "tensors." + name + " is not a shape array");
    for (const auto& d : shape) {
      if (!d.is_number_unsigned()) fail(path, "tensors." + name + " has a bad dimension");
      s.push_back(d.get<std::int64_t>());
    }
    spec.tensors.emplace_back(name, std::move(s));
  }
  if (j.contains("stored_names")) {
    for (const auto& [name, stored] : need(j, "stored_names", is_object, "an object").items()) {
      if (!stored.is_string()) fail(path, "stored_names." + name + " is not a string");
      spec.stored_names[name] = stored.get<std::string>();
    }
  }
  if (j.contains("unused_tensors")) {
    if (!j["unused_tensors"].is_array()) fail(path, "unused_tensors is not an array");
    for (const auto& u : j["unused_tensors"]) {
      if (!u.is_string()) fail(path, "unused_tensors holds a non-string");
      spec.unused_tensors.push_back(u.get<std::string>());
    }
  }
  // The spec's tensor list must be the architecture's, shape for shape.
  const auto expected = sgcn_parameters(spec.class_features);
  std::map<std::string, Shape> declared(spec.tensors.begin(), spec.tensors.end());
  for (const auto& [name, shape] : expected) {
    const auto it = declared.find(name);
    if (it == declared.end()) fail(path, "tensors lacks '" + name + "'");
    if (it->second != shape) fail(path, "tensors." + name + " is " + shape_text(it->second) + ", expected " + shape_text(shape));
  }
  if (declared.size() != expected.size()) {
    for (const auto& entry : declared) {
      const std::string& name = entry.first;
      if (std::none_of(expected.begin(), expected.end(), [&](const auto& e) { return e.first == name; })) {
        fail(path, "tensors has '" + name + "', which the architecture does not use");
      }
    }
  }
  for (const auto& [name, stored] : spec.stored_names) {
    if (!declared.count(name)) fail(path, "stored_names maps '" + name + "', which is not in tensors");
  }
  return spec;
}

const std::vector<float>& SgcnWeights::operator[](const std::string& name) const {
  const auto it = tensors.find(name);
  if (it == tensors.end()) throw SpecError("weights have no tensor '" + name + "'");
  return it->second;
}

std::size_t SgcnWeights::parameter_count() const {
  std::size_t n = 0;
  for (const auto& [name, values] : tensors) n += values.size();
  return n;
}

SgcnWeights load_sgcn_weights(const SgcnSpec& spec, const SafetensorsFile& file) {
  SgcnWeights w;
  w.class_features = spec.class_features;
  w.mask = spec.mask;
  std::set<std::string> used;
  for (const auto& [name, shape] : spec.tensors) {
    const std::string& stored = spec.stored_name(name);
    if (!file.contains(stored)) fail(spec.path, "weights file " + file.source() + " lacks '" + stored + "'");
    const TensorInfo& info = file.info(stored);
    if (info.dtype != "F32") fail(spec.path, "'" + stored + "' is " + info.dtype + ", not F32");
    if (info.shape != shape) {
      fail(spec.path, "'" + stored + "' is " + shape_text(info.shape) + " in " + file.source() + ", spec says " + shape_text(shape));
    }
    w.tensors[name] = file.f32(stored);
    used.insert(stored);
  }
  const std::set<std::string> unused(spec.unused_tensors.begin(), spec.unused_tensors.end());
  for (const auto& u : unused) {
    if (!file.contains(u)) fail(spec.path, "unused_tensors lists '" + u + "', which the weights file lacks");
  }
  for (const auto& [stored, info] : file.tensors()) {
    if (!used.count(stored) && !unused.count(stored)) {
      fail(spec.path, "weights file " + file.source() + " holds '" + stored + "', which the spec neither maps nor lists as unused");
    }
  }
  return w;
}

}  // namespace trajmicro::host
