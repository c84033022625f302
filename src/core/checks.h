#pragma once
/// @file Input checks that throw InvalidInput with a message naming the function and the cause.
#include <string>
#include <string_view>

#include "core/errors.h"
#include "core/types.h"

namespace maglev {

/// Throws InvalidInput("<where>: <what>") unless `condition` holds.
inline void demand(bool condition, std::string_view where, std::string_view what) {
  if (!condition) throw InvalidInput(std::string(where) + ": " + std::string(what));
}

/// Throws InvalidInput naming `name` unless every entry of `m` is finite.
void demand_finite(const Eigen::Ref<const Matrix>& m, std::string_view where,
                   std::string_view name);

/// Throws InvalidInput unless `m` is `rows`×`cols`.
void demand_shape(const Eigen::Ref<const Matrix>& m, Eigen::Index rows, Eigen::Index cols,
                  std::string_view where, std::string_view name);

/// Throws InvalidInput unless `m` is square.
void demand_square(const Eigen::Ref<const Matrix>& m, std::string_view where,
                   std::string_view name);

/// "r×c" for messages.
std::string shape_string(Eigen::Index rows, Eigen::Index cols);

}  // namespace maglev
