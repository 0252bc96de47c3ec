#include "trajmicro/released_sampler.hpp"

namespace trajmicro {

Status released_sampler_points(SampleKey key, int count, Point* points, ReleasedSamplerScratch& scratch) {
  if (points == nullptr || count < 1 || count > goals::kMaxCentres) return Status::kInvalidArgument;
  for (int j = 0; j < kReleasedSamplerDraws; ++j) {
    standard_normal_pair(draw_block(key.seed, SampleCounter{key.window, 0xFFFFFFFFu, kReleasedSamplerTag,
                                                            static_cast<std::uint32_t>(j)}),
                         &scratch.draws[j].x, &scratch.draws[j].y);
  }
  goals::KMeansOptions options;
  options.centres = count;
  options.max_iterations = kReleasedSamplerIterations;
  options.inits = kReleasedSamplerInits;
  options.seed = key.seed;
  Point centres[goals::kMaxCentres];
  const Status status = goals::kmeans_large(scratch.draws, kReleasedSamplerDraws, options, centres, scratch.kmeans);
  if (status != Status::kOk) return status;
  for (int k = 0; k < count; ++k)
    points[k] = Point{centres[k].x * kReleasedSamplerScale, centres[k].y * kReleasedSamplerScale};
  return Status::kOk;
}

}  // namespace trajmicro
