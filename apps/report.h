#pragma once

// The number formatting and study tables of mjls::report (mjls/report/report.h), under the
// names the commands use.

#include "mjls/report/report.h"

namespace mjls::apps {

using report::DescribeVerdict;
using report::DescribeVerdictCounts;
using report::Format;
using report::FormatRadius;
using report::GainsJson;
using report::InteractionCsv;
using report::Percent;
using report::RadiusHistogramCsv;
using report::RadiusText;
using report::SquareScaleNote;
using report::StudyGridCsv;
using report::StudyJson;
using report::VerdictCountsJson;
using report::VerdictJson;
using report::kMeanSquareRule;
using report::kPerModeRule;

}  // namespace mjls::apps
