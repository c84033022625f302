#include "app/verb_registry.h"

#include <algorithm>

namespace maglev::app {

namespace {
std::vector<Verb>& registry() {
  static std::vector<Verb> verbs;  // constructed on first use: safe from static-init order
  return verbs;
}
}  // namespace

bool register_verb(Verb verb) {
  auto& verbs = registry();
  verbs.push_back(std::move(verb));
  std::sort(verbs.begin(), verbs.end(),
            [](const Verb& a, const Verb& b) { return a.name < b.name; });
  return true;
}

const std::vector<Verb>& registered_verbs() { return registry(); }

}  // namespace maglev::app
