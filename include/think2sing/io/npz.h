#pragma once
// NumPy .npz archives: a zip of NAME.npy members, as np.savez / np.savez_compressed write.
#include <filesystem>
#include <map>
#include <string>

#include "think2sing/io/npy.h"

namespace t2s {

// Reads every array of an .npz file. Keys are member names without ".npy".
// Throws InputError naming the file for corrupt archives, UserError for bad arrays.
std::map<std::string, NpyArray> read_npz(const std::filesystem::path& path);

// Writes arrays atomically, members in key order, stored (np.savez) or deflated (np.savez_compressed).
void write_npz(const std::filesystem::path& path, const std::map<std::string, NpyArray>& arrays, bool compress = false);

}  // namespace t2s
