#pragma once
// The synthetic session the seed corpora are made from (fuzz_seeds), shared with the fuzzers
// that must know its camera.

#include "client/bundle/synthetic_bundle.h"

namespace exomap::fuzz {

// Three keyframes of 32 x 24 pixels: small seeds, every part of a bundle present.
inline client::SyntheticSessionOptions SeedSessionOptions() {
  client::SyntheticSessionOptions options;
  options.keyframes = 3;
  options.width = 32;
  options.height = 24;
  options.seed = 7;
  return options;
}

}  // namespace exomap::fuzz
