// Housekeeping of map files beside MapStore::save, which writes <target>.tmp.<pid>.<n> and
// renames it over the target; a symbolic link at the path stays a link (its target is
// replaced) and an existing file's permission bits are kept.
#pragma once

#include <string>
#include <vector>

namespace signature_slam {

/// Removes the temporary files that a save to `path` interrupted by a killed process left
/// beside its target (those of running processes stay); returns the removed files.
std::vector<std::string> remove_stale_map_temporaries(const std::string& path);

}  // namespace signature_slam
