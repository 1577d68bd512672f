#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "apps/commands.h"
#include "geometry/exceptions.h"

namespace bubbles::apps {
namespace {
const std::set<std::string> kFlags = {"help",    "ascii", "no-hibernate", "adaptive",
                                      "uniform", "quiet", "float32"};
}  // namespace

Args Args::parse(int argc, char** argv) {
  Args a;
  for (int i = 0; i < argc; ++i) {
    std::string t = argv[i];
    if (t.rfind("--", 0) == 0) {
      std::string name = t.substr(2), value;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        a.values_[name] = value;
      } else if (kFlags.count(name)) {
        a.flags_[name] = true;
      } else {
        if (i + 1 >= argc) throw InvalidInput("option --" + name + " needs a value");
        a.values_[name] = argv[++i];
      }
    } else {
      a.positional.push_back(t);
    }
  }
  return a;
}

bool Args::flag(const std::string& name) {
  used_[name] = true;
  return flags_.count(name) > 0;
}

std::string Args::str(const std::string& name, const std::string& fallback) {
  used_[name] = true;
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

int Args::integer(const std::string& name, int fallback, int lo, int hi) {
  used_[name] = true;
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (end == it->second.c_str() || *end != '\0') {
    throw InvalidInput("--" + name + " '" + it->second + "' is not an integer");
  }
  if (v < lo || v > hi) {
    throw InvalidInput("--" + name + " " + it->second + " is out of range " + std::to_string(lo) +
                       ".." + std::to_string(hi));
  }
  return static_cast<int>(v);
}

double Args::number(const std::string& name, double fallback, double lo, double hi) {
  used_[name] = true;
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw InvalidInput("--" + name + " '" + it->second + "' is not a number");
  }
  if (v < lo || v > hi) {
    std::ostringstream m;
    m << "--" << name << " " << it->second << " is out of range [" << lo << ", " << hi << "]";
    throw InvalidInput(m.str());
  }
  return v;
}

void Args::reject_unknown(const std::string& command) const {
  for (const auto& [k, v] : values_) {
    if (!used_.count(k)) throw InvalidInput("unknown option --" + k + " for '" + command + "'");
  }
  for (const auto& [k, v] : flags_) {
    if (!used_.count(k)) throw InvalidInput("unknown option --" + k + " for '" + command + "'");
  }
}

}  // namespace bubbles::apps
