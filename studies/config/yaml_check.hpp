// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Field-by-field YAML validation helpers: every error names the file, the field and the fix.
#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>

namespace interlock::yamlcheck {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A path named in `config_file`, relative to that file's folder (absolute paths unchanged).
std::string relativeTo(const std::string& config_file, const std::string& path);

class Reader {
 public:
  Reader(std::string file, YAML::Node node, std::string prefix = "")
      : file_(std::move(file)), node_(std::move(node)), prefix_(std::move(prefix)) {}
  static Reader load(const std::string& path);

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  bool has(const std::string& key) const;
  Reader child(const std::string& key) const;
  /// Number with bounds; `unit` goes into the message ("m", "Pa", "deg").
  double number(const std::string& key, double lo, double hi, const std::string& unit) const;
  double number(const std::string& key, double lo, double hi, const std::string& unit,
                double fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  /// true or false (the fallback when absent); anything else is named with the fix.
  bool flag(const std::string& key, bool fallback) const;
  std::vector<double> numbers(const std::string& key, double lo, double hi,
                              const std::string& unit) const;
  /// Rejects keys not in `allowed` (catches typos such as 'frction_angle_deg').
  void onlyKeys(const std::set<std::string>& allowed) const;
  /// Every map key at any depth under `key` is plain text. Override maps (a sweep's variants, a
  /// study's columns and candidates) are merged key by key onto a base config before their fields
  /// are read, and a list or map used as a key would otherwise fail there, unnamed.
  void plainKeysThroughout(const std::string& key) const;
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

 private:
  std::string file_;
  YAML::Node node_;
  std::string prefix_;
};

}  // namespace interlock::yamlcheck
