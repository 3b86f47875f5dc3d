#include "json_line.hpp"

namespace bigha::experiments {

std::optional<std::map<std::string, std::string>> parse_json_line(const std::string& line, std::string* error) {
  const nlohmann::json doc = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) {
    if (error) *error = doc.is_discarded() ? "not valid JSON" : "not a JSON object";
    return std::nullopt;
  }
  std::map<std::string, std::string> fields;
  for (const auto& [key, value] : doc.items()) {
    if (value.is_string()) fields[key] = value.get<std::string>();
    else if (value.is_primitive()) fields[key] = value.dump();
  }
  return fields;
}

}  // namespace bigha::experiments
