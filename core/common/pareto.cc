#include "core/common/pareto.h"

#include <cmath>

namespace wedgeshift {

std::vector<std::size_t> ParetoFront(const std::vector<std::vector<double>>& objs,
                                     const std::vector<bool>& minimise) {
  const std::size_t k = minimise.size();
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    bool finite = objs[i].size() == k;
    for (std::size_t j = 0; j < k && finite; ++j) finite = std::isfinite(objs[i][j]);
    if (finite) rows.push_back(i);
  }
  auto val = [&](std::size_t r, std::size_t j) { return minimise[j] ? objs[r][j] : -objs[r][j]; };
  std::vector<std::size_t> front;
  for (std::size_t a : rows) {
    bool dominated = false;
    for (std::size_t b : rows) {
      if (a == b) continue;
      bool no_worse = true, better = false;
      for (std::size_t j = 0; j < k; ++j) {
        if (val(b, j) > val(a, j)) no_worse = false;
        if (val(b, j) < val(a, j)) better = true;
      }
      if (no_worse && better) {
        dominated = true;
        break;
      }
    }
    if (!dominated) front.push_back(a);
  }
  return front;
}

}  // namespace wedgeshift
