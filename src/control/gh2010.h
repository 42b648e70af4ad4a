// SCONE's ControllerGH2010v12 (Geyer & Herr 2010 reflexes in SCONE's GaitStateController +
// ReflexController form): an immutable ControllerSpec (reflex set, muscle order, parameter layout),
// a mutable ReflexState (delayed sensor history, per-leg gait state) and compute_excitations()
// between them. Equations: model-spec §3.1–3.3.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "control/gait_state.h"
#include "control/parameters.h"
#include "control/sensor_history.h"

namespace exo::control {

/// The three reflex types GH2010v12 uses (SCONE MuscleReflex, ConditionalMuscleReflex, DofReflex).
enum class ReflexKind : std::uint8_t { kMuscle, kConditionalMuscle, kDof };

/// A reflex coefficient: a parameter of the layout (param ≥ 0) or a fixed number.
struct Coef {
  int param = -1;      ///< index into ControllerSpec::layout, or −1 for a fixed value.
  double fixed = 0.0;  ///< value when param < 0.

  double value(const ReflexGains& g) const {
    return param >= 0 ? g.values[static_cast<std::size_t>(param)] : fixed;
  }
};

/// The DoF sensor channels the controller reads (pelvis_tilt is unsided; knee_angle per leg).
enum class DofSource : std::uint8_t { kNone, kPelvisTilt, kKneeAngle };

/// One reflex of the controller file, instantiated for both legs with shared coefficients
/// (symmetric = 1).
struct ReflexSpec {
  ReflexKind kind = ReflexKind::kMuscle;
  StateMask states;    ///< active while the leg's state is in this mask.
  std::string target;  ///< target muscle without side ("vasti").
  std::string source;  ///< source muscle without side, or the DoF name ("pelvis_tilt").
  double delay = 0.0;  ///< one-way neural delay [s] applied to every sensor this reflex reads.
  Coef C0;             ///< constant excitation [1].

  /* MuscleReflex: u = C0 + Σ K·g(X(t − delay) − X0), g(x) = x if allow_neg else max(0, x) */
  /// Which terms exist: SCONE creates a term (and its sensor) only when its gain is in the file.
  bool has_L = false, has_V = false, has_F = false;
  Coef KL, L0{-1, 1.0};  ///< length gain [1] and offset [l_opt] (SCONE default L0 = 1).
  Coef KV, V0;  ///< velocity gain [s/l_opt], offset [l_opt/s] (DofReflex: [s/rad], [rad/s]).
  Coef KF, F0;  ///< force gain [1] and offset [F_max].
  /// Whether a term may go negative; SCONE MuscleReflex defaults (DofReflex: allow_neg_V = true).
  bool allow_neg_L = true, allow_neg_V = false, allow_neg_F = true;
  std::array<int, 2> source_muscle{-1, -1};  ///< index of the source muscle per leg (right, left).

  /* DofReflex: u = C0 + KP·(P0 − P(t − d)) + KV·(V0 − Ṗ(t − d)) (SCONE sign), allow_neg_P/V = 1 */
  DofSource dof = DofSource::kNone;
  Coef KP, P0;              ///< position gain [1/rad] and target [rad].
  bool allow_neg_P = true;  ///< SCONE DofReflex default.

  /* ConditionalMuscleReflex: only C0 when the condition DoF, delayed by `delay`, lies outside
     [pos_min, pos_max] and moves further out (signbit(violation) == signbit(velocity)) */
  DofSource condition_dof = DofSource::kNone;
  Coef pos_min{-1, -1e12}, pos_max{-1, 1e12};  ///< [rad], SCONE defaults ±1e12.

  std::array<int, 2> target_muscle{-1, -1};  ///< index of the target muscle per leg (right, left).
};

/// The ControllerGH2010 variants whose parameter files SCONE publishes for H0914, each transcribed from its .scone:
///   v12  Tutorials3/controllers/ControllerGH2010v12.scone (SCONE's Examples3 scenarios): 35 parameters.
///   v11  Tutorials3/controllers/ControllerGH2010v11.scone: v12 plus the swing-phase pelvis-tilt velocity term
///        KV on iliopsoas that v12 comments out (S11000.iliopsoas-pelvis_tilt.KV): 36 parameters.
///   v9   Tutorials2/data/ControllerGH2010v9.scone and Benchmarks/230119.H0914.GH2010.D30/config.scone: v11 with
///        the two swing length reflexes on iliopsoas (from iliopsoas and from hamstrings) at SCONE's default
///        allow_neg_L = 1, where v11 and v12 set 0: the same 36 names, other dynamics.
enum class Gh2010Variant { kV12, kV11, kV9 };
/// "v12", "v11", "v9".
const char* to_string(Gh2010Variant v);
/// The variant named `name` ("v12" ...); InputError naming `where` and the known variants otherwise.
Gh2010Variant parse_gh2010_variant(std::string_view name, std::string_view where);
/// Every variant, in the order above.
inline constexpr Gh2010Variant kAllGh2010Variants[] = {Gh2010Variant::kV12, Gh2010Variant::kV11, Gh2010Variant::kV9};
/// "v12, v11, v9": the variants for messages.
std::string gh2010_variant_names();

/// Everything fixed about a controller: the muscle order of the model, the parameter layout and the
/// reflex set.
struct ControllerSpec {
  std::vector<std::string> muscles;  ///< the model's muscles in actuator order (sided SCONE names).
  std::vector<int> mirror;           ///< per muscle, the index of the same muscle on the
                                     ///< other side (−1: none).
  ParamLayout layout;                ///< the flat parameter vector, .par order.
  std::size_t stance_load_threshold = 0;  ///< layout index of stance_load_threshold [BW].
  GaitStateOptions gait;                  ///< fixed state-machine options (SCONE defaults for v12).
  std::vector<ReflexSpec> reflexes;  ///< in controller-file order (the order SCONE sums them in).
  double control_step = 0.005;       ///< [s] fixed_control_step_size of the
                                     ///< scenarios; call once per step.
  double min_excitation = 0.01;  ///< clamp of the summed input [1] (SCONE min_muscle_activation).
  double max_excitation = 1.0;   ///< [1] (max_muscle_activation).
  double max_delay = 0.0;        ///< longest reflex delay [s] (sensor history horizon).
  Gh2010Variant variant = Gh2010Variant::kV12;  ///< which ControllerGH2010 this is.
};

/// The controller for the model's muscles `muscle_names` (any order; each of hamstrings, glut_max,
/// iliopsoas, vasti, gastroc, soleus, tib_ant with _r and _l must be there, others only get
/// min_excitation). Parameters: 7 initial-state offsets, stance_load_threshold and the 27 reflex
/// coefficients of ControllerGH2010v12.scone, with its initial means and bounds. Throws InputError
/// naming a missing muscle.
ControllerSpec make_gh2010v12_spec(std::span<const std::string> muscle_names);
/// The same for any variant (make_gh2010v12_spec is variant v12).
ControllerSpec make_gh2010_spec(std::span<const std::string> muscle_names, Gh2010Variant variant);

/// The variant a parameter file belongs to, judged by its names alone (`names`, in any order): the first of v12,
/// v11 whose parameter names are exactly these (v9 has v11's names: only `--variant v9` or controller.variant picks
/// it). Otherwise an InputError naming `file`, the first name no variant has (or the first one missing) and the
/// variant that came closest (most names in common).
Gh2010Variant variant_of_names(const std::vector<std::string>& names, const std::string& file);

/// Index of a muscle by its sided name, or −1.
int find_muscle(const ControllerSpec& spec, std::string_view name);

/// One muscle's sensors at the current time (SCONE MuscleForce/Length/VelocitySensor).
struct MuscleSensors {
  double F = 0.0;  ///< tendon force / F_max [1].
  double L = 1.0;  ///< fibre length / l_opt [1].
  double V = 0.0;  ///< fibre velocity / l_opt [1/s] (not divided by v_max; negative = shortening).
};

/// A DoF's position and speed.
struct DofSensors {
  double value = 0.0;  ///< [rad]
  double speed = 0.0;  ///< [rad/s]
};

/// Sensor values at one time, as the simulation measures them (not delayed: the controller delays
/// them).
struct ControllerInput {
  double time = 0.0;  ///< simulation time [s]; must not decrease between calls.
  std::span<const MuscleSensors> muscles;  ///< one per ControllerSpec::muscles entry, same order.
  std::array<LegGaitInput, 2> legs;      ///< load and sagittal foot position per leg (right, left).
  DofSensors pelvis_tilt;                ///< pelvis (= trunk) pitch, > 0 backward lean.
  std::array<DofSensors, 2> knee_angle;  ///< knee angle per leg (right, left), 0
                                         ///< straight, < 0 flexion.
};

/// Everything that changes while a controller runs: the sensor history and each leg's gait state.
struct ReflexState {
  SensorHistory history;
  std::array<GaitState, 2> legs{GaitState::kUnknown, GaitState::kUnknown};  ///< right, left.
  std::vector<double> frame;   ///< scratch: one history frame.
  std::vector<double> inputs;  ///< scratch: summed reflex inputs per muscle (before the clamp).
};

/// A fresh state (empty history, both legs Unknown) sized for `spec`.
ReflexState make_reflex_state(const ControllerSpec& spec);

/// Appends a controller's running state as one block (core/state_vector.h): both legs' gait states and the
/// sensor history (the delay buffers); the rest of ReflexState is scratch.
void save_reflex_state(const ReflexState& state, StateWriter& out);
/// A state from a save_reflex_state() block of a controller of the same spec; InputError naming the block when
/// it does not fit.
ReflexState restore_reflex_state(const ControllerSpec& spec, StateReader& in);

/// One control step (SCONE GaitStateController::ComputeControls): records the sensors in the
/// history, advances the gait state machine (not when `input.time` equals the previous call's time,
/// which only replaces that sample — SCONE updates states once per successful step — unless a leg
/// is still Unknown), sums every active reflex of each leg with its delayed sensors and writes
/// clamp(Σ, min_excitation, max_excitation) per muscle into `excitations` (ControllerSpec::muscles
/// order). Call it once per control step, before advancing the simulation with its excitations.
/// SCONE's start: one call at t = 0 with the fibres equilibrated at activation 0.05, whose
/// excitations re-equilibrate the fibres; the next call is at t = control_step. Non-finite sensor
/// values give non-finite excitations, which the simulator reports as a numerical failure.
void compute_excitations(const ControllerSpec& spec, const ReflexGains& gains,
                         const ControllerInput& input, ReflexState& state,
                         std::span<double> excitations);

/// As above, returning the excitations.
std::vector<double> compute_excitations(const ControllerSpec& spec, const ReflexGains& gains,
                                        const ControllerInput& input, ReflexState& state);

}  // namespace exo::control
