// Counts heap allocations made through operator new (and malloc-backed operator new variants)
// in the linking binary. Used by tests to prove "nothing is allocated after initialisation".
#pragma once

#include <cstddef>

namespace dp::test {

/// Allocations since program start (all threads). Monotonic.
[[nodiscard]] std::size_t allocation_count() noexcept;

/// Counts the allocations made between construction and stop()/destruction.
class AllocationWindow {
 public:
  AllocationWindow() noexcept : start_{allocation_count()} {}
  [[nodiscard]] std::size_t allocations() const noexcept { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace dp::test
