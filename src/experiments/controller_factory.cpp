// manipulator::make_controller behind experiments::ControllerFactory.
#include "manipulator/controllers.h"

#include "experiments/matrix.h"

namespace maglev::experiments {

namespace {
/// q_m of an MR-H∞ controller after its step (model_trajectory(): aligned with y(k)).
class ControllerModelTrajectory final : public sim::ModelTrajectorySource {
 public:
  explicit ControllerModelTrajectory(const manipulator::ManipulatorController& c) : c_(c) {}
  void model_position(rt::AxisVector& qm) const noexcept override { qm = c_.model_trajectory(); }

 private:
  const manipulator::ManipulatorController& c_;
};
}  // namespace

RunController make_manipulator_controller(const std::string& name,
                                          const manipulator::ManipulatorModel& model,
                                          const manipulator::ControllerConfig& config) {
  manipulator::ControllerConfig c = config;
  c.kind = controller_kind(name, "controller name");
  RunController out;
  std::unique_ptr<manipulator::ManipulatorController> mc = manipulator::make_controller(c, model);
  if (c.kind != manipulator::ControllerKind::kPid)
    out.model = std::make_unique<ControllerModelTrajectory>(*mc);
  out.controller = std::move(mc);
  return out;
}

}  // namespace maglev::experiments
