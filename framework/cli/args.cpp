#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cli/command.h"

namespace prt::cli {

Args::Args(const std::vector<std::string>& args, const std::vector<std::string>& value_options,
           const std::vector<std::string>& switches) {
  auto contains = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string name = a, value;
      bool inline_value = false;
      if (auto eq = a.find('='); eq != std::string::npos) {
        name = a.substr(0, eq);
        value = a.substr(eq + 1);
        inline_value = true;
      }
      if (contains(value_options, name)) {
        if (!inline_value) {
          if (i + 1 >= args.size()) throw UsageError{"option " + name + " needs a value"};
          value = args[++i];
        }
        // An empty value is never a path or a number: `--out "$DIR"` with DIR unset.
        if (value.empty()) throw UsageError{"option " + name + " needs a value, got ''"};
        values_.emplace_back(name, value);
      } else if (contains(switches, name) && !inline_value) {
        switches_.push_back(name);
      } else {
        throw UsageError{"unknown option " + name};
      }
    } else {
      if (a.empty()) throw UsageError{"an empty argument (an unset variable?)"};
      positional_.push_back(a);
    }
  }
}

bool Args::has(const std::string& opt) const {
  if (std::find(switches_.begin(), switches_.end(), opt) != switches_.end()) return true;
  for (auto& [k, v] : values_)
    if (k == opt) return true;
  return false;
}

std::string Args::get(const std::string& opt, const std::string& fallback) const {
  for (auto it = values_.rbegin(); it != values_.rend(); ++it)
    if (it->first == opt) return it->second;
  return fallback;
}

long Args::get_int(const std::string& opt, long fallback, long lo, long hi) const {
  if (!has(opt)) return fallback;
  std::string s = get(opt);
  errno = 0;
  char* end = nullptr;
  long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0)
    throw UsageError{"option " + opt + " expects an integer, got '" + s + "'"};
  if (v < lo || v > hi)
    throw UsageError{"option " + opt + " must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got " + s};
  return v;
}

double Args::get_double(const std::string& opt, double fallback) const {
  if (!has(opt)) return fallback;
  std::string s = get(opt);
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))  // "nan", "inf", "1e999"
    throw UsageError{"option " + opt + " expects a finite number, got '" + s + "'"};
  return v;
}

glm::dvec3 Args::get_vec3(const std::string& opt, const glm::dvec3& fallback) const {
  if (!has(opt)) return fallback;
  const std::string s = get(opt);
  glm::dvec3 v(0.0);
  size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    size_t comma = s.find(',', start);
    if ((i < 2) != (comma != std::string::npos))
      throw UsageError{"option " + opt + " expects three comma-separated numbers X,Y,Z, got '" + s +
                       "'"};
    std::string part = s.substr(start, i < 2 ? comma - start : std::string::npos);
    char* end = nullptr;
    double x = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(x))
      throw UsageError{"option " + opt + ": '" + part + "' is not a number (in '" + s + "')"};
    v[i] = x;
    start = comma + 1;
  }
  return v;
}

glm::dvec3 Args::get_angles_deg(const std::string& opt, const glm::dvec3& fallback) const {
  const glm::dvec3 v = get_vec3(opt, fallback);
  for (int i = 0; i < 3; ++i)
    if (!(std::fabs(v[i]) <= 360)) {  // before: 1e300 was taken as some rotation
      char num[32];
      std::snprintf(num, sizeof num, "%g", v[i]);
      throw UsageError{"option " + opt + ": angle " + "XYZ"[i] + " = " + num + " (in '" + get(opt) +
                       "') is outside ±360 degrees"};
    }
  return v;
}

void Args::expect_positional(size_t n, const char* what) const {
  if (positional_.size() != n)
    throw UsageError{std::string("expected ") + what + ", got " +
                     std::to_string(positional_.size()) + " argument(s)"};
}

}  // namespace prt::cli
