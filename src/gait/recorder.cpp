#include "gait/recorder.h"

#include <algorithm>

#include "core/error.h"

namespace exo::gait {

namespace {

std::vector<std::string> names(std::span<const char* const> c) { return {c.begin(), c.end()}; }

void put(Block& b, Eigen::Index row, std::span<const double> v) {
  EXO_DEMAND(static_cast<Eigen::Index>(v.size()) == b.values.cols(), "row size of a recorded block");
  for (std::size_t c = 0; c < v.size(); ++c) b.values(row, static_cast<Eigen::Index>(c)) = v[c];
}

}  // namespace

Recorder::Recorder(const std::vector<std::string>& muscles, bool details) : details_(details) {
  const std::vector<std::string> xyz = {"x", "y", "z"};
  const std::vector<std::string> coords = names(sim::kCoordinateNames);
  t_.q = make_block("rad|m", coords, 0);
  t_.qdot = make_block("rad/s|m/s", coords, 0);
  t_.grf_r = make_block("N", xyz, 0);
  t_.grf_l = make_block("N", xyz, 0);
  t_.trunk_velocity = make_block("m/s", xyz, 0);
  t_.metabolic_power = make_block("W", {"total"}, 0);
  t_.excitation = make_block("1", muscles, 0);
  t_.activation = make_block("1", muscles, 0);
  t_.exo_torque = make_block("N*m", names(sim::kExoCoordinateNames), 0);
  t_.limit_torque = make_block("N*m", names(sim::kLimitCoordinateNames), 0);
  t_.com_position = make_block("m", xyz, 0);
  t_.com_velocity = make_block("m/s", xyz, 0);
  t_.foot_position = make_block("m", {"calcn_r_x", "calcn_l_x"}, 0);
  t_.force = make_block("1", muscles, 0);
  t_.norm_length = make_block("1", muscles, 0);
  t_.norm_velocity = make_block("1/s", muscles, 0);
  t_.gait_state = make_block("1", {"r", "l"}, 0);
  if (details_) {
    t_.extra.emplace_back("cop_r", make_block("m", xyz, 0));
    t_.extra.emplace_back("cop_l", make_block("m", xyz, 0));
    t_.extra.emplace_back("fiber_length", make_block("m", muscles, 0));
    t_.extra.emplace_back("muscle_metabolic_power", make_block("W", muscles, 0));
  }
}

void Recorder::grow() {
  capacity_ = std::max<Eigen::Index>(64, 2 * capacity_);
  t_.time.conservativeResize(capacity_);
  for (const auto& [name, member] : kTrajectoryBlocks) {
    Block& b = t_.*member;
    if (!b.columns.empty()) b.values.conservativeResize(capacity_, b.values.cols());
  }
  for (auto& [name, b] : t_.extra) b.values.conservativeResize(capacity_, b.values.cols());
}

void Recorder::append(const sim::StepOutputs& o, const std::array<double, 2>& foot_x,
                      std::span<const double> excitation, const control::ReflexState* reflex) {
  EXO_DEMAND(n_ == 0 || reflex_ == (reflex != nullptr), "gait states recorded for some rows only");
  reflex_ = reflex != nullptr;
  if (n_ == capacity_) grow();
  const Eigen::Index r = n_++;
  t_.time[r] = o.time;
  put(t_.q, r, std::span<const double>(o.observation.data(), sim::kNumCoords));
  put(t_.qdot, r, std::span<const double>(o.observation.data() + sim::kNumCoords, sim::kNumCoords));
  put(t_.grf_r, r, o.grf_r);
  put(t_.grf_l, r, o.grf_l);
  put(t_.trunk_velocity, r, o.trunk_velocity);
  put(t_.com_position, r, o.com_position);
  put(t_.com_velocity, r, o.com_velocity);
  put(t_.foot_position, r, foot_x);
  put(t_.metabolic_power, r, std::span<const double>(&o.metabolic_total, 1));
  put(t_.excitation, r, excitation);
  put(t_.activation, r, o.activation);
  put(t_.force, r, o.force);
  put(t_.norm_length, r, o.norm_length);
  put(t_.norm_velocity, r, o.norm_velocity);
  put(t_.limit_torque, r, o.limit_torque);
  put(t_.exo_torque, r, o.exo_torque);
  if (reflex) {
    const std::array<double, 2> gs = {static_cast<double>(reflex->legs[0]), static_cast<double>(reflex->legs[1])};
    put(t_.gait_state, r, gs);
  }
  if (details_) {
    put(t_.extra[0].second, r, o.cop_r);
    put(t_.extra[1].second, r, o.cop_l);
    put(t_.extra[2].second, r, o.fiber_length);
    put(t_.extra[3].second, r, o.metabolic_power);
  }
}

Trajectory Recorder::trajectory(std::uint64_t seed, bool fell, double duration) const {
  Trajectory t;
  t.time = t_.time.head(n_);
  for (const auto& [name, member] : kTrajectoryBlocks) {
    const Block& b = t_.*member;
    if (b.columns.empty() || (member == &Trajectory::gait_state && !reflex_)) continue;
    Block& out = t.*member;
    out.units = b.units;
    out.columns = b.columns;
    out.values = b.values.topRows(n_);
  }
  for (const auto& [name, b] : t_.extra) t.extra.emplace_back(name, Block{b.units, b.columns, b.values.topRows(n_)});
  t.seed = static_cast<std::int64_t>(seed);
  t.fell = fell;
  t.duration = duration;
  return t;
}

}  // namespace exo::gait
