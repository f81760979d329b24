#pragma once
// Where think2sing finds the data it ships (the default model, the ICT head): a folder named by an
// environment variable, then <binary>/../share/think2sing/<installed> (an install), then the
// source tree's <source> folder (a build tree). The first folder holding the file wins.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace t2s {

// The folders searched, in order (the environment's only when it is set and not empty).
std::vector<std::filesystem::path> data_search_path(const char* env, const std::string& installed,
                                                    const std::string& source);

// The first `name` in those folders, if any.
std::optional<std::filesystem::path> find_data_file(const char* env, const std::string& installed,
                                                    const std::string& source, const std::string& name);

}  // namespace t2s
