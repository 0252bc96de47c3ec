#include "published.hpp"

namespace trajmicro::tool {
namespace {

constexpr char kSgcnPaper[] = "SGCN paper (Shi et al., CVPR 2021), ETH/UCY";
constexpr char kMulticlassPaper[] = "Multiclass-SGCN paper, SDD";
constexpr char kUniEdgePaper[] = "UniEdge (the thesis), ETH/UCY, published protocol";

constexpr PublishedResult kPublished[] = {
    {"sgcn", "eth", 0.63, 1.03, "m", kSgcnPaper},
    {"sgcn", "hotel", 0.32, 0.55, "m", kSgcnPaper},
    {"sgcn", "univ", 0.37, 0.70, "m", kSgcnPaper},
    {"sgcn", "zara1", 0.29, 0.53, "m", kSgcnPaper},
    {"sgcn", "zara2", 0.25, 0.45, "m", kSgcnPaper},
    {"sgcn", "avg", 0.37, 0.65, "m", kSgcnPaper},
    {"multiclass-sgcn", "sdd", 14.36, 25.99, "px", kMulticlassPaper},
    {"uniedge", "eth", 0.36, 0.46, "m", kUniEdgePaper},
    {"uniedge", "avg", 0.18, 0.25, "m", kUniEdgePaper},
};

}  // namespace

const PublishedResult* published_result(const std::string& model, const std::string& split) {
  for (const PublishedResult& r : kPublished) {
    if (model == r.model && split == r.split) return &r;
  }
  return nullptr;
}

}  // namespace trajmicro::tool
