#include "bounds/constructions/registry.h"

#include "bounds/constructions/paper/paper_construction.h"

namespace fbv::bounds {

const std::vector<const Construction*>& Constructions() {
  // One line per construction, in the order they run and are reported.
  static const std::vector<const Construction*> all = {
      &PaperConstruction::Instance(),
  };
  return all;
}

const Construction* FindConstruction(std::string_view id) {
  for (const Construction* c : Constructions())
    if (c->id() == id) return c;
  return nullptr;
}

int ChooseBest(const std::vector<ConstructionResult>& results) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(results.size()); ++i) {
    const ConstructionResult& r = results[i];
    if (r.certificate.verdict != Verdict::kCertified) continue;
    if (best < 0 || r.delta.lower() > results[best].delta.lower()) best = i;
  }
  if (best >= 0) return best;
  for (int i = 0; i < static_cast<int>(results.size()); ++i)
    if (results[i].certificate.verdict == Verdict::kRefuted) return i;
  return results.empty() ? -1 : 0;
}

}  // namespace fbv::bounds
