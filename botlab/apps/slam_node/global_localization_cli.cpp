#include "botlab/apps/slam_node/global_localization_cli.hpp"

#include <stdexcept>

namespace botlab {

namespace {

// The initial spread over free space, augmented MCL's tempering and roughening, KLD-sampling.
void add_spread_options(CLI::App& app, slam::SlamOptions& s, GlobalLocalizationFlags& flags) {
  const char* g = "Global localization";
  app.add_flag("--global-localization", flags.global_localization,
               "Localization only with no initial pose: particles spread over the map's free space, augmented MCL, "
               "KLD-sampling")
      ->group(g);
  app.add_option("--global-particles", s.global.initial_particles, "Particles of the initial spread")
      ->check(CLI::Range(1, slam::kMaxParticles))
      ->capture_default_str()
      ->group(g);
  app.add_option("--min-clearance", s.global.min_clearance_m,
                 "Spread and injection: free cells this clear of obstacles [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(g);
  app.add_option("--global-min-ess", s.global.min_effective_particles,
                 "Until confident: temper each scan to keep this effective sample size (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(g);
  app.add_option("--global-max-ess-fraction", s.global.max_ess_fraction,
                 "Until confident: the tempering's ESS target is at most this fraction of the particles")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str()
      ->group(g);
  app.add_option("--respread", s.global.respread_when_lost,
                 "Spread fresh particles when confidence is lost or the cloud does not fit the scans (true/false)")
      ->capture_default_str()
      ->group(g);
  app.add_option("--roughen-xy", s.global.roughen_xy_m, "Until confident: jitter of resampled particles [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(g);
  app.add_option("--roughen-theta", s.global.roughen_theta_rad, "Until confident: jitter of resampled particles [rad]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(g);
  app.add_flag("--no-kld", flags.no_kld,
               "Global localization without KLD-sampling: num-particles after the first resampling")
      ->group(g);
  app.add_option("--kld-max-particles", s.filter.kld.max_particles,
                 "KLD-sampling: most particles (at least --global-particles)")
      ->check(CLI::Range(1, slam::kMaxParticles))
      ->capture_default_str()
      ->group(g);
  app.add_option("--kld-epsilon", s.filter.kld.epsilon, "KLD-sampling: K-L divergence bound")
      ->check(CLI::Range(1e-6, 0.999999))
      ->capture_default_str()
      ->group(g);
  app.add_option("--kld-bin-size", s.filter.kld.bin_size_m, "KLD-sampling: bin size in x and y [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(g);
  app.add_option("--kld-bin-size-rad", s.filter.kld.bin_size_rad, "KLD-sampling: bin size in heading [rad]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(g);
}

// The hypothesis tracker: look-alike places, rival particles, mode clustering.
void add_hypothesis_options(CLI::App& app, slam::SlamOptions& s) {
  const char* h = "Global localization: hypotheses and look-alike places";
  slam::HypothesisTrackerOptions& t = s.hypotheses;
  app.add_option("--look-alikes", t.search_look_alikes,
                 "Before confidence, search the map for places where the recent scans fit about as well (true/false)")
      ->capture_default_str()
      ->group(h);
  app.add_option(
         "--look-alike-score-margin", t.look_alikes.distinct_score_margin,
         "A place is told apart when its fine score (log-likelihood per endpoint) is this far below the winner's")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(h);
  app.add_option("--look-alike-evidence", t.look_alikes.distinct_evidence_nats,
                 "A place is told apart when the recent scans' tempered log-likelihood there is this far below the "
                 "winner's [nats] (0: never), unless the filter has believed in it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(h);
  app.add_option("--look-alike-min-deficit", t.look_alikes.distinct_min_mean_deficit,
                 "... and its fine score at least this far below the winner's (log-likelihood per endpoint)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(h);
  app.add_option("--look-alike-min-fraction", t.look_alikes.distinct_min_fraction,
                 "A place is told apart when at least this fraction of the recent endpoints fit at the winner only")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(h);
  app.add_option("--look-alike-ratio", t.look_alikes.distinct_ratio,
                 "... and at least this many times the endpoints that fit at the place only")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str()
      ->group(h);
  app.add_option("--look-alike-keyframes", t.look_alikes.max_keyframes, "Recent scans kept for the search")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str()
      ->group(h);
  app.add_option("--look-alike-spacing", t.look_alikes.keyframe_spacing_m, "A new keyframe after this much motion [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(h);
  app.add_option("--look-alike-coarse-ratio", t.look_alikes.coarse_min_ratio,
                 "Coarse candidates score at least this fraction of the winner's coarse score")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str()
      ->group(h);
  app.add_option("--rival-particles", t.add_rival_particles,
                 "Add particles at rivals the particle set does not hold (true/false)")
      ->capture_default_str()
      ->group(h);
  app.add_option("--hypothesis-bin", t.modes.bin_xy_m, "Mode clustering: histogram bin in x and y [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(h);
  app.add_option("--confidence-min-mode-weight", s.confidence.min_mode_weight,
                 "Confident: the heaviest mode holds at least this fraction of the weight")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(h);
}

// slam::LocalizationConfidenceOptions: when the estimate is confident, when it is lost.
void add_confidence_options(CLI::App& app, slam::SlamOptions& s) {
  const char* c = "Localization confidence";
  slam::LocalizationConfidenceOptions& o = s.confidence;
  app.add_option("--confidence-max-position-std", o.max_position_std_m,
                 "Confident: weighted position spread at most [m]")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-max-heading-std", o.max_heading_std_rad,
                 "Confident: circular heading spread at most [rad]")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-near-radius", o.near_radius_m, "Weight near the estimate: within this distance [m]")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-near-heading", o.near_heading_rad, "Weight near the estimate: and this heading [rad]")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-min-weight-near", o.min_weight_near,
                 "Confident: at least this fraction of the weight near")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-scans", o.scans_to_confirm, "Confident after this many passing scans in a row")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-lose-factor", o.lose_factor,
                 "Kept while the spreads are within this multiple of the limits")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-keep-weight-near", o.min_weight_near_to_keep,
                 "Kept while at least this fraction of the weight is near")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-lose-scans", o.scans_to_lose, "Lost after this many failing scans in a row")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-fit-distance", o.fit_distance_m,
                 "An endpoint fits the map within this distance of an obstacle [m]")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-min-fit", o.min_fit_fraction,
                 "Confident: at least this fraction of the endpoints fit (0: no fit test)")
      ->capture_default_str()
      ->group(c);
  app.add_option("--confidence-keep-fit", o.min_fit_fraction_to_keep, "Kept while at least this fraction fit")
      ->capture_default_str()
      ->group(c);
}

}  // namespace

void add_global_localization_options(CLI::App& app, slam::SlamOptions& s, GlobalLocalizationFlags& flags) {
  add_spread_options(app, s, flags);
  add_hypothesis_options(app, s);
  add_confidence_options(app, s);
}

void resolve_global_localization(const GlobalLocalizationFlags& flags, slam::SlamOptions& s) {
  if (!flags.global_localization) return;
  if (s.mode != slam::SlamMode::kLocalizationOnly) {
    throw std::invalid_argument("--global-localization needs --localization-only MAP");
  }
  slam::use_global_localization(s);
  if (flags.no_kld) s.filter.kld.enabled = false;
}

}  // namespace botlab
