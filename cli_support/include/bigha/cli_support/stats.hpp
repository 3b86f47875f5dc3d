#pragma once
// The one percentile the project's tools report (the soak's p50/p99, the fairness test's medians,
// bigha-bi-compare's medians and 90th percentiles): linear interpolation between the closest ranks,
// numpy.percentile's default and R's type 7, the same definition scripts/plot_results.py uses.
// Three hand-written versions with three definitions (nearest rank, lower rank, interpolation) were
// replaced by this one.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace bigha::cli_support {

// The q-quantile (q in [0, 1]) of the finite values of `v`; NaN when there is none.
inline double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty() || !(q >= 0.0 && q <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]) : v[i];
}

}  // namespace bigha::cli_support
