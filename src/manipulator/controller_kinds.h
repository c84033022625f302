#pragma once
/// @file The controller kinds of the manipulator, one row each in one table: the name that
/// configurations and results.json use (INTERFACES.md), how make_controller (controllers.h)
/// builds the kind, and what the experiments' report and figures need to present it.
///
/// A kind is a family of control law (the class that runs it) with its options. A new variant
/// of a family is one enumerator and one row here; a new family adds its controller class and
/// one case in make_controller. Nothing else branches on a kind or spells its name.
#include <array>
#include <cstddef>
#include <string_view>

namespace maglev::manipulator {

/// Which controller the factory builds; the rows of kControllerKinds in this order.
enum class ControllerKind {
  kPid,
  kMrHinf,
  kMrHinfPreshaped,
  kMrHinfSynth,
  kPidFeedforward,
};

/// The control law of a kind (controllers.h).
enum class ControllerFamily {
  kPid,     ///< SixAxisPid: the PID of each axis, optionally with feedforward
  kMrHinf,  ///< SixAxisMrHinf: MRC (eq. 8) + an H∞ part (eq. 5)
};

/// Where an MR-H∞ kind takes its H∞ parts (design.h).
enum class HinfSource {
  kNone,                 ///< not an MR-H∞ kind
  kPublishedWhereGiven,  ///< eq. 16 on x, y, θ; synthesised on z, ψ, φ (the paper gives none)
  kSynthesised,          ///< synthesised from eq. 15's weights on every axis
};

/// One of a run's tracking errors (sim/closed_loop.h).
enum class TrackingError {
  kNone,
  kPath,   ///< against the commanded path p (the circle)
  kModel,  ///< against the controller's reference-model trajectory q_m
};

struct ControllerKindTraits {
  ControllerKind kind;
  std::string_view name;         ///< configuration, results.json and file names
  std::string_view description;  ///< what it is, for the report's list of what was run
  std::string_view label;        ///< its errors in the report: label + " vs circle" / " vs q_m"
  ControllerFamily family;
  HinfSource hinf = HinfSource::kNone;
  bool preshape = false;     ///< MR-H∞: reference pre-shaped, r = p + (2ζ/ωn)ṗ + p̈/ωn²
  bool feedforward = false;  ///< PID: the model-inverse feedforward of eq. 2 (controllers.h)
  /// Follows a reference model: its error against q_m is measured (results.json
  /// rms_um_vs_model).
  bool reference_model = false;
  /// The report compares its error against q_m with the baseline, beside the circle error.
  bool compared_vs_model = false;
  /// The controller every other one is compared with (the paper's PID); one kind is.
  bool baseline = false;
  /// The error the error-against-time figure draws for it (kNone: not drawn), its legend
  /// (PLplot text) and colour (PLplot colour-map-0 index).
  TrackingError time_figure = TrackingError::kNone;
  std::string_view time_figure_legend = {};
  int time_figure_color = 0;
};

inline constexpr std::array kControllerKinds = {
    ControllerKindTraits{.kind = ControllerKind::kPid,
                         .name = "pid",
                         .description = "Table 1",
                         .label = "PID",
                         .family = ControllerFamily::kPid,
                         .baseline = true,
                         .time_figure = TrackingError::kPath,
                         .time_figure_legend = "PID vs circle",
                         .time_figure_color = 1},
    ControllerKindTraits{.kind = ControllerKind::kMrHinf,
                         .name = "mrhinf",
                         .description = "MRC eq. 8 + published eq. 16",
                         .label = "eq. 16",
                         .family = ControllerFamily::kMrHinf,
                         .hinf = HinfSource::kPublishedWhereGiven,
                         .reference_model = true,
                         .compared_vs_model = true,
                         .time_figure = TrackingError::kModel,
                         .time_figure_legend = "MR-H∞ eq.16 vs q_m",
                         .time_figure_color = 2},
    ControllerKindTraits{.kind = ControllerKind::kMrHinfPreshaped,
                         .name = "mrhinf_preshaped",
                         .description = "`mrhinf` with the reference pre-shaped, r = p + "
                                        "(2ζ/ωn)ṗ + p̈/ωn²",
                         .label = "eq. 16 pre-shaped",
                         .family = ControllerFamily::kMrHinf,
                         .hinf = HinfSource::kPublishedWhereGiven,
                         .preshape = true,
                         .reference_model = true,
                         .time_figure = TrackingError::kPath,
                         .time_figure_legend = "MR-H∞ eq.16, pre-shaped, vs circle",
                         .time_figure_color = 3},
    ControllerKindTraits{.kind = ControllerKind::kMrHinfSynth,
                         .name = "mrhinf_synth",
                         .description = "MRC + our H∞ synthesis from eq. 15's weights",
                         .label = "synthesised",
                         .family = ControllerFamily::kMrHinf,
                         .hinf = HinfSource::kSynthesised,
                         .reference_model = true,
                         .compared_vs_model = true},
    ControllerKindTraits{.kind = ControllerKind::kPidFeedforward,
                         .name = "pid_ff",
                         .description = "`pid` + the model-inverse feedforward of eq. 2",
                         .label = "PID + feedforward",
                         .family = ControllerFamily::kPid,
                         .feedforward = true,
                         .time_figure = TrackingError::kPath,
                         .time_figure_legend = "PID + feedforward vs circle",
                         .time_figure_color = 4},
};

inline constexpr std::size_t kControllerKindCount = kControllerKinds.size();

/// The row of `kind`.
constexpr const ControllerKindTraits& controller_kind_traits(ControllerKind kind) {
  return kControllerKinds[static_cast<std::size_t>(kind)];
}

/// The row named `name`; nullptr when no kind has that name.
const ControllerKindTraits* find_controller_kind(std::string_view name);

/// The names in table order (for readers that offer a choice among them).
constexpr std::array<std::string_view, kControllerKindCount> controller_kind_names() {
  std::array<std::string_view, kControllerKindCount> names{};
  for (std::size_t i = 0; i < kControllerKindCount; ++i) names[i] = kControllerKinds[i].name;
  return names;
}

/// The baseline kind's row (the one with `baseline`).
const ControllerKindTraits& baseline_controller_kind();

std::string_view to_string(ControllerKind kind);

}  // namespace maglev::manipulator
