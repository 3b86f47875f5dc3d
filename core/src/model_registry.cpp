// The production registry's facts by name, for code that must not include the model headers.
#include "bigha/core/models/registry.hpp"

namespace bigha {

std::span<const ModelInfo> builtin_models() { return Registry<BuiltinModels>::kModels; }

const ModelInfo* find_model(std::string_view name) { return Registry<BuiltinModels>::find(name); }

}  // namespace bigha
