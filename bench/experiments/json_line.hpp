#pragma once
// One JSON object per line for the results file and the closed-loop reports (nlohmann-json): building
// an object in insertion order, and reading a line back (the top-level scalar fields, for resume and
// checks).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bigha::experiments {

class JsonObject {
 public:
  // Non-finite numbers become null (JSON has no infinity).
  template <typename T>
  JsonObject& add(const std::string& key, const T& value) {
    body_[key] = value;
    return *this;
  }
  JsonObject& add(const std::string& key, uint64_t value) { return add<int64_t>(key, static_cast<int64_t>(value)); }
  // One line, without a newline; bytes that are not UTF-8 become U+FFFD.
  std::string str() const { return body_.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

 private:
  nlohmann::ordered_json body_ = nlohmann::ordered_json::object();
};

// Parses one line holding one JSON object. On success returns its top-level fields whose values are
// strings (unquoted), numbers, booleans or null (as JSON text); nested values are parsed but not
// returned. On failure returns nullopt and sets *error.
std::optional<std::map<std::string, std::string>> parse_json_line(const std::string& line, std::string* error);

}  // namespace bigha::experiments
