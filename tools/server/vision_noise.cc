#include "tools/server/vision_noise.h"

#include "sim/splitmix64.h"

namespace naowalk::server {

VisionNoise::VisionNoise(const VisionNoiseSettings& settings, uint64_t seed)
    : settings_(settings), draws_(sim::SplitMix64(seed ^ 0x766973696f6e0000ull)) {
  if (!settings_.enabled) return;
  // Uniform within +-calibration_m per axis, from a stream of its own.
  uint64_t stream = sim::SplitMix64(seed ^ 0x63616c6962726174ull);
  for (int k = 0; k < 3; ++k)
    calibration_[k] = (2.0 * sim::UniformFromSplitMix64(stream) - 1.0) * settings_.calibration_m;
}

void VisionNoise::Perturb(protocol::Polar* q) {
  if (!settings_.enabled) return;
  q->distance_m += draws_.Normal(settings_.distance_sigma) * q->distance_m / 100.0;
  q->horizontal_deg += draws_.Normal(settings_.horizontal_sigma_deg);
  q->vertical_deg += draws_.Normal(settings_.vertical_sigma_deg);
}

}  // namespace naowalk::server
