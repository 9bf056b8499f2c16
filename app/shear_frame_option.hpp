#pragma once
// The --shear-frame option of `analyze` and `calibrate`: which eps_dot_s marks the flow-solid
// interface (analysis/flow_depth.hpp).
#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "analysis/flow_depth.hpp"

namespace grainbridge::cli {

inline CLI::Option* add_shear_frame_option(CLI::App* sub, analysis::ShearFrame& frame) {
  using analysis::ShearFrame;
  const std::map<std::string, ShearFrame> names{{"invariant", ShearFrame::invariant},
                                                {"lab", ShearFrame::lab}};
  return sub
      ->add_option(
          "--shear-frame", frame,
          "eps_dot_s of the interface: invariant (largest in-plane shear strain rate, gamma_dot/2) or lab "
          "(the paper's 1/2 (dvx/dy + dvy/dx) in the drum axes)")
      ->transform(CLI::CheckedTransformer(names))
      ->default_str(analysis::shear_frame_name(frame));
}

}  // namespace grainbridge::cli
