#pragma once
// `wedgeshift keys FORMAT` prints the key reference of a file format as Markdown (every key
// with its unit suffix, type, range, default, whether required, and its doc string),
// generated from the format's Serialize() descriptions by io/key_reference.h; `wedgeshift
// keys --list` names the formats. docs/keys/<format>.md is this output
// (docs/scripts/gen_keys.sh), and .ci/docs checks that it is up to date.
#include <functional>

#include <CLI/CLI.hpp>

namespace wedgeshift {

// Adds the subcommand; the returned function runs it when it was selected and returns the exit
// code, or -1 when the subcommand was not on the command line.
std::function<int()> AddKeysCommand(CLI::App& app);

}  // namespace wedgeshift
