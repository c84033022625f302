#pragma once
/// @file report.md of `maglev reproduce`: our ratios beside the paper's claims (PAPER section 4),
/// the RMS tables, which MR-H∞ error the claims match, every modelling assumption, the sweep,
/// the figures and the timing, rendered from the result model (reproduction.h).
#include <string>
#include <vector>

#include "experiments/reproduction.h"

namespace maglev::experiments {

struct ReportTiming {
  double wall_s = 0;             ///< runs + files + figures, up to the report
  double simulation_wall_s = 0;  ///< the runs
  std::int64_t steps = 0;
  double steps_per_s_per_core = 0;
  int workers = 1;
};

/// ω/π as the paper writes the speed: 0.5 → "π/2", 1 → "π", 4 → "4π".
std::string omega_text(double omega_over_pi);

/// report.md of a reproduction; `figures` are the files drawn (their PNGs are linked).
std::string report_markdown(const Reproduction& reproduction,
                            const std::vector<std::string>& figures, const ReportTiming& timing);

}  // namespace maglev::experiments
