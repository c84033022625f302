#pragma once
/// @file Sampled signals as CSV (INTERFACES.md, `maglev lsim`): a header `t,<p>1,…,<p>k`, then
/// one row of numbers per sample. The reader is strict: every problem is an InvalidInput naming
/// the file, the line and the column.
#include <string>
#include <string_view>

#include "core/types.h"

namespace maglev::lti {

struct SampledSignal {
  Vector t;       ///< N sample times
  Matrix values;  ///< N×k: row i holds the signal at t(i)
};

/// Limits that keep hostile input from exhausting memory or time.
struct CsvLimits {
  std::size_t max_bytes = 64u << 20;  ///< ≤ 32 Mi numbers, ≤ 256 MiB once parsed
  Eigen::Index max_columns = 10000;   ///< after t
};

/// Parses `text` (from `where`, e.g. the file name) with the header exactly
/// `t,<prefix>1,…,<prefix>columns` (spaces around fields allowed, CRLF allowed, a UTF-8
/// byte-order mark before the header and blank lines at the end ignored). Each cell is a finite
/// decimal number (std::from_chars; no hex, no inf/nan). InvalidInput "<what>, <where> line L
/// column C" on: a wrong header, a ragged row, an empty line, a cell that is not a number or not
/// finite or out of double's range, no data rows, a file larger than the limit. Uniformity of t is
/// the caller's (lsim's) business.
SampledSignal parse_signal_csv(std::string_view text, std::string_view where,
                               std::string_view prefix, Eigen::Index columns,
                               const CsvLimits& limits = {});

/// Reads and parses a file (InvalidInput naming it when it cannot be read).
SampledSignal read_signal_csv(const std::string& path, std::string_view prefix,
                              Eigen::Index columns, const CsvLimits& limits = {});

/// The CSV text `t,<prefix>1,…` then one line per sample, numbers in the shortest form that reads
/// back exactly (std::to_chars). InvalidInput if a value is not finite (CSV has no Inf).
std::string signal_csv(const Vector& t, const Matrix& values, std::string_view prefix);

}  // namespace maglev::lti
