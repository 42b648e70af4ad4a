// The cache sizes Eigen's matrix products are blocked for, pinned. Eigen's GEMM (and the triangular solves and
// rank updates built on it) picks its blocking from the L1/L2/L3 sizes it reads with cpuid at run time; the depth
// block kc sets the order in which every product with an inner dimension above it sums, so the same binary gave
// different bytes on two VMs (docs/architecture.md, "Determinism"). Every module whose products can be that large
// (rl's MLPs, tune's Ceres solve) calls pin_eigen_cache_sizes() first; the products then block the same way on
// every machine.
#pragma once

#include <cstddef>

namespace exo {

/// The pinned sizes [bytes]: what Eigen 3.4 detects on the project's 2-core AMD EPYC VM (L1d 48 KiB, L2 1 MiB), so
/// that pinning changed no speed there; single-threaded products read L3 only as "present".
inline constexpr std::ptrdiff_t kEigenL1CacheBytes = 48 * 1024;
inline constexpr std::ptrdiff_t kEigenL2CacheBytes = 1024 * 1024;
inline constexpr std::ptrdiff_t kEigenL3CacheBytes = 32 * 1024 * 1024;

/// Sets Eigen's cache sizes to the pinned ones unless they already are (then it only reads and compares them).
/// Cheap enough to call at every product entry. The first call of a process must not race with Eigen products on
/// other threads: make it from the thread that builds the networks (the MLP constructor calls it).
void pin_eigen_cache_sizes();

}  // namespace exo
