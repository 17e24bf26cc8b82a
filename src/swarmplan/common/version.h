// The commit this binary was built from, recorded in every result file.
#pragma once

namespace swarmplan {

/// Short git commit of the build ("-dirty" when tracked files had local changes; "unknown"
/// outside a git checkout). Regenerated at every build, not only at configure time.
const char* gitCommit();

}  // namespace swarmplan
