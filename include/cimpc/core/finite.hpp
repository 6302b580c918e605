#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <type_traits>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"

/// Scalar checks shared by every layer: the value of a (possibly autodiff) scalar, finiteness of
/// scalars and matrices, and the NumericalError that names a non-finite input. For an autodiff
/// scalar only the value is checked: its derivatives follow from finite values and are not user
/// input.
namespace cimpc {

/// The double value of a scalar: the number itself, or the value of an autodiff scalar.
template <typename Scalar>
double value_of(const Scalar& x) {
  if constexpr (std::is_arithmetic_v<Scalar>) {
    return static_cast<double>(x);
  } else {
    return value_of(x.value());  // nested autodiff scalars too
  }
}

/// Whether the value of x is neither NaN nor infinite.
template <typename Scalar>
bool is_finite(const Scalar& x) {
  return std::isfinite(value_of(x));
}

/// Whether every entry of x is finite. Reads entries by (row, column), so strided blocks and
/// Eigen::Ref with an inner stride are checked as well as contiguous vectors.
template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& x) {
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    for (Eigen::Index r = 0; r < x.rows(); ++r)
      if (!is_finite(x.coeff(r, c))) return false;
  return true;
}

/// Throws NumericalError "<what> is not finite" when x is NaN or infinite; `what` names the
/// input as the message should show it (e.g. "'time_step'" or "hlip: input 'ux'").
template <typename Scalar>
void check_finite(const Scalar& x, std::string_view what) {
  if (!is_finite(x)) throw NumericalError(std::string(what) + " is not finite");
}

/// Throws NumericalError "<what> contains NaN or infinite entries" unless every entry is finite.
template <typename Derived>
void check_all_finite(const Eigen::DenseBase<Derived>& x, std::string_view what) {
  if (!all_finite(x)) throw NumericalError(std::string(what) + " contains NaN or infinite entries");
}

}  // namespace cimpc
