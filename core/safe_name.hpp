// Safe names: the names read from files or given by users (laws, plugins, bodies, joints,
// feet, suites, families, experiments) become CSV column names, file names and plot labels;
// a safe name needs no quoting in any of them.  One rule, here.
#pragma once

#include <string>

namespace walker {

/// Whether `name` is a safe name: 1 to 64 characters from A-Z a-z 0-9 _ . - starting
/// with a letter or a digit.
bool isSafeName(const std::string& name);
/// What isSafeName asks for, for messages.
inline constexpr const char* kSafeNameRule =
    "1 to 64 characters from A-Z a-z 0-9 _ . - starting with a letter or a digit";

}  // namespace walker
