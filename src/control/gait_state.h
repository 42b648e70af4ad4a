// The per-leg gait state machine of SCONE's GaitStateController (EarlyStance, LateStance, Liftoff,
// Swing, Landing), driven by leg load and the sagittal foot position relative to the pelvis
// (model-spec §3.2).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace exo::control {

/// A leg's gait phase; the numbering is SCONE's (bit i of a state mask is state i); kUnknown before
/// the first update.
enum class GaitState : std::uint8_t {
  kEarlyStance = 0,
  kLateStance = 1,
  kLiftoff = 2,
  kSwing = 3,
  kLanding = 4,
  kUnknown = 5,
};

/// Number of real gait states (kUnknown excluded).
inline constexpr int kGaitStateCount = 5;

/// Legs are indexed 0 = right, 1 = left throughout the controller; each leg's opposite is `leg ^
/// 1`.
inline constexpr int kRightLeg = 0;
inline constexpr int kLeftLeg = 1;

/// SCONE's name of a state ("EarlyStance", …, "Unknown").
std::string_view gait_state_name(GaitState state);

/// A set of gait states (SCONE ConditionalController `states`).
struct StateMask {
  std::uint8_t bits = 0;  ///< bit i set = state i included.

  /// The mask of a space-separated list of SCONE state names ("EarlyStance LateStance"); throws
  /// InputError on an unknown or empty list (the `where` string names the caller's source).
  static StateMask parse(std::string_view names, std::string_view where);
  bool contains(GaitState state) const;
  /// SCONE's parameter prefix: "S" + the bits from Landing down to EarlyStance, e.g. "S00011" (no
  /// dot).
  std::string prefix() const;
};

/// Fixed options of the state machine (GaitStateController properties, SCONE defaults).
struct GaitStateOptions {
  /// Swing threshold on the leg load [BW]; unset = the stance threshold (SCONE default).
  std::optional<double> swing_load_threshold;
  double landing_threshold = 0.0;  ///< × leg_length [m]: foot ahead of the
                                   ///< pelvis by more → Landing allowed.
  double late_stance_threshold =
      0.0;  ///< × leg_length [m]: foot behind the pelvis by more → LateStance.
  double liftoff_threshold = -1.0;  ///< × leg_length [m]; the default −1 never triggers.
  double leg_length = 1.0;          ///< [m]; only scales the three position thresholds.
};

/// What the state machine reads of one leg at the current time (not delayed: leg_load_sensor_delay
/// = 0).
struct LegGaitInput {
  double load = 0.0;          ///< |ground reaction force of this leg| / body weight [1].
  double sagittal_pos = 0.0;  ///< x(foot COM) − x(pelvis COM) in ground [m]
                              ///< (calcn COM vs pelvis COM).
};

/// Advances both legs once (one successful integration/control step), exactly as SCONE's
/// GaitStateController::UpdateLegStates: every condition is taken from this step's inputs, so the
/// result does not depend on the order of the legs. `stance_load_threshold` [BW] is the optimised
/// parameter.
void update_gait_states(const GaitStateOptions& options, double stance_load_threshold,
                        const std::array<LegGaitInput, 2>& legs, std::array<GaitState, 2>& states);

}  // namespace exo::control
