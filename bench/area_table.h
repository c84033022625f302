#pragma once
// The one markdown table a benchmark program ends with: per plant, maglev's time beside its
// SLICOT peer's in the same run, their ratio, and the geometric mean of the ratios, so that the
// README and the docs paste exactly this table from `scripts/dev bench`'s output.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace maglev::bench {

class AreaTable {
 public:
  /// `area` heads the table (e.g. "H∞ norm"); `peer` names the peer's routine in `library`
  /// (SLICOT unless named); `unit` the times' unit ("µs", "ms"); `timing` how the times were
  /// taken.
  AreaTable(std::string area, std::string peer, std::string unit, std::string timing,
            std::string library = "SLICOT")
      : area_(std::move(area)),
        peer_(std::move(peer)),
        unit_(std::move(unit)),
        timing_(std::move(timing)),
        library_(std::move(library)) {}

  /// One plant: its state count, maglev's and the peer's time (in the unit) and the ratio
  /// maglev/peer (a paired ratio need not equal the quotient of the two medians).
  void add(std::string plant, long states, double maglev, double peer, double ratio) {
    rows_.push_back({std::move(plant), states, maglev, peer, ratio});
  }

  void print() const {
    std::printf("\n### %s: maglev vs %s %s (%s)\n\n", area_.c_str(), library_.c_str(),
                peer_.c_str(), timing_.c_str());
    std::printf("| plant | states | maglev %s | %s %s | ratio |\n", unit_.c_str(),
                library_.c_str(), unit_.c_str());
    std::printf("| --- | ---: | ---: | ---: | ---: |\n");
    double log_sum = 0.0;
    for (const Row& r : rows_) {
      std::printf("| %s | %ld | %.4g | %.4g | %.3f |\n", r.plant.c_str(), r.states, r.maglev,
                  r.peer, r.ratio);
      log_sum += std::log(r.ratio);
    }
    if (!rows_.empty())
      std::printf("| geometric mean of %zu | | | | %.3f |\n", rows_.size(),
                  std::exp(log_sum / static_cast<double>(rows_.size())));
  }

 private:
  struct Row {
    std::string plant;
    long states;
    double maglev, peer, ratio;
  };
  std::string area_, peer_, unit_, timing_, library_;
  std::vector<Row> rows_;
};

}  // namespace maglev::bench
