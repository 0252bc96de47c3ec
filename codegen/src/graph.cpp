#include "trajmicro/codegen/graph.hpp"

#include "trajmicro/codegen/kernels.hpp"

#include <algorithm>
#include <set>

namespace trajmicro::codegen {
namespace {

std::size_t align_up(std::size_t v, std::size_t a) { return (v + a - 1) / a * a; }
bool overlaps(const Lifetime& a, const Lifetime& b) { return a.first <= b.last && b.first <= a.last; }

}  // namespace

namespace {

Arg arg_of(Arg::Kind kind, const std::string& name = {}, const Size& value = 0) {
  Arg a;
  a.kind = kind;
  a.name = name;
  a.value = value;
  return a;
}

}  // namespace

Arg tensor(const std::string& name, const Size& offset) { return arg_of(Arg::Kind::kTensor, name, offset); }
Arg weight(const std::string& name, const Size& offset) { return arg_of(Arg::Kind::kWeight, name, offset); }
Arg null() { return arg_of(Arg::Kind::kNull); }
Arg size(const Size& value) { return arg_of(Arg::Kind::kSize, {}, value); }
Arg weight_value(const std::string& name, const Size& index) { return arg_of(Arg::Kind::kWeightValue, name, index); }
Arg scene() { return arg_of(Arg::Kind::kScene); }
Arg conditions() { return arg_of(Arg::Kind::kConditions); }

Arg real(float value) {
  Arg a = arg_of(Arg::Kind::kReal);
  a.real = value;
  return a;
}

Arg flag(bool value) {
  Arg a = arg_of(Arg::Kind::kBool);
  a.flag = value;
  return a;
}

Arg head_slot(const Size& step, const Size& agent) {
  Arg a = arg_of(Arg::Kind::kHeadSlot, {}, step);
  a.agent = agent;
  return a;
}

Call call(const std::string& kernel, std::vector<Arg> args) { return Call{kernel, std::move(args)}; }

Loop loop(const std::string& index, const Size& extent, std::vector<Stmt> body) {
  return Loop{index, extent, std::move(body)};
}

namespace {

bool accepts(Param param, Arg::Kind kind) {
  using K = Arg::Kind;
  switch (param) {
    case Param::kIn: return kind == K::kTensor || kind == K::kWeight || kind == K::kNull;
    case Param::kOut:
    case Param::kInOut: return kind == K::kTensor;
    case Param::kLinearWeight: return kind == K::kWeight;
    case Param::kSize: return kind == K::kSize;
    case Param::kFloat: return kind == K::kReal || kind == K::kWeightValue;
    case Param::kBool: return kind == K::kBool;
    case Param::kScene: return kind == K::kScene;
    case Param::kConditions: return kind == K::kConditions;
    case Param::kHeadSlot: return kind == K::kHeadSlot;
  }
  return false;
}

// Program order: a tensor is one of the op's reads when some call reads it before any call of the
// op has written it.
void collect_uses(const KernelTable& kernels, const std::vector<Stmt>& body, const std::string& title,
                  std::vector<std::string>& reads, std::vector<std::string>& writes) {
  auto note = [](std::vector<std::string>& list, const std::string& name) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  for (const Stmt& s : body) {
    if (s.is_loop) {
      collect_uses(kernels, s.loop.body, title, reads, writes);
      continue;
    }
    const KernelDecl& k = kernels.at(s.call.kernel);
    if (k.params.size() != s.call.args.size()) {
      throw CodegenError("op '" + title + "': " + s.call.kernel + " takes " + std::to_string(k.params.size()) +
                         " arguments, not " + std::to_string(s.call.args.size()));
    }
    for (std::size_t i = 0; i < k.params.size(); ++i) {
      const Arg& a = s.call.args[i];
      const Param p = k.params[i].second;
      if (!accepts(p, a.kind)) {
        throw CodegenError("op '" + title + "': argument '" + k.params[i].first + "' of " + s.call.kernel +
                           " has the wrong kind");
      }
      if (a.kind != Arg::Kind::kTensor) continue;
      const bool written_before = std::find(writes.begin(), writes.end(), a.name) != writes.end();
      if ((p == Param::kIn || p == Param::kInOut) && !written_before) note(reads, a.name);
    }
    for (std::size_t i = 0; i < k.params.size(); ++i) {
      const Param p = k.params[i].second;
      if (s.call.args[i].kind == Arg::Kind::kTensor && (p == Param::kOut || p == Param::kInOut))
        note(writes, s.call.args[i].name);
    }
  }
}

}  // namespace

Op make_op(const KernelTable& kernels, std::string title, std::vector<Stmt> body) {
  Op op;
  op.title = std::move(title);
  op.body = std::move(body);
  collect_uses(kernels, op.body, op.title, op.reads, op.writes);
  return op;
}

const Tensor& Graph::tensor(const std::string& name) const {
  for (const auto& t : tensors) {
    if (t.name == name) return t;
  }
  throw CodegenError("graph has no tensor '" + name + "'");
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
      if (overlaps(life, plan.lifetime[p->name]))
        busy.emplace_back(plan.offset[p->name], plan.offset[p->name] + p->floats);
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
      std::stable_sort(here.begin(), here.end(),
                       [](const Tensor* a, const Tensor* b) { return a->floats > b->floats; });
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
