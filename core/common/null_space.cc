#include "core/common/eigen.h"
#include "core/common/null_space.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <string>

#include <Eigen/SVD>

namespace wedgeshift {
namespace {

constexpr double kRankTol = 1e-10;

Eigen::MatrixXd ComputeNullSpace(const Eigen::MatrixXd& A, int n, int* rank) {
  int r = 0;
  if (A.rows() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    const double tol = kRankTol * std::max(1.0, sv.size() > 0 ? sv(0) : 0.0);
    for (int i = 0; i < sv.size(); ++i)
      if (sv(i) > tol) ++r;
    *rank = r;
    return svd.matrixV().rightCols(n - r);
  }
  *rank = 0;
  return Eigen::MatrixXd::Identity(n, n);
}

// The bases already computed, keyed on the exact bits of A and n (issue 24: every run builds
// its model, and the model its gearbox's speed map, whose SVD was 3.6 % of a shift's time;
// a run on the same gearbox and locked set asks for the same A). A different A, however
// close, is a different key, so the cache returns what ComputeNullSpace would, bit for bit.
// Shared by the threads of a parallel study behind one mutex; bounded (cleared when full).
struct Cached {
  Eigen::MatrixXd G;
  int rank = 0;
};
constexpr std::size_t kMaxCached = 256;

std::string KeyOf(const Eigen::MatrixXd& A, int n) {
  const long dims[3] = {static_cast<long>(A.rows()), static_cast<long>(A.cols()), n};
  std::string key(sizeof dims + sizeof(double) * A.size(), '\0');
  std::memcpy(key.data(), dims, sizeof dims);
  if (A.size() > 0) std::memcpy(key.data() + sizeof dims, A.data(), sizeof(double) * A.size());
  return key;
}

}  // namespace

Eigen::MatrixXd NullSpace(const Eigen::MatrixXd& A, int n, int* rank) {
  static std::mutex mutex;
  static std::map<std::string, Cached> cache;
  const std::string key = KeyOf(A, n);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) {
      if (rank) *rank = it->second.rank;
      return it->second.G;
    }
  }
  Cached c;
  c.G = ComputeNullSpace(A, n, &c.rank);
  if (rank) *rank = c.rank;
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= kMaxCached) cache.clear();
  cache.emplace(key, c);
  return c.G;
}

}  // namespace wedgeshift
