// The parts of run_study that its executors share (analysis/study.cpp runs threads,
// analysis/study_slurm.cpp a SLURM job array); not part of the API.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/study.hpp"

namespace aidrive::study_parts {

/// <logs>/<run>/outcome.yaml: how the run ended, written by whoever ran it.
std::string outcome_path(const Study& s, const std::string& run);
/// A hash of everything that decides a run's outcome (diagram path, group, figure,
/// overrides, metrics): an outcome counts only for the specification it was run for.
std::string fingerprint(const Study& s, const RunSpec& r, const StudyOptions& opt);
/// Written to a temporary file and renamed, so that no reader sees half of it.
void write_outcome(const std::string& path, const RunOutcome& o, const std::string& fingerprint);
/// The outcome, if the file exists, parses and was written for `fingerprint`.
std::optional<RunOutcome> read_outcome(const std::string& path, const std::string& fingerprint);
/// Runs `runs` as one SLURM job array and waits for it; returns its job id.
/// Throws StudyTasksFailed, StudyInterrupted, RuntimeError (sbatch failed).
std::string run_on_slurm(const Study& s, const std::vector<const RunSpec*>& runs,
                         const StudyOptions& opt);
/// A study file holding `runs` with every override folded into each run's `set`
/// list (the study's, the run's and opt's), which load_study reads back to the
/// same runs and metrics: what a SLURM task runs.
void write_study_file(const Study& s, const std::vector<const RunSpec*>& runs,
                      const StudyOptions& opt, const std::string& path);

}  // namespace aidrive::study_parts
