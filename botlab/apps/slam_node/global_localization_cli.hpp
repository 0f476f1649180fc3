#pragma once
// The slam program's global-localization and confidence options (declared by add_slam_options).
//   --global-localization    localization only, no initial pose: slam::use_global_localization
//                            (spread over free space, augmented MCL, KLD-sampling)
//   --global-particles N, --min-clearance M, --global-min-ess N, --global-max-ess-fraction F,
//   --respread B, --roughen-xy M, --roughen-theta R, --no-kld, --kld-max-particles N,
//   --kld-epsilon E, --kld-bin-size M, --kld-bin-size-rad R,
//   --confidence-* (slam::LocalizationConfidenceOptions)
#include <CLI/CLI.hpp>

#include "botlab/slam/slam_core.hpp"

namespace botlab {

struct GlobalLocalizationFlags {
  bool global_localization = false;
  bool no_kld = false;
};

// Declares the options on `app`, bound to `slam` (its defaults shown) and `flags`.
void add_global_localization_options(CLI::App& app, slam::SlamOptions& slam, GlobalLocalizationFlags& flags);

// After parsing: with --global-localization, the options of slam::use_global_localization
// (KLD-sampling unless --no-kld). Throws std::invalid_argument unless in localization only.
void resolve_global_localization(const GlobalLocalizationFlags& flags, slam::SlamOptions& slam);

}  // namespace botlab
