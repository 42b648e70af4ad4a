#include "control/gait_state.h"

#include <array>

#include "core/error.h"

namespace exo::control {

namespace {
constexpr std::array<std::string_view, 6> kNames = {"EarlyStance", "LateStance", "Liftoff",
                                                    "Swing",       "Landing",    "Unknown"};

/* the per-leg flags of UpdateLegStates */
struct LegFlags {
  bool stance = false;       // load > stance threshold
  bool swing = false;        // load <= swing threshold
  bool late_stance = false;  // sagittal_pos < late_stance_threshold · leg_length
  bool liftoff = false;      // sagittal_pos < liftoff_threshold · leg_length
  bool landing = false;      // sagittal_pos > landing_threshold · leg_length
};
}  // namespace

std::string_view gait_state_name(GaitState state) {
  auto i = static_cast<std::size_t>(state);
  EXO_DEMAND(i < kNames.size(), "invalid gait state");
  return kNames[i];
}

StateMask StateMask::parse(std::string_view names, std::string_view where) {
  StateMask mask;
  std::size_t pos = 0;
  while (pos < names.size()) {
    while (pos < names.size() && names[pos] == ' ') ++pos;
    std::size_t end = pos;
    while (end < names.size() && names[end] != ' ') ++end;
    if (end > pos) {
      std::string_view token = names.substr(pos, end - pos);
      bool found = false;
      for (int s = 0; s < kGaitStateCount; ++s) {
        if (kNames[static_cast<std::size_t>(s)] == token) {
          mask.bits = static_cast<std::uint8_t>(mask.bits | (1u << s));
          found = true;
        }
      }
      if (!found) {
        throw InputError(where, "unknown gait state \"" + std::string(token) +
                                    "\" (expected EarlyStance, LateStance, "
                                    "Liftoff, Swing or Landing)");
      }
    }
    pos = end;
  }
  if (mask.bits == 0) throw InputError(where, "empty gait state list");
  return mask;
}

bool StateMask::contains(GaitState state) const {
  if (state == GaitState::kUnknown) return false;
  return (bits >> static_cast<unsigned>(state)) & 1u;
}

std::string StateMask::prefix() const {
  std::string s = "S";
  for (int i = kGaitStateCount - 1; i >= 0; --i) s += ((bits >> i) & 1u) ? '1' : '0';
  return s;
}

void update_gait_states(const GaitStateOptions& options, double stance_load_threshold,
                        const std::array<LegGaitInput, 2>& legs, std::array<GaitState, 2>& states) {
  double swing_threshold = options.swing_load_threshold.value_or(stance_load_threshold);
  std::array<LegFlags, 2> f;
  for (int i = 0; i < 2; ++i) {
    const LegGaitInput& in = legs[static_cast<std::size_t>(i)];
    LegFlags& fl = f[static_cast<std::size_t>(i)];
    fl.stance = in.load > stance_load_threshold;
    fl.swing = in.load <= swing_threshold;
    fl.late_stance = in.sagittal_pos < options.leg_length * options.late_stance_threshold;
    fl.liftoff = in.sagittal_pos < options.leg_length * options.liftoff_threshold;
    fl.landing = in.sagittal_pos > options.leg_length * options.landing_threshold;
  }
  for (std::size_t i = 0; i < 2; ++i) {
    const LegFlags& me = f[i];
    const LegFlags& other = f[i ^ 1];
    double pos = legs[i].sagittal_pos;
    double other_pos = legs[i ^ 1].sagittal_pos;
    /* the other leg can take the load and this foot trails it */
    bool handover = other.stance && pos < other_pos;
    GaitState s = states[i];
    switch (states[i]) {
      case GaitState::kUnknown:
        if (me.stance) {
          if (handover)
            s = GaitState::kLiftoff;
          else if (me.late_stance)
            s = GaitState::kLateStance;
          else
            s = GaitState::kEarlyStance;
        } else {
          s = me.landing ? GaitState::kLanding : GaitState::kSwing;
        }
        break;
      case GaitState::kEarlyStance:
        if (handover)
          s = GaitState::kLiftoff;
        else if (me.late_stance)
          s = GaitState::kLateStance;
        break;
      case GaitState::kLateStance:
        if (handover || me.liftoff) s = GaitState::kLiftoff;
        break;
      case GaitState::kLiftoff:
        if (me.swing) s = GaitState::kSwing;
        break;
      case GaitState::kSwing:
        /* both tests in SCONE's order; they exclude each other */
        if (me.stance && pos > other_pos) s = GaitState::kEarlyStance;
        if (!me.stance && me.landing) s = GaitState::kLanding;
        break;
      case GaitState::kLanding:
        if (me.stance) s = GaitState::kEarlyStance;
        break;
    }
    states[i] = s;
  }
}

}  // namespace exo::control
