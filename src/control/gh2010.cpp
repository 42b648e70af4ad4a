#include "control/gh2010.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"

namespace exo::control {

namespace {

constexpr std::array<const char*, 7> kBaseMuscles = {"hamstrings", "glut_max", "iliopsoas", "vasti",
                                                     "gastroc",    "soleus",   "tib_ant"};
constexpr std::array<const char*, 2> kSideSuffix = {"_r", "_l"};

/* history channels: F, L, V per muscle; then pelvis_tilt, knee_r, knee_l (value, speed each) */
constexpr std::size_t kMuscleChannels = 3;
constexpr std::size_t kDofChannels = 6;

std::size_t dof_channel(std::size_t n_muscles, DofSource dof, std::size_t leg, bool speed) {
  std::size_t base = kMuscleChannels * n_muscles;
  std::size_t k = dof == DofSource::kPelvisTilt ? 0 : 2 + 2 * leg;
  return base + k + (speed ? 1 : 0);
}

/* CMA-ES initial std: auto_std_factor · |mean| (0.05 in GH2010v12), at least 0.01 (spot) */
double auto_std(double mean) { return std::max(0.05 * std::abs(mean), 0.01); }

/* `~mean<lower,upper>` of a .scone file */
struct Init {
  double mean, lower, upper;
};

/* Declares parameters and reflexes in SCONE's registration order (= its .par order). */
class Builder {
 public:
  explicit Builder(ControllerSpec& spec) : spec_(spec) {}

  Coef par(const std::string& name, Init init) {
    EXO_DEMAND(!spec_.layout.find(name).has_value(), "parameter declared twice: " + name);
    spec_.layout.params.push_back(ParamSpec{name, init.mean, auto_std(init.mean), init.lower,
                                            init.upper, ParamRole::kController, ""});
    return Coef{static_cast<int>(spec_.layout.size() - 1), 0.0};
  }

  void offset(const std::string& coordinate) {
    /* scenario: initial_state_offset = 0~0.01<-0.5,0.5> on every position except *_tx, *_ty */
    spec_.layout.params.push_back(ParamSpec{coordinate + ".offset", 0.0, 0.01, -0.5, 0.5,
                                            ParamRole::kInitialOffset, coordinate});
  }

  /* a reflex's parameter prefix: "S<mask>.<target>[-<source>]." (Reflex::GetParName) */
  static std::string prefix(const ReflexSpec& r) {
    std::string name = r.target == r.source ? r.target : r.target + "-" + r.source;
    return r.states.prefix() + "." + name + ".";
  }

  ReflexSpec& add(ReflexKind kind, const char* states, const char* target, const char* source,
                  double delay) {
    ReflexSpec r;
    r.kind = kind;
    r.states = StateMask::parse(states, "ControllerGH2010v12");
    r.target = target;
    r.source = source;
    r.delay = delay;
    if (kind == ReflexKind::kDof) {
      r.dof = DofSource::kPelvisTilt;
      r.allow_neg_V = true; /* DofReflex default */
    }
    spec_.reflexes.push_back(std::move(r));
    return spec_.reflexes.back();
  }

  /* MuscleReflex with KL and L0 */
  void length(const char* states, const char* target, const char* source, double delay, Init kl,
              Init l0, bool allow_neg_L) {
    ReflexSpec& r = add(ReflexKind::kMuscle, states, target, source, delay);
    std::string p = prefix(r);
    r.has_L = true;
    r.KL = par(p + "KL", kl);
    r.L0 = par(p + "L0", l0);
    r.allow_neg_L = allow_neg_L;
  }

  /* MuscleReflex with KF only */
  void force(const char* states, const char* target, const char* source, double delay, Init kf) {
    ReflexSpec& r = add(ReflexKind::kMuscle, states, target, source, delay);
    r.has_F = true;
    r.KF = par(prefix(r) + "KF", kf);
  }

  /* MuscleReflex with C0 only */
  void constant(const char* states, const char* target, double delay, Init c0) {
    ReflexSpec& r = add(ReflexKind::kMuscle, states, target, target, delay);
    r.C0 = par(prefix(r) + "C0", c0);
  }

 private:
  ControllerSpec& spec_;
};

void build(ControllerSpec& spec, Gh2010Variant variant) {
  Builder b(spec);
  for (const char* c : {"pelvis_tilt", "hip_flexion_r", "knee_angle_r", "ankle_angle_r",
                        "hip_flexion_l", "knee_angle_l", "ankle_angle_l"}) {
    b.offset(c);
  }
  spec.stance_load_threshold = spec.layout.size();
  b.par("stance_load_threshold", {0.2, 0.001, 1.0});

  constexpr const char* kAll = "EarlyStance LateStance Liftoff Swing Landing";
  constexpr const char* kStanceLo = "EarlyStance LateStance Liftoff";
  constexpr const char* kStance = "EarlyStance LateStance";
  constexpr const char* kLiftoff = "Liftoff";
  constexpr const char* kSwing = "Swing Landing";

  /* TA stretch reflexes [Geyer & Herr 2010] */
  b.length(kAll, "tib_ant", "tib_ant", 0.020, {1.1, -10, 10}, {0.71, 0.5, 2}, true);
  b.force(kAll, "tib_ant", "soleus", 0.020, {-0.3, -10, 10});
  /* GAS and SOL F+ reflexes */
  b.force(kStanceLo, "soleus", "soleus", 0.020, {1.2, -10, 10});
  b.force(kStanceLo, "gastroc", "gastroc", 0.020, {1.1, -10, 10});
  /* stance: VAS F+ with knee-hyperextension inhibition (ConditionalMuscleReflex on knee_angle) */
  {
    ReflexSpec& r = b.add(ReflexKind::kConditionalMuscle, kStance, "vasti", "vasti", 0.010);
    std::string p = Builder::prefix(r);
    r.has_F = true;
    r.KF = b.par(p + "KF", {1.15, -10, 10});
    r.C0 = b.par(p + "C0", {0.09, -1, 1});
    r.condition_dof = DofSource::kKneeAngle;
    r.pos_max = b.par(r.states.prefix() + ".vasti-knee_angle.pos_max", {-0.175, -1, 0});
  }
  /* stance: trunk PD on HAMS, GMAX, ILPSO; theta_ref P0 = -0.105 is fixed (C0 absorbs it) */
  struct Pd {
    const char* target;
    double kp, kv, c0;
  };
  for (const Pd& pd : {Pd{"hamstrings", 1.91, 0.25, 0.05}, Pd{"glut_max", 1.91, 0.25, -0.1},
                       Pd{"iliopsoas", -1.91, -0.55, 0.05}}) {
    ReflexSpec& r = b.add(ReflexKind::kDof, kStance, pd.target, "pelvis_tilt", 0.005);
    std::string p = Builder::prefix(r);
    r.P0 = Coef{-1, -0.105};
    r.KP = b.par(p + "KP", {pd.kp, -10, 10});
    r.KV = b.par(p + "KV", {pd.kv, -10, 10});
    r.C0 = b.par(p + "C0", {pd.c0, -1, 1});
  }
  /* double support (Liftoff): constant ILPSO and GMAX excitation */
  b.constant(kLiftoff, "iliopsoas", 0.005, {0.35, -1, 1});
  b.constant(kLiftoff, "glut_max", 0.005, {-0.5, -1, 1});
  /* swing: HFL L+, trunk lean (KV: v11 and v9 only, commented out in v12), HAM->HFL L-, HAM and GLU F+. The L
     reflexes keep negative length feedback out (allow_neg_L = 0) in v12 and v11; v9 leaves SCONE's default 1. The
     initial means are v12's (a variant's .par file gives the gains; v11's own initial KV is 0.1). */
  const bool neg_l = variant == Gh2010Variant::kV9;
  b.length(kSwing, "iliopsoas", "iliopsoas", 0.005, {0.5, -10, 10}, {0.4, 0, 2}, neg_l);
  {
    ReflexSpec& r = b.add(ReflexKind::kDof, kSwing, "iliopsoas", "pelvis_tilt", 0.005);
    std::string p = Builder::prefix(r);
    r.P0 = b.par(p + "P0", {-0.105, -1, 1});
    r.KP = b.par(p + "KP", {1.15, -10, 10});
    if (variant != Gh2010Variant::kV12) r.KV = b.par(p + "KV", {0.1, -10, 10});
  }
  b.length(kSwing, "iliopsoas", "hamstrings", 0.005, {-5, -10, 10}, {0.85, 0, 2}, neg_l);
  b.force(kSwing, "hamstrings", "hamstrings", 0.005, {0.35, -10, 10});
  b.force(kSwing, "glut_max", "glut_max", 0.005, {0.35, -10, 10});
}

double g(double x, bool allow_neg) { return (!allow_neg && x < 0.0) ? 0.0 : x; }

}  // namespace

int find_muscle(const ControllerSpec& spec, std::string_view name) {
  for (std::size_t i = 0; i < spec.muscles.size(); ++i) {
    if (spec.muscles[i] == name) return static_cast<int>(i);
  }
  return -1;
}

const char* to_string(Gh2010Variant v) {
  switch (v) {
    case Gh2010Variant::kV12: return "v12";
    case Gh2010Variant::kV11: return "v11";
    case Gh2010Variant::kV9: return "v9";
  }
  return "?";
}

std::string gh2010_variant_names() {
  std::string s;
  for (Gh2010Variant v : kAllGh2010Variants) s += (s.empty() ? "" : ", ") + std::string(to_string(v));
  return s;
}

Gh2010Variant parse_gh2010_variant(std::string_view name, std::string_view where) {
  for (Gh2010Variant v : kAllGh2010Variants)
    if (name == to_string(v)) return v;
  throw InputError(where, "unknown ControllerGH2010 variant \"" + std::string(name) + "\" (known: " +
                              gh2010_variant_names() + ")");
}

Gh2010Variant variant_of_names(const std::vector<std::string>& names, const std::string& file) {
  std::vector<std::string> muscles;
  for (const char* base : kBaseMuscles)
    for (const char* side : kSideSuffix) muscles.push_back(std::string(base) + side);
  const std::set<std::string> have(names.begin(), names.end());
  Gh2010Variant best = Gh2010Variant::kV12;
  std::size_t best_common = 0, best_size = 0;
  std::string unknown, missing;
  for (Gh2010Variant v : {Gh2010Variant::kV12, Gh2010Variant::kV11}) {
    const ControllerSpec spec = make_gh2010_spec(muscles, v);
    std::set<std::string> want;
    for (const ParamSpec& p : spec.layout.params) want.insert(p.name);
    if (want == have && names.size() == want.size()) return v;
    std::size_t common = 0;
    std::string u, m;
    for (const std::string& n : names) {
      if (want.count(n)) ++common;
      else if (u.empty()) u = n;
    }
    for (const ParamSpec& p : spec.layout.params)
      if (!have.count(p.name) && m.empty()) m = p.name;
    if (common > best_common) best = v, best_common = common, best_size = want.size(), unknown = u, missing = m;
  }
  throw InputError(file, (unknown.empty() ? "missing parameter \"" + missing + "\""
                                          : "unknown parameter \"" + unknown + "\"") +
                             ": the file matches no ControllerGH2010 variant (closest: " + to_string(best) + ", " +
                             std::to_string(best_common) + " of its " + std::to_string(best_size) + " names; " +
                             std::to_string(names.size()) + " in the file)");
}

ControllerSpec make_gh2010v12_spec(std::span<const std::string> muscle_names) {
  return make_gh2010_spec(muscle_names, Gh2010Variant::kV12);
}

ControllerSpec make_gh2010_spec(std::span<const std::string> muscle_names, Gh2010Variant variant) {
  ControllerSpec spec;
  spec.variant = variant;
  spec.muscles.assign(muscle_names.begin(), muscle_names.end());
  for (std::size_t i = 0; i < spec.muscles.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (spec.muscles[i] == spec.muscles[j]) {
        throw InputError("controller muscle list",
                         "muscle \"" + spec.muscles[i] + "\" listed twice");
      }
    }
  }
  for (const char* base : kBaseMuscles) {
    for (const char* side : kSideSuffix) {
      std::string name = std::string(base) + side;
      if (find_muscle(spec, name) < 0) {
        throw InputError("controller muscle list", "ControllerGH2010v12 needs muscle \"" + name +
                                                       "\", which the model does not have");
      }
    }
  }
  /* mirror pairs: "<base>_r" <-> "<base>_l" */
  spec.mirror.assign(spec.muscles.size(), -1);
  for (std::size_t i = 0; i < spec.muscles.size(); ++i) {
    const std::string& n = spec.muscles[i];
    if (n.size() < 2) continue;
    std::string tail = n.substr(n.size() - 2);
    std::string other;
    if (tail == "_r")
      other = n.substr(0, n.size() - 2) + "_l";
    else if (tail == "_l")
      other = n.substr(0, n.size() - 2) + "_r";
    else
      continue;
    spec.mirror[i] = find_muscle(spec, other);
  }

  build(spec, variant);

  spec.max_delay = 0.0;
  for (ReflexSpec& r : spec.reflexes) {
    spec.max_delay = std::max(spec.max_delay, r.delay);
    for (std::size_t leg = 0; leg < 2; ++leg) {
      r.target_muscle[leg] = find_muscle(spec, r.target + kSideSuffix[leg]);
      EXO_DEMAND(r.target_muscle[leg] >= 0, "unresolved reflex target " + r.target);
      if (r.kind != ReflexKind::kDof) {
        r.source_muscle[leg] = find_muscle(spec, r.source + kSideSuffix[leg]);
        EXO_DEMAND(r.source_muscle[leg] >= 0, "unresolved reflex source " + r.source);
      }
    }
  }
  return spec;
}

ReflexState make_reflex_state(const ControllerSpec& spec) {
  ReflexState s;
  std::size_t channels = kMuscleChannels * spec.muscles.size() + kDofChannels;
  s.history = SensorHistory(channels, spec.max_delay);
  s.frame.assign(channels, 0.0);
  s.inputs.assign(spec.muscles.size(), 0.0);
  return s;
}

namespace {
constexpr std::int64_t kReflexStateTag = 0x524653;  // "RFS"
constexpr int kReflexStateVersion = 1;
}  // namespace

void save_reflex_state(const ReflexState& state, StateWriter& out) {
  const std::size_t b = out.begin(kReflexStateTag, kReflexStateVersion);
  for (GaitState g : state.legs) out.put_int(static_cast<int>(g));
  state.history.save(out);
  out.end(b);
}

ReflexState restore_reflex_state(const ControllerSpec& spec, StateReader& in) {
  StateReader r = in.block(kReflexStateTag, kReflexStateVersion, "controller");
  ReflexState s = make_reflex_state(spec);
  for (GaitState& g : s.legs)
    g = static_cast<GaitState>(r.get_int("gait state", 0, static_cast<int>(GaitState::kUnknown)));
  s.history.restore(r);
  r.expect_end();
  return s;
}

void compute_excitations(const ControllerSpec& spec, const ReflexGains& gains,
                         const ControllerInput& input, ReflexState& state,
                         std::span<double> excitations) {
  const std::size_t n = spec.muscles.size();
  EXO_DEMAND(input.muscles.size() == n, "controller input has the wrong number of muscles");
  EXO_DEMAND(excitations.size() == n, "excitation output has the wrong size");
  EXO_DEMAND(gains.values.size() == spec.layout.size(),
             "gains do not match the controller's parameter layout");
  EXO_DEMAND(state.frame.size() == kMuscleChannels * n + kDofChannels,
             "reflex state not made for this spec");

  /* 1. sample the sensors (SCONE stores every delayed sensor each step, then reads t − delay) */
  for (std::size_t m = 0; m < n; ++m) {
    state.frame[kMuscleChannels * m + 0] = input.muscles[m].F;
    state.frame[kMuscleChannels * m + 1] = input.muscles[m].L;
    state.frame[kMuscleChannels * m + 2] = input.muscles[m].V;
  }
  state.frame[dof_channel(n, DofSource::kPelvisTilt, 0, false)] = input.pelvis_tilt.value;
  state.frame[dof_channel(n, DofSource::kPelvisTilt, 0, true)] = input.pelvis_tilt.speed;
  for (std::size_t leg = 0; leg < 2; ++leg) {
    state.frame[dof_channel(n, DofSource::kKneeAngle, leg, false)] = input.knee_angle[leg].value;
    state.frame[dof_channel(n, DofSource::kKneeAngle, leg, true)] = input.knee_angle[leg].speed;
  }
  bool new_step = state.history.empty() || input.time > state.history.newest_time();
  state.history.record(input.time, state.frame);

  /* 2. gait states: once per step (and at the first call, from Unknown) */
  bool unknown = state.legs[0] == GaitState::kUnknown || state.legs[1] == GaitState::kUnknown;
  if (new_step || unknown) {
    update_gait_states(spec.gait, gains.values[spec.stance_load_threshold], input.legs, state.legs);
  }

  /* 3. every active reflex adds its output to its target's input */
  std::fill(state.inputs.begin(), state.inputs.end(), 0.0);
  const SensorHistory& h = state.history;
  for (const ReflexSpec& r : spec.reflexes) {
    for (std::size_t leg = 0; leg < 2; ++leg) {
      if (!r.states.contains(state.legs[leg])) continue;
      double t = input.time - r.delay;
      double c0 = r.C0.value(gains);
      double u = 0.0;
      bool suppressed = false;
      if (r.kind == ReflexKind::kConditionalMuscle) {
        double pos = h.value_at(dof_channel(n, r.condition_dof, leg, false), t);
        double lo = r.pos_min.value(gains);
        double hi = r.pos_max.value(gains);
        if (pos < lo || pos > hi) {
          double violation = pos < lo ? pos - lo : pos - hi;
          double vel = h.value_at(dof_channel(n, r.condition_dof, leg, true), t);
          suppressed = std::signbit(violation) == std::signbit(vel);
        }
      }
      if (r.kind == ReflexKind::kDof) {
        double pos = h.value_at(dof_channel(n, r.dof, leg, false), t);
        double vel = h.value_at(dof_channel(n, r.dof, leg, true), t);
        double u_p = g(r.KP.value(gains) * (r.P0.value(gains) - pos), r.allow_neg_P);
        double u_v = g(r.KV.value(gains) * (r.V0.value(gains) - vel), r.allow_neg_V);
        u = c0 + u_p + u_v;
      } else if (suppressed) {
        u = c0;
      } else {
        auto src = static_cast<std::size_t>(r.source_muscle[leg]);
        double u_l = 0.0, u_v = 0.0, u_f = 0.0;
        if (r.has_L)
          u_l = r.KL.value(gains) *
                g(h.value_at(kMuscleChannels * src + 1, t) - r.L0.value(gains), r.allow_neg_L);
        if (r.has_V)
          u_v = r.KV.value(gains) *
                g(h.value_at(kMuscleChannels * src + 2, t) - r.V0.value(gains), r.allow_neg_V);
        if (r.has_F)
          u_f = r.KF.value(gains) *
                g(h.value_at(kMuscleChannels * src + 0, t) - r.F0.value(gains), r.allow_neg_F);
        u = u_l + u_v + u_f + c0;
      }
      state.inputs[static_cast<std::size_t>(r.target_muscle[leg])] += u;
    }
  }

  /* 4. excitation = clamp(Σ inputs) */
  for (std::size_t m = 0; m < n; ++m) {
    excitations[m] = std::clamp(state.inputs[m], spec.min_excitation, spec.max_excitation);
  }
}

std::vector<double> compute_excitations(const ControllerSpec& spec, const ReflexGains& gains,
                                        const ControllerInput& input, ReflexState& state) {
  std::vector<double> u(spec.muscles.size(), 0.0);
  compute_excitations(spec, gains, input, state, u);
  return u;
}

}  // namespace exo::control
