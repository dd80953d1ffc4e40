#pragma once
// Where hilsim finds the data it ships (vehicle presets, autopilot
// airframes, scenarios, worlds, web assets, report scripts), so that a build
// tree and an installed prefix behave alike and no source path is compiled
// into a program.
//
// Roots, in order:
//   1. each directory of $HILSIM_DATA_DIR (colon-separated), a share/hilsim root
//   2. <prefix>/share/hilsim, where <prefix> is the parent of the directory the
//      running program lives in (bin/ when installed; the build tree mirrors
//      the layout: build/apps/hilsim finds build/share/hilsim, whose entries
//      link to the source tree)
// A kind is a subdirectory of a root: "presets", "airframes", "scenarios",
// "worlds", "tools", "web".
//
// Thread safety: reads the environment and /proc/self/exe; call from any thread.

#include <string>
#include <string_view>
#include <vector>

namespace hilsim {

std::vector<std::string> data_roots();
// the non-empty entries of a colon-separated directory list in an
// environment variable (none when it is unset)
std::vector<std::string> env_path_list(const char* variable);
// the user's directories from `variable`, then the shipped data_dirs(kind)
std::vector<std::string> search_path(const char* variable, std::string_view kind);
// root + "/" + kind for every root where that directory exists
std::vector<std::string> data_dirs(std::string_view kind);
// the first root/kind/relative_path that is a regular file; empty when none
std::string find_data_file(std::string_view kind, std::string_view relative_path);
// "a, b, c" of data_dirs(kind) or of the roots, for error messages
std::string describe_data_dirs(std::string_view kind);
// Where a scenario's C model plug-ins may come from (a plug-in is code run
// inside hilsim): each directory of $HILSIM_PLUGIN_PATH, then
// <prefix>/lib/hilsim (the example plug-in's place, installed and in the
// build tree). Existing directories only, canonical.
std::vector<std::string> plugin_dirs();

}  // namespace hilsim
