#pragma once
// Free space where a path will be written (its nearest existing ancestor), for refusing a job
// that clearly cannot fit before anything is written.
#include <cstdint>
#include <filesystem>
#include <optional>

namespace binsynth {

// Bytes available to this user on the filesystem that holds `path`; nullopt when unknown.
std::optional<uint64_t> freeBytesFor(const std::filesystem::path& path);

}  // namespace binsynth
