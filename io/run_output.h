#pragma once
// Writing a run folder: trajectory.csv, metrics.json, config.yaml (the resolved scenario, so a
// run can be repeated exactly). The events are listed in metrics.json. Folders are written
// all-or-nothing through AtomicDir (io/atomic_dir.h): a reader sees the previous complete
// folder or the new one, a second writer of the same folder is refused while the first runs.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "io/atomic_dir.h"
#include "io/csv_writer.h"
#include "core/sim/scenario.h"
#include "core/sim/simulate.h"

namespace wedgeshift {

// The files of a run folder: what an existing folder (written before AtomicDir) may hold and
// still be replaced.
const std::vector<std::string>& RunFolderFiles();

// metrics.json: the dotted metric keys nested into objects, plus scenario, error and events.
std::string MetricsJson(const SimulateOutcome& outcome);

// Streams one run into its folder: pass it as SimulateOptions::sink (with keep_rows = false),
// so trajectory.csv grows in the staging folder while the run goes and memory stays flat.
//   RunFolderWriter w(dir);                  // refuses a folder another run is writing
//   SimulateOutcome r = Simulate(sc, {false, &w});
//   w.Finish(sc, r);                         // metrics.json, config.yaml, publish
// Until Finish() the staging folder's metrics.json says the run is incomplete; if the writer
// is destroyed without Finish() (an exception), the folder at `dir` stays as it was.
class RunFolderWriter : public RowSink {
 public:
  explicit RunFolderWriter(const std::string& dir);  // throws InputError (AtomicDir)
  void Begin(const std::vector<std::string>& columns) override;
  void Row(const std::vector<double>& row) override;
  // Closes trajectory.csv, writes metrics.json and config.yaml and publishes the folder, also
  // for a failed run (partial results, metrics.json "completed": false). Throws InputError
  // when a file cannot be written; then nothing is published.
  void Finish(const Scenario& resolved, const SimulateOutcome& outcome);
  std::size_t rows() const { return csv_ ? csv_->rows() : 0; }
  const std::string& dir() const { return out_.dir(); }

 private:
  AtomicDir out_;
  std::unique_ptr<CsvWriter> csv_;
};

// Writes the run folder from the rows kept in the outcome (all-or-nothing, as above).
// Throws InputError when it cannot write.
void WriteRunFolder(const std::string& dir, const Scenario& resolved,
                    const SimulateOutcome& outcome);

}  // namespace wedgeshift
