// The Robustness section of the run report: metrics.json's `robustness` (the robustness stage's robustness.json,
// study/robustness.h), as three tables (the long walk per block, the larger start offsets, the pushes).
#include <optional>

#include "report/text.h"

namespace exo::report {

namespace {

constexpr const char* kTitle = "Robustness: walks the policy never trained on";

std::string count_cell(const Node* n, const char* key, double total) {
  return fmt(number_at(n, key), "%g") + "/" + fmt(total, "%g");
}

std::string stat_cell(const Node* group, const std::string& metric) { return format_summary(summary_at(group, metric)); }

struct Parts {
  std::string notes;
  Table long_walk, offsets, push;
};

std::optional<Parts> parts_of(const Node& metrics) {
  const Node* r = metrics.find("robustness");
  if (r == nullptr || !r->is_map()) return std::nullopt;
  Parts p;
  const double episodes = number_at(r, "episodes");
  const double long_duration = number_at(r, "long_walk.duration"), block = number_at(r, "long_walk.block");
  p.notes = "Every condition, " + fmt(number_at(r, "episodes"), "%g") +
            " rollouts per test on seeds of the robustness stage's own, falls counted and never dropped (a fall is "
            "held to the window, as in Table 1). Long walk: " + fmt(long_duration, "%g") +
            " s, Table 1's time-aligned MSE [rad²] per " + fmt(block, "%g") +
            " s block beside the gait-cycle MSE; their difference is the part of the time-aligned error that comes "
            "from phase, so a difference growing block by block is a gait drifting out of step with the healthy "
            "one. Offsets: start offsets of SD " + fmt(number_at(r, "offsets.offset_std"), "%g") +
            " rad. Pushes: " + fmt(number_at(r, "push.force"), "%.4g") + " N (" +
            fmt(100 * number_at(r, "push.fraction"), "%g") + " % body weight) on the torso for " +
            fmt(number_at(r, "push.duration"), "%g") +
            " s at a seeded time, forward and backward; recovery: the time after the push until the speed, averaged "
            "over a stride, is back within " +
            fmt(100 * number_at(r, "push.tolerance"), "%g") + " % of the pre-push speed (a rollout that falls has not recovered).";
  const Node* lw = r->find_path("long_walk.conditions");
  p.long_walk.header = {"condition", "falls"};
  bool header_done = false;
  if (lw && lw->is_map())
    for (const Node::Entry& c : lw->entries()) {
      std::vector<std::string> row = {c.key, count_cell(&c.value, "falls", episodes)};
      const Node* blocks = c.value.find("blocks");
      if (blocks && blocks->is_sequence())
        for (const Node& b : blocks->items()) {
          if (!header_done) {
            const std::string span = fmt(number_at(&b, "from"), "%g") + "–" + fmt(number_at(&b, "to"), "%g") + " s";
            p.long_walk.header.push_back("MSE " + span);
            p.long_walk.header.push_back("gait-cycle MSE " + span);
          }
          row.push_back(stat_cell(&b, "mse"));
          row.push_back(stat_cell(&b, "gait_cycle_mse"));
        }
      if (!header_done) p.long_walk.header.push_back("dissimilarity (whole walk)");
      header_done = true;
      row.push_back(stat_cell(c.value.find("whole"), "dissimilarity"));
      p.long_walk.rows.push_back(row);
    }
  const Node* of = r->find_path("offsets.conditions");
  p.offsets.header = {"condition", "falls", "MSE [rad²]", "gait-cycle MSE [rad²]", "dissimilarity"};
  if (of && of->is_map())
    for (const Node::Entry& c : of->entries())
      p.offsets.rows.push_back({c.key, count_cell(&c.value, "falls", episodes), stat_cell(&c.value, "mse"),
                                stat_cell(&c.value, "gait_cycle_mse"), stat_cell(&c.value, "dissimilarity")});
  const Node* pu = r->find_path("push.conditions");
  p.push.header = {"condition", "forward: falls", "recovered", "recovery time [s]", "backward: falls", "recovered",
                   "recovery time [s]"};
  if (pu && pu->is_map())
    for (const Node::Entry& c : pu->entries()) {
      std::vector<std::string> row = {c.key};
      for (const char* d : {"forward", "backward"}) {
        const Node* g = c.value.find(d);
        row.push_back(count_cell(g, "falls", episodes));
        row.push_back(count_cell(g, "recovered", episodes));
        row.push_back(stat_cell(g, "recovery_time"));
      }
      p.push.rows.push_back(row);
    }
  return p;
}

}  // namespace

std::string robustness_html(const Node& metrics) {
  const std::optional<Parts> p = parts_of(metrics);
  if (!p) return "";
  return std::string("<h2>") + kTitle + "</h2>\n<p>" + html_escape(p->notes) + "</p>\n<h3>Long walk</h3>\n" +
         html_table(p->long_walk) + "<h3>Larger start offsets</h3>\n" + html_table(p->offsets) +
         "<h3>Pushes</h3>\n" + html_table(p->push);
}

std::string robustness_markdown(const Node& metrics) {
  const std::optional<Parts> p = parts_of(metrics);
  if (!p) return "";
  return std::string("\n## ") + kTitle + "\n\n" + markdown_escape(p->notes) + "\n\n### Long walk\n\n" +
         md_table(p->long_walk) + "\n### Larger start offsets\n\n" + md_table(p->offsets) + "\n### Pushes\n\n" +
         md_table(p->push);
}

}  // namespace exo::report
