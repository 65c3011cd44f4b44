// The app's amber status for results out of the ordinary (core Warning, docs/quality.md):
// a label that lists a frame's warnings on an amber background and hides when there are
// none. The heights panel and the objects panel show their frame's warnings in one.
#pragma once

#include <vector>

#include <QLabel>
#include <QString>

#include "core/io/report.h"

namespace fslab::ui {

// The amber background and dark text of a warning.
inline const char* kWarningStyle = "background: #ffbf00; color: #202020; padding: 2px 4px;";

// "⚠ low_match: 0/812 samples matched ..." one line per warning; empty for none.
QString warningsText(const std::vector<Warning>& warnings);

// Sets the label to the warnings (amber, shown) or hides it (none).
void showWarnings(QLabel* label, const std::vector<Warning>& warnings);

}  // namespace fslab::ui
