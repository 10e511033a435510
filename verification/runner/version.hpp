// The build's version, as the report and the plan record it: `git describe --always --dirty
// --tags` of the source tree at configure time ("unknown" outside git).  Defined in a file
// the build generates (verification/CMakeLists.txt), so that a new commit recompiles that
// file alone.
#pragma once

namespace walker::verify {

const char* buildVersion();

}  // namespace walker::verify
