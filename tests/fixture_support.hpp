// Reading the reference fixtures in tests/fixtures (made by tools/fixtures/*.py with scipy).
#pragma once

#include <string>
#include <toml++/toml.h>

#include "ncsmac/core/linalg.hpp"

namespace ncsmac::testing {

inline std::string fixture_path(const std::string& relative) {
  return std::string(NCSMAC_FIXTURE_DIR) + "/" + relative;
}

// A matrix stored as an array of rows.
inline Matrix fixture_matrix(const toml::node_view<const toml::node>& node) {
  const toml::array& rows = *node.as_array();
  const auto cols = rows.get(0)->as_array()->size();
  Matrix m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const toml::array& row = *rows.get(r)->as_array();
    for (std::size_t c = 0; c < cols; ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row.get(c)->value<double>().value();
    }
  }
  return m;
}

// Max-entry relative difference ‖a − b‖_max / max(1, ‖b‖_max).
inline double relative_difference(const Matrix& a, const Matrix& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

}  // namespace ncsmac::testing
