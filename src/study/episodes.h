// Episode files of the study beside io::write_trajectory (the one episode writer): an episode as an OpenSim .sto
// table, and the GAIL expert data made from recorded episodes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/trajectory.h"
#include "io/sto.h"
#include "model/model_spec.h"
#include "rl/discriminator.h"

namespace exo::study {

/// An OpenSim .sto table of one episode: every coordinate's value and speed (radians,
/// `/jointset/<joint>/<coord>/value|speed`) and every muscle's activation (`/forceset/<muscle>/activation`), so
/// it opens in OpenSim or SCONE Studio.
io::StoTable make_sto(const model::ModelSpec& spec, const Trajectory& t, const std::string& name);

/// GAIL expert data from recorded episodes (DESIGN.md layout, q and qdot): observation rows as the env makes them
/// (pelvis_tx zeroed) and, for D(s, s′), the next row of the same episode. The recording interval must be the
/// policy period (`file` names the source in messages).
rl::ExpertData make_expert_data(const std::vector<Trajectory>& episodes, double policy_period,
                                const std::string& file);

}  // namespace exo::study
