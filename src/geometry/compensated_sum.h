// Neumaier's compensated sum, for the totals of docs/model.md sections 3 and 4 (Gauss-Bonnet,
// total flux) that add up ~1e6 terms of mixed sign: the result is as if summed in twice
// the precision, then rounded.
#pragma once

#include <cmath>
#include <span>

namespace gg {

struct CompensatedSum {
  double sum = 0, c = 0;
  void add(double x) {
    const double t = sum + x;
    c += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + c; }
};

inline double compensated_total(std::span<const double> x) {
  CompensatedSum s;
  for (double v : x) s.add(v);
  return s.value();
}

}  // namespace gg
