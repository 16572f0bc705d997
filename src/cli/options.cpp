// Option parsing shared by several subcommands.
#include <stdexcept>

#include "cli/commands.h"
#include "core/error.h"

namespace binsynth {

void parseShard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used = 0;
    index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("index");
    count = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("count");
  } catch (const std::exception&) {
    throw InputError("--shard '" + text + "': expected i/N, e.g. 0/4");
  }
  if (count < 1 || index < 0 || index >= count) throw InputError("--shard " + text + ": the index must be in [0, N)");
}

}  // namespace binsynth
