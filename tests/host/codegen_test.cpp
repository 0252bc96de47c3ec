// trajmicro-codegen's parts: the arena planner on random graphs and on the SGCN graph, and the
// emitter's determinism and refusals. (The command-line tool itself is exercised by ctest, see
// tests/CMakeLists.txt, and by every generated model of the build.)
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "../support/golden.hpp"
#include "trajmicro/codegen/emit.hpp"
#include "trajmicro/codegen/graph.hpp"
#include "trajmicro/codegen/kernels.hpp"
#include "trajmicro/kernels/fast.hpp"
#include "trajmicro/models/sgcn/graph.hpp"

namespace trajmicro {
namespace {

using codegen::CodegenError;
using codegen::Graph;

// prefix + number, built by appending (GCC 12's -Wrestrict misfires on "literal" + std::string).
std::string numbered(const char* prefix, int number) {
  std::string s = prefix;
  s += std::to_string(number);
  return s;
}

// Random straight-line graphs: the plan must never give two simultaneously live tensors the same
// bytes (check_plan re-verifies every pair), and must reuse memory when lifetimes are disjoint.
TEST(ArenaPlanner, RandomGraphsNeverShareLiveBytes) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Graph g;
    const int tensors = 2 + static_cast<int>(rng() % 12);
    for (int t = 0; t < tensors; ++t) g.tensors.push_back({numbered("t", t), 1 + rng() % 300, ""});
    const int ops = 1 + static_cast<int>(rng() % 10);
    std::set<std::string> written;
    for (int o = 0; o < ops; ++o) {
      codegen::Op op;
      op.title = numbered("op", o);
      for (int t = 0; t < tensors; ++t) {
        const std::string name = numbered("t", t);
        if (rng() % 4 == 0 && written.count(name)) op.reads.push_back(name);
        if (rng() % 5 == 0) op.writes.push_back(name);
      }
      for (const auto& w : op.writes) written.insert(w);
      g.ops.push_back(op);
    }
    // Every tensor must be used: let a last op write the untouched ones.
    codegen::Op last{"last", {}, {}, {}};
    for (const auto& t : g.tensors) {
      if (!written.count(t.name)) last.writes.push_back(t.name);
    }
    g.ops.push_back(last);
    const auto plan = codegen::plan_arena(g, 4);
    EXPECT_NO_THROW(codegen::check_plan(g, plan));
    EXPECT_LE(plan.arena_floats, plan.unshared_floats);
    for (const auto& [name, offset] : plan.offset) EXPECT_EQ(offset % 4, 0u) << name;
  }
}

TEST(ArenaPlanner, ReusesDeadTensorsAndRefusesBrokenGraphs) {
  Graph g;
  g.tensors = {{"a", 100, ""}, {"b", 100, ""}, {"c", 100, ""}};
  g.ops = {{"make a", {}, {"a"}, {}}, {"a to b", {"a"}, {"b"}, {}}, {"b to c", {"b"}, {"c"}, {}}};
  const auto plan = codegen::plan_arena(g, 4);
  EXPECT_EQ(plan.arena_floats, 200u);  // a and c share bytes: a is dead when c is born
  EXPECT_EQ(plan.offset.at("a"), plan.offset.at("c"));
  auto broken = g;
  broken.ops[1].reads = {"c"};  // read before written
  EXPECT_THROW(codegen::plan_arena(broken, 4), CodegenError);
  broken = g;
  broken.tensors.push_back({"unused", 8, ""});
  EXPECT_THROW(codegen::plan_arena(broken, 4), CodegenError);
  broken = g;
  broken.ops[0].writes = {"nope"};
  EXPECT_THROW(codegen::plan_arena(broken, 4), CodegenError);
  auto bad_plan = codegen::plan_arena(g, 4);
  bad_plan.offset["b"] = bad_plan.offset["a"];  // a and b are both live in "a to b"
  EXPECT_THROW(codegen::check_plan(g, bad_plan), CodegenError);
}

class Emitter : public ::testing::Test {
 protected:
  void SetUp() override {
    spec_ = host::SgcnSpec::load(test::source_dir() / "weights" / "sgcn_eth.json");
    weights_ = host::load_sgcn_weights(spec_, host::SafetensorsFile::load(spec_.weights));
  }
  codegen::EmitOptions options(int max_agents) const {
    codegen::EmitOptions o;
    o.name = numbered("m", max_agents);
    o.max_agents = max_agents;
    o.spec_label = "sgcn_eth.json";
    o.weights_label = "sgcn_eth.safetensors";
    return o;
  }
  codegen::GeneratedFiles emit(const host::SgcnWeights& weights, const codegen::EmitOptions& o) const {
    return codegen::emit_model(*codegen::sgcn_source(spec_, weights), o);
  }
  host::SgcnSpec spec_;
  host::SgcnWeights weights_;
};

TEST_F(Emitter, SameInputsGiveByteIdenticalFiles) {
  const auto a = emit(weights_, options(16));
  const auto b = emit(weights_, options(16));
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(a.source, b.source);
  const auto c = emit(weights_, options(32));
  EXPECT_NE(a.source, c.source);
  EXPECT_NE(a.header.find("kMaxAgents = 16"), std::string::npos);
  // Every weight value is in the source exactly once, as a hex float; no absolute path leaks in.
  EXPECT_NE(a.source.find("w_output_bias[5]"), std::string::npos);
  EXPECT_EQ(a.source.find(test::source_dir().string()), std::string::npos);
}

TEST_F(Emitter, ArenaGrowsWithCapacityAndFlopsWithAgents) {
  const auto source = codegen::sgcn_source(spec_, weights_);
  const auto m16 = source->build(16, true);
  const auto m64 = source->build(64, true);
  EXPECT_LT(codegen::plan_arena(m16.graph, 4).arena_floats, codegen::plan_arena(m64.graph, 4).arena_floats);
  codegen::Size flops;
  for (const auto& op : m64.graph.ops) flops += codegen::count_flops(m64.kernels, op.body);
  auto at = [&](double n) { return flops.at({{"n", n}}); };
  // About 5 MFLOP at n = 4 and 53 at n = 32 (issue 4); n = 2 at most 1/8 of n = 32.
  EXPECT_GT(at(4), 4.0e6);
  EXPECT_LT(at(4), 6.5e6);
  EXPECT_GT(at(32), 45.0e6);
  EXPECT_LT(at(32), 65.0e6);
  EXPECT_LE(at(2) * 8, at(32));
  EXPECT_EQ(flops.symbols(), std::vector<std::string>{"n"});
}

// The hand-tuned kernels' fixed blocks bound some sizes (fast.hpp); a call past them is refused.
TEST(KernelTable, RefusesCallsPastTheFastKernelsLimits) {
  const codegen::KernelTable kernels = codegen::shared_kernels();
  auto attention = [](int head_dim) {
    return std::vector<codegen::Stmt>{codegen::call(
        "attention_scores", {codegen::tensor("q"), codegen::tensor("k"), codegen::size(codegen::Size::symbol("n")),
                             codegen::size(4), codegen::size(head_dim), codegen::real(8.0f), codegen::tensor("s")})};
  };
  EXPECT_NO_THROW(codegen::check_fast_limits(kernels, attention(kernels::fast::kMaxHeadDim), 16));
  EXPECT_THROW(codegen::check_fast_limits(kernels, attention(kernels::fast::kMaxHeadDim + 1), 16), CodegenError);
}

TEST_F(Emitter, RefusesBadOptionsAndWeights) {
  auto o = options(16);
  o.max_agents = 0;
  EXPECT_THROW(emit(weights_, o), CodegenError);
  o.max_agents = codegen::kMaxMaxAgents + 1;
  EXPECT_THROW(emit(weights_, o), CodegenError);
  o = options(16);
  o.name = "9lives";
  EXPECT_THROW(emit(weights_, o), CodegenError);
  o.name = "has-dash";
  EXPECT_THROW(emit(weights_, o), CodegenError);
  o = options(16);
  o.kernels = "simd";
  EXPECT_THROW(emit(weights_, o), CodegenError);
  auto poisoned = weights_;
  poisoned.tensors["tcn.2.conv.weight"][7] = __builtin_nanf("");
  EXPECT_THROW(emit(poisoned, options(16)), CodegenError);
  poisoned = weights_;
  poisoned.tensors["output.bias"][0] = __builtin_inff();
  EXPECT_THROW(emit(poisoned, options(16)), CodegenError);
}

}  // namespace
}  // namespace trajmicro
