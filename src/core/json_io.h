#pragma once
/// @file Reading and writing JSON documents and matrices (nlohmann/json), with the limits that
/// keep hostile input from crashing or hanging the program (INTERFACES.md, "Exit codes").
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "core/types.h"

namespace maglev {

using Json = nlohmann::json;

/// Limits on what read_json_file/parse_json accept; beyond them: InvalidInput.
struct JsonLimits {
  std::size_t max_bytes = 256u << 20;  ///< a 60-state plant is ~100 kB; 256 MiB is absurd
  int max_depth = 64;                  ///< a system is depth 3; deeper is not a system
};

/// Parses `text`; InvalidInput("invalid JSON: ..., <where>") on a syntax error, and likewise on
/// a nesting deeper than the limit, a document larger than the limit, or an object with a
/// duplicate key (named). A UTF-8 byte-order mark before the document is accepted.
Json parse_json(std::string_view text, std::string_view where, const JsonLimits& limits = {});

/// Reads and parses a file; InvalidInput naming the file when it cannot be read or parsed.
Json read_json_file(const std::string& path, const JsonLimits& limits = {});

/// A matrix from an array of rows of numbers. An empty array gives a 0×0 matrix unless
/// `rows`/`cols` hint the empty shape (e.g. B of a system with no states is 0×m).
/// InvalidInput "<what>, <where>" (with the row/column) on any non-number, ragged row, NaN or Inf.
Matrix matrix_from_json(const Json& j, std::string_view where, Eigen::Index empty_rows = 0,
                        Eigen::Index empty_cols = 0);

/// A vector from an array of numbers (or a column matrix [[a],[b]]).
Vector vector_from_json(const Json& j, std::string_view where);

/// A finite number; InvalidInput naming `where` otherwise.
double number_from_json(const Json& j, std::string_view where);

/// Array of rows. Non-finite entries are written as the numbers ±1e308 (never as null), so that
/// every output is valid JSON that reads back.
Json matrix_to_json(const Eigen::Ref<const Matrix>& m);
Json vector_to_json(const Eigen::Ref<const Vector>& v);
/// [[re, im], ...]
Json complex_vector_to_json(const Eigen::Ref<const ComplexVector>& v);

/// A number for output: finite as is, +Inf as 1e308, -Inf as -1e308, NaN as null.
Json number_to_json(double x);

/// Serialises with shortest round-trip number representation (nlohmann's dtoa).
std::string dump_json(const Json& j, int indent = 1);

}  // namespace maglev
