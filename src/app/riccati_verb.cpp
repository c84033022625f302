#include "app/riccati_verb.h"

#include <memory>
#include <string>

#include "app/cli_support.h"
#include "core/errors.h"
#include "mateq/riccati.h"
#include "mateq/riccati_problem.h"

namespace maglev::app {

namespace {

struct Opts {
  std::string file;
  int repeats = 1;
};

const char* method_name(mateq::RiccatiMethod m) {
  switch (m) {
    case mateq::RiccatiMethod::kHamiltonian:
      return "hamiltonian_schur";
    case mateq::RiccatiMethod::kExtendedPencil:
      return "extended_pencil_qz";
    case mateq::RiccatiMethod::kSymplectic:
      return "symplectic_schur";
    case mateq::RiccatiMethod::kAuto:
      break;
  }
  return "auto";
}

}  // namespace

Runner setup_riccati_verb(CLI::App& cmd, bool discrete) {
  auto opts = std::make_shared<Opts>();
  cmd.add_option("PROBLEM.json", opts->file, "{A, B, Q, R[, S]}")->required();
  add_repeat_option(cmd, opts->repeats);
  return [opts, discrete](Output& out) {
    const mateq::RiccatiProblem p = mateq::read_riccati_problem_file(opts->file);
    mateq::RiccatiResult r;
    const double median = median_seconds(opts->repeats, [&] {
      r = discrete ? mateq::solve_dare(p.A, p.B, p.Q, p.R, p.S)
                   : mateq::solve_care(p.A, p.B, p.Q, p.R, p.S);
    });
    if (!has_solution(r.status))
      throw NoSolution(std::string(to_string(r.status)) + ": " + r.message + ", " + opts->file);
    Json j;
    j["X"] = matrix_to_json(r.X);
    j["K"] = matrix_to_json(r.K);
    j["closed_loop_poles"] = complex_vector_to_json(r.closed_loop_poles);
    j["relative_residual"] = number_to_json(r.relative_residual);
    j["condition_estimate"] = number_to_json(r.condition_estimate);
    j["method"] = method_name(r.method_used);
    j["status"] = std::string(to_string(r.status));
    if (r.status != Status::kSolved) j["message"] = r.message;
    j["timing"] = timing_json(opts->repeats, median);
    out.stdout_text = json_output(j);
    return 0;
  };
}

}  // namespace maglev::app
