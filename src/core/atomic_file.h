#pragma once
// Writes that are either complete or absent: data goes to a hidden temporary name in the same
// folder and is renamed over the final name only once fully written and flushed. The temporary
// name is unique to the process and the write, so that writers running at the same time (two
// shards writing the same dataset-root file) never share one: the last rename wins, with a
// complete file either way.
#include <filesystem>
#include <functional>
#include <string>

namespace binsynth {

// Hidden sibling used while `finalPath` is being written: ".name.PID-N.partial", N counting
// this process's writes.
std::filesystem::path partialPathFor(const std::filesystem::path& finalPath);

// Calls write(tmpPath); on success renames tmpPath to finalPath, on any exception removes it.
void writeAtomically(const std::filesystem::path& finalPath,
                     const std::function<void(const std::filesystem::path& tmpPath)>& write);

void writeTextFileAtomically(const std::filesystem::path& finalPath, const std::string& text);

// Creates the folder (and parents) or throws an error naming it.
void ensureDirectory(const std::filesystem::path& dir);

}  // namespace binsynth
