// One-line JSON objects for the tools' last line of output.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace signature_slam::cli {

class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value) {
    char buffer[64];
    if (std::isfinite(value)) {
      std::snprintf(buffer, sizeof(buffer), "%.6g", value);
    } else {
      std::snprintf(buffer, sizeof(buffer), "null");
    }
    return raw(key, buffer);
  }
  JsonObject& add(const std::string& key, std::size_t value) {
    return raw(key, std::to_string(value));
  }
  JsonObject& add(const std::string& key, int value) { return raw(key, std::to_string(value)); }
  JsonObject& add(const std::string& key, bool value) { return raw(key, value ? "true" : "false"); }
  JsonObject& add(const std::string& key, const std::string& value) {
    return raw(key, quote(value));
  }
  JsonObject& add(const std::string& key, const char* value) {
    return add(key, std::string(value));
  }
  JsonObject& add(const std::string& key, const JsonObject& value) { return raw(key, value.str()); }

  std::string str() const { return "{" + body_ + "}"; }

 private:
  JsonObject& raw(const std::string& key, const std::string& value) {
    body_ += (body_.empty() ? "" : ", ") + quote(key) + ": " + value;
    return *this;
  }
  static std::string quote(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      if (static_cast<unsigned char>(c) < 0x20) {
        out += ' ';
        continue;
      }
      out += c;
    }
    return out + "\"";
  }
  std::string body_;
};

}  // namespace signature_slam::cli
