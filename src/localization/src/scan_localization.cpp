#include "brigade/localization/scan_localization.hpp"

#include <algorithm>
#include <cmath>

#include "brigade/core/error.hpp"

namespace brigade::localization {

ScanLocalizationResult localizeScan(Localizer& localizer, const PreparedScan& scan,
                                    const ScanLocalizationOptions& o) {
  if (o.iterations < 1) throw Error("localization: at least one iteration is needed");
  if (!(o.start_jitter >= 0) || !(o.end_jitter >= 0)) throw Error("localization: jitter must be >= 0");
  if (o.global) {
    localizer.initializeGlobal(o.box);
  } else {
    localizer.initialize(o.init, o.init_sigma);
  }
  const int working = localizer.params().particles;
  const double ratio = o.iterations > 1 ? std::pow(std::max(o.end_jitter, 1e-9) / std::max(o.start_jitter, 1e-9),
                                                   1.0 / (o.iterations - 1))
                                        : 1.0;
  double jitter = o.start_jitter;
  for (int it = 0; it < o.iterations; ++it) {
    localizer.weigh(scan);
    const int n = static_cast<int>(localizer.size());
    const bool hold = o.global && it < o.global_hold_iterations;
    localizer.resample(hold ? n : std::max(working, n / 2));
    localizer.jitter(jitter);
    jitter *= ratio;
  }
  localizer.weigh(scan);
  ScanLocalizationResult r;
  r.estimate = localizer.estimate();
  r.pose = r.estimate.pose;
  r.score = localizer.score(r.pose, scan);
  r.iterations = o.iterations;
  return r;
}

}  // namespace brigade::localization
