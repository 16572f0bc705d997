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

// Hidden sibling used while `finalPath` is being written: ".name.HOST.PID-N.partial", N counting
// this process's writes (HOST and PID tell whose it is when a killed writer leaves it behind).
std::filesystem::path partialPathFor(const std::filesystem::path& finalPath);

// Removes the temporary files in `dir` that a dead writer left: every one when `all` (the caller
// holds a lock that no other live writer into `dir` can hold), else only those of this host whose
// process is gone. Returns how many were removed.
int removeStalePartials(const std::filesystem::path& dir, bool all);

// Calls write(tmpPath); on success renames tmpPath to finalPath, on any exception removes it.
void writeAtomically(const std::filesystem::path& finalPath,
                     const std::function<void(const std::filesystem::path& tmpPath)>& write);

void writeTextFileAtomically(const std::filesystem::path& finalPath, const std::string& text);

// A file that several processes may write with the same content (a dataset's camera.json,
// models/): the first complete write wins, atomically (the temporary file is hard-linked to the
// final name, which fails when it exists); the others compare. Throws InputError naming the file
// when it already holds other bytes (another job's output). Returns true when this call wrote it.
bool writeFileOnce(const std::filesystem::path& finalPath, const std::string& bytes);
// The check alone: true when `finalPath` is absent or holds exactly `bytes`.
bool fileAbsentOrHolds(const std::filesystem::path& finalPath, const std::string& bytes);

// A whole file's bytes; InputError naming the file when it cannot be read.
std::string readFileBytes(const std::filesystem::path& file);

// Creates the folder (and parents) or throws an error naming it.
void ensureDirectory(const std::filesystem::path& dir);

}  // namespace binsynth
