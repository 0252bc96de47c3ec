#include "trajmicro/codegen/graph.hpp"

#include <algorithm>
#include <set>

namespace trajmicro::codegen {
namespace {

std::size_t align_up(std::size_t v, std::size_t a) { return (v + a - 1) / a * a; }
bool overlaps(const Lifetime& a, const Lifetime& b) { return a.first <= b.last && b.first <= a.last; }

}  // namespace

const Tensor& Graph::tensor(const std::string& name) const {
  for (const auto& t : tensors) {
    if (t.name == name) return t;
  }
  throw CodegenError("graph has no tensor '" + name + "'");
}

Flops Graph::total_flops() const {
  Flops f;
  for (const auto& op : ops) f += op.flops;
  return f;
}

std::map<std::string, Lifetime> tensor_lifetimes(const Graph& graph) {
  std::map<std::string, Lifetime> life;
  std::set<std::string> names;
  for (const auto& t : graph.tensors) {
    if (!names.insert(t.name).second) throw CodegenError("tensor '" + t.name + "' declared twice");
    if (t.floats == 0) throw CodegenError("tensor '" + t.name + "' has no size");
  }
  std::set<std::string> written;
  for (int i = 0; i < static_cast<int>(graph.ops.size()); ++i) {
    const Op& op = graph.ops[static_cast<std::size_t>(i)];
    auto touch = [&](const std::string& name) {
      if (!names.count(name)) throw CodegenError("op '" + op.title + "' uses undeclared tensor '" + name + "'");
      Lifetime& l = life[name];
      if (l.first < 0) l.first = i;
      l.last = i;
    };
    for (const auto& r : op.reads) {
      if (!written.count(r)) throw CodegenError("op '" + op.title + "' reads '" + r + "' before any op writes it");
      touch(r);
    }
    for (const auto& w : op.writes) {
      touch(w);
      written.insert(w);
    }
  }
  for (const auto& name : names) {
    if (!life.count(name)) throw CodegenError("tensor '" + name + "' is never used");
  }
  return life;
}

MemoryPlan plan_arena(const Graph& graph, std::size_t align_floats) {
  if (align_floats == 0) throw CodegenError("alignment must be positive");
  MemoryPlan plan;
  plan.align_floats = align_floats;
  plan.lifetime = tensor_lifetimes(graph);
  std::vector<const Tensor*> order;
  for (const auto& t : graph.tensors) order.push_back(&t);
  std::sort(order.begin(), order.end(), [&](const Tensor* a, const Tensor* b) {
    if (a->floats != b->floats) return a->floats > b->floats;
    const int fa = plan.lifetime[a->name].first, fb = plan.lifetime[b->name].first;
    if (fa != fb) return fa < fb;
    return a->name < b->name;
  });
  std::vector<const Tensor*> placed;
  for (const Tensor* t : order) {
    const Lifetime& life = plan.lifetime[t->name];
    // Busy intervals of the placed tensors that are alive at the same time, by start offset.
    std::vector<std::pair<std::size_t, std::size_t>> busy;
    for (const Tensor* p : placed) {
      if (overlaps(life, plan.lifetime[p->name])) busy.emplace_back(plan.offset[p->name], plan.offset[p->name] + p->floats);
    }
    std::sort(busy.begin(), busy.end());
    std::size_t at = 0;
    for (const auto& [begin, end] : busy) {
      if (at + t->floats <= begin) break;
      at = std::max(at, align_up(end, align_floats));
    }
    plan.offset[t->name] = at;
    plan.arena_floats = std::max(plan.arena_floats, align_up(at + t->floats, align_floats));
    plan.unshared_floats += align_up(t->floats, align_floats);
    placed.push_back(t);
  }
  // The op where the live set is largest: what holds the arena size.
  std::size_t peak = 0;
  for (int i = 0; i < static_cast<int>(graph.ops.size()); ++i) {
    std::size_t live = 0;
    std::vector<const Tensor*> here;
    for (const auto& t : graph.tensors) {
      const Lifetime& l = plan.lifetime[t.name];
      if (l.first <= i && i <= l.last) {
        live += t.floats;
        here.push_back(&t);
      }
    }
    if (live > peak) {
      peak = live;
      plan.peak_op = graph.ops[static_cast<std::size_t>(i)].title;
      std::stable_sort(here.begin(), here.end(), [](const Tensor* a, const Tensor* b) { return a->floats > b->floats; });
      plan.peak_tensors.clear();
      for (const Tensor* t : here) plan.peak_tensors.push_back(t->name);
    }
  }
  check_plan(graph, plan);
  return plan;
}

void check_plan(const Graph& graph, const MemoryPlan& plan) {
  for (std::size_t a = 0; a < graph.tensors.size(); ++a) {
    const Tensor& ta = graph.tensors[a];
    const std::size_t oa = plan.offset.at(ta.name);
    if (oa % plan.align_floats != 0) throw CodegenError("tensor '" + ta.name + "' is misaligned");
    if (oa + ta.floats > plan.arena_floats) throw CodegenError("tensor '" + ta.name + "' runs past the arena");
    for (std::size_t b = a + 1; b < graph.tensors.size(); ++b) {
      const Tensor& tb = graph.tensors[b];
      const std::size_t ob = plan.offset.at(tb.name);
      const bool share_bytes = oa < ob + tb.floats && ob < oa + ta.floats;
      if (share_bytes && overlaps(plan.lifetime.at(ta.name), plan.lifetime.at(tb.name))) {
        throw CodegenError("tensors '" + ta.name + "' and '" + tb.name + "' are alive together but share arena bytes");
      }
    }
  }
}

}  // namespace trajmicro::codegen
