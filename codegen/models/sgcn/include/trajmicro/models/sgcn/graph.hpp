// The SGCN family's generator input: a spec and its weights as a codegen::ModelSource (the op
// graph builder, src/family.cpp). trajmicro-codegen reaches it through the family registry; tests
// use this to generate from weights they have changed.
#pragma once

#include <memory>

#include "trajmicro/codegen/family.hpp"
#include "trajmicro/models/sgcn/spec.hpp"

namespace trajmicro::codegen {

std::unique_ptr<ModelSource> sgcn_source(host::SgcnSpec spec, host::SgcnWeights weights);

}  // namespace trajmicro::codegen
