#pragma once

// reference/paper_results.yaml (embedded at build time) read into
// hri::PublishedResults. Numbers keep their printed precision.

#include <yaml-cpp/yaml.h>

#include "mjls/hri/published.h"

namespace mjls::io {

/// Throws std::invalid_argument naming the key.
hri::PublishedResults ParsePaperResults(const YAML::Node& root);
/// The embedded file, parsed once.
const hri::PublishedResults& PaperResults();

}  // namespace mjls::io
