#pragma once
// The study's analysis files from its store: pareto.csv (the non-dominated rows of the
// objectives), sensitivity.csv (Morris μ*/σ or Sobol' S1/ST with intervals, per output),
// correlations.csv (Pearson and Spearman, inputs × outputs) and report.html: a
// self-contained page (inline SVG, no scripts or external files) with the scatter matrix,
// the Pareto plot, main-effect plots, sensitivity bars and the failed points with reasons.
#include <string>
#include <vector>

#include "io/file_set.h"
#include "studies/design.h"
#include "studies/study_spec.h"
#include "studies/study_store.h"

namespace wedgeshift {

// Stages the analysis files in `set` (io/file_set.h); returns their final paths.
std::vector<std::string> WriteStudyAnalysis(const StudySpec& spec, const StudyDesign& design,
                                            const StudyStore& store, FileSet* set);

// results.csv and the analysis files, published into `dir` as one set (a kill leaves the
// previous set or the new one, never a mixture; issue 21 §1). Returns their paths.
std::vector<std::string> PublishStudyExports(const StudySpec& spec, const StudyDesign& design,
                                             const StudyStore& store, const std::string& dir);

// `wedgeshift study-report DIR`: rebuilds results.csv and the analysis from DIR/results.sqlite
// alone (the study file's text is kept in the store). Throws InputError naming the file.
std::vector<std::string> RebuildStudyReport(const std::string& dir);

}  // namespace wedgeshift
