// What the files of the trial row (trial_row.hpp) share; not installed, not an API.
//
//   trial_row.cpp       a row's JSON line (toJsonLine), its checksum, its configuration
//   trial_row_read.cpp  reading a row back (parseRow) and a file of rows (readTrials)
#pragma once

namespace walker::verify::detail {

/// The last key of a row's line, before its 16 hex digits (trial_row.hpp, "checksum").
inline constexpr const char* kChecksumKey = ",\"checksum\":\"";

}  // namespace walker::verify::detail
