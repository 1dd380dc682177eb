// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/config/yaml_check.hpp"

#include <filesystem>

#include <cmath>
#include <sstream>

namespace interlock::yamlcheck {

Reader Reader::load(const std::string& path) {
  std::error_code ec;  // a name too long for the filesystem is simply not a folder here
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a folder, not a YAML file (check the path)");
  try {
    YAML::Node n = YAML::LoadFile(path);
    if (!n.IsMap()) throw ConfigError(path + ": expected a YAML mapping of fields at the top level");
    return Reader(path, n);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the file (check the path)");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ": not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
}

std::string relativeTo(const std::string& cfg, const std::string& p) {
  if (p.empty() || std::filesystem::path(p).is_absolute()) return p;
  return (std::filesystem::path(cfg).parent_path() / p).lexically_normal().string();
}

void Reader::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(file_ + ": field '" + prefix_ + key + "': " + what);
}

bool Reader::has(const std::string& key) const { return node_[key].IsDefined() && !node_[key].IsNull(); }

Reader Reader::child(const std::string& key) const {
  if (!has(key)) fail(key, "missing; add this section");
  if (!node_[key].IsMap()) fail(key, "expected a mapping of fields");
  return Reader(file_, node_[key], prefix_ + key + ".");
}

double Reader::number(const std::string& key, double lo, double hi, const std::string& unit) const {
  if (!has(key)) fail(key, "missing; give a number in " + unit);
  double v;
  try {
    v = node_[key].as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number in " + unit + ", got '" + node_[key].as<std::string>("?") + "'");
  }
  if (!std::isfinite(v)) fail(key, "is not a finite number (NaN or Inf); give a number in " + unit);
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "value " << v << " " << unit << " is outside [" << lo << ", " << hi << "]";
    fail(key, os.str());
  }
  return v;
}

double Reader::number(const std::string& key, double lo, double hi, const std::string& unit,
                      double fallback) const {
  return has(key) ? number(key, lo, hi, unit) : fallback;
}

std::string Reader::text(const std::string& key) const {
  if (!has(key)) fail(key, "missing; give a text value");
  if (!node_[key].IsScalar()) fail(key, "expected a text value");
  return node_[key].as<std::string>();
}

std::string Reader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

bool Reader::flag(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const std::string v = text(key);
  if (v != "true" && v != "false") fail(key, "must be true or false");
  return v == "true";
}

std::vector<double> Reader::numbers(const std::string& key, double lo, double hi,
                                    const std::string& unit) const {
  if (!has(key)) fail(key, "missing; give a list of numbers in " + unit);
  const YAML::Node& n = node_[key];
  std::vector<double> out;
  if (n.IsScalar()) {
    out.push_back(number(key, lo, hi, unit));
    return out;
  }
  if (!n.IsSequence() || n.size() == 0) fail(key, "expected a non-empty list of numbers in " + unit);
  for (size_t i = 0; i < n.size(); ++i) {
    double v;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key + "[" + std::to_string(i) + "]", "expected a number in " + unit);
    }
    if (!std::isfinite(v)) fail(key + "[" + std::to_string(i) + "]", "is not a finite number (NaN or Inf)");
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "value " << v << " " << unit << " is outside [" << lo << ", " << hi << "]";
      fail(key + "[" + std::to_string(i) + "]", os.str());
    }
    out.push_back(v);
  }
  return out;
}

void Reader::onlyKeys(const std::set<std::string>& allowed) const {
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail("?", "a field name must be plain text (not a list, a map or a '?' key)");
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(k, "unknown field (a typo?); allowed here: " + list);
    }
  }
}

void Reader::plainKeysThroughout(const std::string& key) const {
  struct Walk {
    const Reader& r;
    void operator()(const YAML::Node& n, const std::string& where) const {
      if (n.IsSequence()) {
        for (std::size_t i = 0; i < n.size(); ++i) (*this)(n[i], where + "[" + std::to_string(i) + "]");
      } else if (n.IsMap()) {
        for (const auto& kv : n) {
          if (!kv.first.IsScalar())
            r.fail(where + ".?", "a field name must be plain text (not a list, a map or a '?' key)");
          (*this)(kv.second, where + "." + kv.first.Scalar());
        }
      }
    }
  };
  if (has(key)) Walk{*this}(node_[key], key);
}

}  // namespace interlock::yamlcheck
