#pragma once
// Loading plug-ins of controllers and plant effects (see hydroarc/controllers/plugin.hpp for
// writing one).

#include <string>
#include <vector>

namespace hydroarc {

/// Checks that `path` is a regular, readable file holding a whole shared object of this build's
/// ELF class and machine (every segment inside the file: dlopen of a truncated one dies of
/// SIGBUS), dlopens it, checks that it was built against this hydroarc's headers (its info
/// non-null and equal to ours), and registers its controllers and plant effects: all of them
/// or, if any is refused, none. Returns the controllers' names, then "plant.KEY" for each
/// effect. Throws std::runtime_error naming the path and the reason
/// (cannot be loaded and why, not a hydroarc plug-in, a null info, built against another
/// version, a name or key already taken, an invalid entry, nothing registered). The library stays
/// loaded for the life of the process (its code is its controllers' and effects'). Loading the same file
/// again returns the names of its first load and registers nothing.
std::vector<std::string> LoadPlugin(const std::string& path);

/// The paths of the plug-ins loaded so far, in order (a replay command must name them too).
std::vector<std::string> LoadedPlugins();

/// The FNV-1a (16 hex digits) of each loaded plug-in's bytes, read when it was loaded, in the
/// order of LoadedPlugins(): what a sweep records and a replay compares.
std::vector<std::string> LoadedPluginDigests();

}  // namespace hydroarc
