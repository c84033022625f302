#include "manipulator/controller_kinds.h"

namespace maglev::manipulator {

namespace {

// The table is indexed by the enumerator: each row sits at its kind's place, and exactly one
// kind is the baseline.
constexpr bool rows_in_enum_order() {
  for (std::size_t i = 0; i < kControllerKindCount; ++i)
    if (static_cast<std::size_t>(kControllerKinds[i].kind) != i) return false;
  return true;
}
constexpr int baselines() {
  int n = 0;
  for (const auto& k : kControllerKinds) n += k.baseline ? 1 : 0;
  return n;
}
static_assert(rows_in_enum_order(), "kControllerKinds: rows out of ControllerKind order");
static_assert(baselines() == 1, "kControllerKinds: exactly one baseline kind");

}  // namespace

const ControllerKindTraits* find_controller_kind(std::string_view name) {
  for (const auto& k : kControllerKinds)
    if (k.name == name) return &k;
  return nullptr;
}

const ControllerKindTraits& baseline_controller_kind() {
  for (const auto& k : kControllerKinds)
    if (k.baseline) return k;
  return kControllerKinds.front();  // unreachable: static_assert above
}

std::string_view to_string(ControllerKind kind) { return controller_kind_traits(kind).name; }

}  // namespace maglev::manipulator
