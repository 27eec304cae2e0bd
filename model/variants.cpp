#include "model/variants.hpp"

#include "base/errors.hpp"

namespace wmsim {

namespace {

VariantPreset beyond(std::string name, std::string localization, std::string ball, std::string teammates,
                     std::string description) {
  VariantPreset p{std::move(name),       std::move(localization), std::move(ball), std::move(teammates), true,
                  std::move(description)};
  p.ball_walls = true;
  p.thesis = false;
  return p;
}

std::vector<VariantPreset>& table() {
  // docs/thesis.md §5: each builds on the one before it. Adding a variant is one line here.
  static std::vector<VariantPreset> t = {
      {"O", "naive", "raw", "raw", false, "odometry only; the newest ball sighting; teammates as they broadcast"},
      {"P", "pose_pf", "kf", "raw", true, "pose particle filter (AMCL); ball Kalman filter"},
      {"Q", "pose_twist_pf", "kf", "raw", true, "pose + twist particle filter; ball Kalman filter"},
      {"R", "pose_twist_pf", "pf", "raw", true, "pose + twist particle filter; ball particle filter"},
      {"RB", "pose_twist_pf", "pf", "raw", false, "R without time compensation"},
      {"S", "pose_twist_pf", "oosm_pf", "raw", true, "out-of-sequence ball particle filter"},
      {"SB", "pose_twist_pf", "oosm_pf_optional", "raw", true, "S with negative information (ball not seen)"},
      {"SC", "pose_twist_pf", "oosm_kf", "raw", true, "out-of-sequence ball Kalman filter"},
      {"SD", "pose_twist_pf", "oosm_kf_combined", "raw", true, "SC with same-time sightings combined"},
      {"T", "pose_twist_pf", "oosm_pf", "vision_pf", true, "S with vision-corrected teammates (the thesis's best)"},
      // Beyond the thesis (docs/results.md): each the test of one hypothesis, with the walls in
      // the ball's predictions.
      beyond("SV", "pose_twist_pf", "oosm_kf_vision", "raw", "SC with the anisotropic vision noise as R"),
      beyond("SBO", "pose_twist_pf", "oosm_pf_occlusion", "raw", "SB whose negative information respects occlusion"),
      beyond("SI", "pose_twist_pf", "oosm_imm", "raw", "interacting multiple models (rolling, kicked) for the ball"),
      beyond("SX", "pose_twist_pf", "ci_kf", "raw", "teammates' ball estimates fused by covariance intersection"),
      beyond("SR", "pose_twist_pf", "oosm_kf_retrodiction", "raw", "SV with late data by one-step retrodiction"),
      beyond("TK", "pose_twist_pf_kld", "oosm_pf", "vision_pf", "T with KLD-sampling localization"),
      beyond("TE", "pose_twist_ekf", "oosm_pf", "vision_pf",
             "T with the pose + twist extended Kalman filter localizer"),
      beyond("U", "pose_twist_ekf", "oosm_kf_vision", "vision_pf",
             "the best variant: EKF localization, the vision-noise OOSM Kalman ball filter, the walls"),
      beyond("UK", "pose_twist_ekf", "oosm_kf_vision", "vision_kf",
             "U with a Kalman filter per teammate instead of a particle filter: U for large teams"),
  };
  return t;
}

}  // namespace

bool is_name_part(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

const std::vector<VariantPreset>& variant_presets() { return table(); }

const VariantPreset* find_variant(std::string_view name) {
  for (const VariantPreset& p : table())
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> variant_names() {
  std::vector<std::string> out;
  for (const VariantPreset& p : table()) out.push_back(p.name);
  return out;
}

std::vector<std::string> thesis_variant_names() {
  std::vector<std::string> out;
  for (const VariantPreset& p : table())
    if (p.builtin && p.thesis) out.push_back(p.name);
  return out;
}

int variant_rank(std::string_view name) {
  int rank = 0;
  for (const VariantPreset& p : table()) {
    if (!p.builtin) continue;
    if (p.name == name) return rank;
    ++rank;
  }
  return rank;
}

void register_variant(VariantPreset preset) {
  preset.builtin = false;
  if (!is_name_part(preset.name) || preset.name.size() > 32) {
    throw InputError("variant name '" + preset.name + "' is not allowed; allowed: 1 to 32 letters, digits or '_'");
  }
  if (find_variant(preset.name)) throw InputError("variant " + preset.name + " is registered twice");
  table().push_back(std::move(preset));
}

}  // namespace wmsim
