#include "core/eigen_blocking.h"

#include <Eigen/Core>

namespace exo {

void pin_eigen_cache_sizes() {
  std::ptrdiff_t l1 = 0, l2 = 0, l3 = 0;
  Eigen::internal::manage_caching_sizes(Eigen::GetAction, &l1, &l2, &l3);
  if (l1 != kEigenL1CacheBytes || l2 != kEigenL2CacheBytes || l3 != kEigenL3CacheBytes)
    Eigen::setCpuCacheSizes(kEigenL1CacheBytes, kEigenL2CacheBytes, kEigenL3CacheBytes);
}

}  // namespace exo
