#include "core/box.h"

#include <cmath>

#include "core/errors.h"

namespace pack {

Vec3 Box::wrap(const Vec3& p) const {
  Vec3 q = p;
  for (int a = 0; a < 3; ++a) {
    if (!periodic[a]) continue;
    const double L = length(a);
    double x = q[a] - lo[a];
    x -= L * std::floor(x / L);
    // floor() can return x == L for x a tiny negative number: keep the half-open rule.
    if (x >= L) x -= L;
    if (x < 0) x = 0;
    q[a] = lo[a] + x;
  }
  return q;
}

Vec3 Box::min_image(const Vec3& a, const Vec3& b) const {
  Vec3 d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (!periodic[k]) continue;
    const double L = length(k);
    d[k] -= L * std::round(d[k] / L);
  }
  return d;
}

std::string Box::boundary_string() const {
  std::string s;
  for (int a = 0; a < 3; ++a) {
    if (a) s += ' ';
    s += periodic[a] ? "pp" : "ff";
  }
  return s;
}

void Box::validate(const std::string& where) const {
  static const char* kAxis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]))
      throw InputError(where + ": box bound along " + kAxis[a] + " is not finite");
    if (!(lo[a] < hi[a]))
      throw InputError(where + ": box along " + kAxis[a] + " has lo >= hi (" +
                       std::to_string(lo[a]) + " >= " + std::to_string(hi[a]) + ")");
  }
}

}  // namespace pack
