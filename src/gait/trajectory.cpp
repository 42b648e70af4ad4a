#include "gait/trajectory.h"

#include "core/error.h"
#include "sim/sim.h"

namespace exo::gait {

double Series::at(std::size_t row, std::size_t col) const {
  EXO_DEMAND(col < cols() && row < rows(), "series index out of range: " + name);
  return values[row * cols() + col];
}

int Series::find_column(const std::string& column) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == column) return static_cast<int>(i);
  return -1;
}

void Series::append(std::span<const double> row) {
  EXO_DEMAND(row.size() == cols(), "row size of series " + name);
  values.insert(values.end(), row.begin(), row.end());
}

std::vector<double> Series::column(std::size_t col) const {
  EXO_DEMAND(col < cols(), "column index of series " + name);
  std::vector<double> c(rows());
  for (std::size_t r = 0; r < c.size(); ++r) c[r] = values[r * cols() + col];
  return c;
}

std::vector<const Series*> Trajectory::all() const {
  return {&time,          &q,
          &qdot,          &grf_r,
          &grf_l,         &trunk_velocity,
          &com_position,  &com_velocity,
          &foot_position, &metabolic_power,
          &excitation,    &activation,
          &force,         &norm_length,
          &norm_velocity, &limit_torque,
          &exo_torque,    &gait_state};
}

Trajectory make_trajectory(const std::vector<std::string>& muscles) {
  const std::vector<std::string> xyz = {"x", "y", "z"};
  const std::vector<std::string> coords(sim::kCoordinateNames.begin(), sim::kCoordinateNames.end());
  const std::vector<std::string> limits(sim::kLimitCoordinateNames.begin(),
                                        sim::kLimitCoordinateNames.end());
  const std::vector<std::string> exo(sim::kExoCoordinateNames.begin(),
                                     sim::kExoCoordinateNames.end());
  Trajectory t;
  t.time = {"time", "s", {"time"}, {}};
  t.q = {"q", "rad|m", coords, {}};
  t.qdot = {"qdot", "rad/s|m/s", coords, {}};
  t.grf_r = {"grf_r", "N", xyz, {}};
  t.grf_l = {"grf_l", "N", xyz, {}};
  t.trunk_velocity = {"trunk_velocity", "m/s", xyz, {}};
  t.com_position = {"com_position", "m", xyz, {}};
  t.com_velocity = {"com_velocity", "m/s", xyz, {}};
  t.foot_position = {"foot_position", "m", {"calcn_r_x", "calcn_l_x"}, {}};
  t.metabolic_power = {"metabolic_power", "W", {"total"}, {}};
  t.excitation = {"excitation", "1", muscles, {}};
  t.activation = {"activation", "1", muscles, {}};
  t.force = {"force", "1", muscles, {}};
  t.norm_length = {"norm_length", "1", muscles, {}};
  t.norm_velocity = {"norm_velocity", "1/s", muscles, {}};
  t.limit_torque = {"limit_torque", "N*m", limits, {}};
  t.exo_torque = {"exo_torque", "N*m", exo, {}};
  t.gait_state = {"gait_state", "1", {"r", "l"}, {}};
  return t;
}

exo::Trajectory to_episode(const Trajectory& t, std::uint64_t seed, bool fell, double duration) {
  exo::Trajectory e;
  const auto n = static_cast<Eigen::Index>(t.rows());
  e.time = Eigen::Map<const Eigen::VectorXd>(t.time.values.data(), n);
  for (const Series* s : t.all()) {
    if (s == &t.time) continue;
    Block b;
    b.units = s->unit;
    b.columns = s->columns;
    b.values = Eigen::Map<const RowMatrix>(s->values.data(), static_cast<Eigen::Index>(s->rows()),
                                           static_cast<Eigen::Index>(s->cols()));
    Block* named = nullptr;
    for (const auto& [name, member] : kTrajectoryBlocks)
      if (s->name == name) named = &(e.*member);
    if (named)
      *named = std::move(b);
    else
      e.extra.emplace_back(s->name, std::move(b));
  }
  e.seed = static_cast<std::int64_t>(seed);
  e.fell = fell;
  e.duration = duration;
  return e;
}

}  // namespace exo::gait
