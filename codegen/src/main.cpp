// trajmicro-codegen: model spec + safetensors weights -> static-allocation C++17 forward pass.
//   trajmicro-codegen --spec S.json [--weights W.safetensors] --max-agents M --name N --out-dir D
//                     [--kernels fast|ref] [--c-samples K] [--report]   (fast: the default, as CMake's)
// Writes D/N.hpp, D/N.cpp and D/N_c.h (the C interface), only when their contents change, so a
// rebuild stays incremental. The spec's "model" field picks the family (codegen/models/<family>).
// Refuses, with a message naming the problem, a malformed spec or weights file, weights whose
// sha256 differs from the spec's, a MaxAgents outside the supported range and non-finite weights.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "trajmicro/codegen/emit.hpp"
#include "trajmicro/codegen/family.hpp"
#include "trajmicro/host/model_spec.hpp"
#include "trajmicro/host/sha256.hpp"

namespace fs = std::filesystem;
using namespace trajmicro;

namespace {

void write_if_changed(const fs::path& path, const std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (in) {
    std::ostringstream old;
    old << in.rdbuf();
    if (old.str() == text) return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw codegen::CodegenError("cannot write " + path.string());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"trajmicro-codegen: generates a static-allocation C++ forward pass from a model spec and its weights"};
  std::string spec_path, weights_path, name, out_dir, kernels = "fast";
  int max_agents = 0;
  int c_samples = 20;
  bool report = false;
  app.add_option("--spec", spec_path, "model spec JSON")->required();
  app.add_option("--weights", weights_path, "safetensors weights (default: the spec's \"weights\")");
  app.add_option("--max-agents", max_agents, "compile-time agent capacity")->required();
  app.add_option("--name", name, "C++ namespace and file stem of the generated model")->required();
  app.add_option("--out-dir", out_dir, "folder for <name>.hpp and <name>.cpp")->required();
  app.add_option("--kernels", kernels,
                 "kernel set the code calls: fast (hand-tuned; the default, as trajmicro_add_model's) or ref "
                 "(the scalar references)")
      ->capture_default_str()
      ->check(CLI::IsMember({"ref", "fast"}));
  app.add_option("--c-samples", c_samples, "sample capacity of the C interface's prediction struct (default 20)");
  app.add_flag("--report", report, "print the footprint and FLOP summary");
  CLI11_PARSE(app, argc, argv);
  try {
    // The family is the one that reads the spec's "model"; the weights must be the spec's.
    const host::ModelSpec header = host::ModelSpec::load(spec_path);
    const codegen::Family& family = codegen::family_for_model(header.model);
    const fs::path weights_file = weights_path.empty() ? header.weights : fs::path(weights_path);
    const std::string digest = host::sha256_of_file(weights_file);
    if (digest != header.sha256) {
      throw codegen::CodegenError(weights_file.string() + " has sha256 " + digest + ", but " + spec_path + " expects " +
                                  header.sha256 + ": these are not the weights the spec describes");
    }
    const std::unique_ptr<codegen::ModelSource> source = family.load(spec_path, weights_file);
    codegen::EmitOptions options;
    options.name = name;
    options.max_agents = max_agents;
    options.kernels = kernels;
    options.c_max_samples = c_samples;
    options.spec_label = fs::path(spec_path).filename().string();
    options.weights_label = weights_file.filename().string();
    options.weights_sha256 = header.sha256;
    const codegen::GeneratedFiles files = codegen::emit_model(*source, options);
    fs::create_directories(out_dir);
    write_if_changed(fs::path(out_dir) / (name + ".hpp"), files.header);
    write_if_changed(fs::path(out_dir) / (name + ".cpp"), files.source);
    write_if_changed(fs::path(out_dir) / (name + "_c.h"), files.c_header);
    if (report) std::fputs(files.report.c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trajmicro-codegen: %s\n", e.what());
    return 1;
  }
  return 0;
}
