// A numeric table with named columns (a training log, say): plain data shared by io (which reads and writes it as
// CSV) and render (which plots it), so neither module's API exposes the other's types.
#pragma once

#include <string>
#include <vector>

namespace exo {

/// Rows of numbers under named columns (every row has columns.size() entries; NaN where a value is missing).
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

}  // namespace exo
