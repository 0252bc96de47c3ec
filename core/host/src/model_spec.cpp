#include "trajmicro/host/model_spec.hpp"

#include <algorithm>
#include <fstream>
#include <set>

namespace trajmicro::host {

std::string shape_text(const Shape& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

void ModelSpec::fail(const std::string& what) const { throw SpecError(path.string() + ": " + what); }

const std::string& ModelSpec::stored_name(const std::string& name) const {
  const auto it = stored_names.find(name);
  return it == stored_names.end() ? name : it->second;
}

ModelSpec ModelSpec::load(const std::filesystem::path& path) {
  ModelSpec spec;
  spec.path = path;
  std::ifstream in(path);
  if (!in) spec.fail("cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    spec.fail(std::string("not valid JSON: ") + e.what());
  }
  auto need = [&](const char* key, auto check, const char* kind) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key) || !check(j[key]))
      spec.fail(std::string("needs ") + kind + " '" + key + "'");
    return j[key];
  };
  const auto is_string = [](const nlohmann::json& v) { return v.is_string(); };
  const auto is_int = [](const nlohmann::json& v) { return v.is_number_integer(); };
  const auto is_number = [](const nlohmann::json& v) { return v.is_number(); };
  const auto is_object = [](const nlohmann::json& v) { return v.is_object(); };

  if (need("format", is_string, "a string") != "trajmicro-model-spec") spec.fail("format is not trajmicro-model-spec");
  if (need("version", is_int, "an integer") != 1) spec.fail("only spec version 1 is understood");
  spec.model = need("model", is_string, "a string").get<std::string>();
  spec.config = need("config", is_object, "an object");
  const double divisor = need("coordinate_divisor", is_number, "a number").get<double>();
  // A normal float well inside float's range: the generated header states it as a float, and the
  // model and the metrics divide and multiply by it.
  if (!(divisor >= 1e-6 && divisor <= 1e6)) spec.fail("coordinate_divisor must be in [1e-6, 1e6]");
  spec.coordinate_divisor = static_cast<float>(divisor);
  // The longest observed step (|dx| or |dy|, model units) the forward accepts: derived from the
  // training data (training/trajmicro_train/input_range.py); at most the 2e6 two in-range points
  // can be apart.
  const auto& range = need("input_range", is_object, "an object");
  if (!range.contains("max_step") || !range["max_step"].is_number()) spec.fail("needs a number 'input_range.max_step'");
  const double max_step = range["max_step"].get<double>();
  if (!(max_step > 0.0 && max_step <= 2e6)) spec.fail("input_range.max_step must be in (0, 2e6]");
  spec.max_step = static_cast<float>(max_step);
  spec.weights = path.parent_path() / need("weights", is_string, "a string").get<std::string>();
  spec.sha256 = need("sha256", is_string, "a string").get<std::string>();
  if (spec.sha256.size() != 64 || spec.sha256.find_first_not_of("0123456789abcdef") != std::string::npos) {
    spec.fail("sha256 must be 64 lowercase hex digits");
  }
  for (const auto& [name, shape] : need("tensors", is_object, "an object").items()) {
    Shape s;
    if (!shape.is_array()) spec.fail("tensors." + name + " is not a shape array");
    for (const auto& d : shape) {
      if (!d.is_number_unsigned()) spec.fail("tensors." + name + " has a bad dimension");
      s.push_back(d.get<std::int64_t>());
    }
    spec.tensors.emplace_back(name, std::move(s));
  }
  if (j.contains("stored_names")) {
    for (const auto& [name, stored] : need("stored_names", is_object, "an object").items()) {
      if (!stored.is_string()) spec.fail("stored_names." + name + " is not a string");
      spec.stored_names[name] = stored.get<std::string>();
    }
  }
  if (j.contains("unused_tensors")) {
    if (!j["unused_tensors"].is_array()) spec.fail("unused_tensors is not an array");
    for (const auto& u : j["unused_tensors"]) {
      if (!u.is_string()) spec.fail("unused_tensors holds a non-string");
      spec.unused_tensors.push_back(u.get<std::string>());
    }
  }
  return spec;
}

void ModelSpec::expect_tensors(const TensorShapes& expected) const {
  const std::map<std::string, Shape> declared(tensors.begin(), tensors.end());
  for (const auto& [name, shape] : expected) {
    const auto it = declared.find(name);
    if (it == declared.end()) fail("tensors lacks '" + name + "'");
    if (it->second != shape)
      fail("tensors." + name + " is " + shape_text(it->second) + ", expected " + shape_text(shape));
  }
  for (const auto& entry : declared) {
    const std::string& name = entry.first;
    if (std::none_of(expected.begin(), expected.end(), [&](const auto& e) { return e.first == name; })) {
      fail("tensors has '" + name + "', which the architecture does not use");
    }
  }
  for (const auto& [name, stored] : stored_names) {
    if (!declared.count(name)) fail("stored_names maps '" + name + "', which is not in tensors");
  }
}

int ModelSpec::config_int(const char* key) const {
  if (!config.contains(key) || !config[key].is_number_integer()) fail(std::string("needs an integer '") + key + "'");
  return config[key].get<int>();
}

bool ModelSpec::config_bool(const char* key) const {
  if (!config.contains(key) || !config[key].is_boolean()) fail(std::string("needs a boolean '") + key + "'");
  return config[key].get<bool>();
}

std::string ModelSpec::config_string(const char* key) const {
  if (!config.contains(key) || !config[key].is_string()) fail(std::string("needs a string '") + key + "'");
  return config[key].get<std::string>();
}

const std::vector<float>& ModelWeights::operator[](const std::string& name) const {
  const auto it = tensors.find(name);
  if (it == tensors.end()) throw SpecError("weights have no tensor '" + name + "'");
  return it->second;
}

std::size_t ModelWeights::parameter_count() const {
  std::size_t n = 0;
  for (const auto& [name, values] : tensors) n += values.size();
  return n;
}

ModelWeights load_weights(const ModelSpec& spec, const SafetensorsFile& file) {
  ModelWeights w;
  std::set<std::string> used;
  for (const auto& [name, shape] : spec.tensors) {
    const std::string& stored = spec.stored_name(name);
    if (!file.contains(stored)) spec.fail("weights file " + file.source() + " lacks '" + stored + "'");
    const TensorInfo& info = file.info(stored);
    if (info.dtype != "F32") spec.fail("'" + stored + "' is " + info.dtype + ", not F32");
    if (info.shape != shape) {
      spec.fail("'" + stored + "' is " + shape_text(info.shape) + " in " + file.source() + ", spec says " +
                shape_text(shape));
    }
    w.tensors[name] = file.f32(stored);
    used.insert(stored);
  }
  const std::set<std::string> unused(spec.unused_tensors.begin(), spec.unused_tensors.end());
  for (const auto& u : unused) {
    if (!file.contains(u)) spec.fail("unused_tensors lists '" + u + "', which the weights file lacks");
  }
  for (const auto& [stored, info] : file.tensors()) {
    if (!used.count(stored) && !unused.count(stored)) {
      spec.fail("weights file " + file.source() + " holds '" + stored +
                "', which the spec neither maps nor lists as unused");
    }
  }
  return w;
}

}  // namespace trajmicro::host
