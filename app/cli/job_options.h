#pragma once
// The flags every job command (design, fit, optimise, study) spells the same way, defined
// once: the input file as a required positional argument that must exist, --out, and
// --jobs (threads, 1 … 1024).
#include <string>

#include <CLI/CLI.hpp>

namespace wedgeshift {

// NAME (e.g. "PROBLEM", "STUDY"): the job's input file; --out: its output folder.
inline void AddInputAndOut(CLI::App* sub, const char* name, std::string* input,
                           const std::string& input_doc, std::string* out_dir,
                           const std::string& out_doc) {
  sub->add_option(name, *input, input_doc)->required()->check(CLI::ExistingFile);
  sub->add_option("--out", *out_dir, out_doc);
}

inline void AddJobs(CLI::App* sub, int* jobs, const std::string& doc) {
  sub->add_option("--jobs", *jobs, doc)->check(CLI::Range(1, 1024));
}

}  // namespace wedgeshift
