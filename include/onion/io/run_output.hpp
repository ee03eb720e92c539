#pragma once
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "onion/core/units.hpp"

namespace onion {

// One named 1-D dataset to write, with its unit attributes (core/units.hpp, UnitOf).
struct Field {
  std::string name;
  std::span<const double> data;
  UnitOf unit;
};

// The datasets of one snapshot group ("gas", "dark").
using FieldGroup = std::pair<std::string, std::vector<Field>>;

// DIR/run.h5 (layout in design.md §3). While the run goes on it is an index over one file
// per snapshot (DIR/snapshots/NNNNNN.h5) that holds the history and shells itself; every file
// is written whole under a temporary name and renamed into place, so a process killed at any
// moment leaves a readable run.h5. The index is rewritten when that costs at most 1% of the
// time since its last rewrite, when the snapshots have doubled since, and on flush_history()
// and checkpoint_position(). finish() makes run.h5 self-contained and removes the parts.
// All strings are variable-length UTF-8. Failures throw std::runtime_error naming the file.
class RunOutput {
 public:
  // Creates DIR and its parents, creates or truncates DIR/run.h5, writes /config (the
  // resolved input as TOML text) and the root attributes onion_version and created (UTC,
  // ISO 8601).
  RunOutput(const std::filesystem::path& dir, const std::string& config_toml, std::string version);
  RunOutput(RunOutput&&) noexcept;
  RunOutput& operator=(RunOutput&&) noexcept;
  // Rewrites the index unless finish() was called; errors there are swallowed, so call
  // flush_history() or finish() first where they matter.
  ~RunOutput();

  // /snapshots/NNNNNN/<group>/<field>, NNNNNN counting from 000000, with attribute t and,
  // if given, z on the snapshot group.
  void write_snapshot(double t, std::optional<double> z, const std::vector<FieldGroup>& groups);

  // History columns, declared before the first row; each becomes the extendible dataset
  // /history/<name>. Declarations add columns in call order, which is the order of a row.
  void declare_history(const std::vector<std::pair<std::string, UnitOf>>& columns);
  // An integer code column (e.g. the timestep limiter), stored as int32 with the attribute
  // codes = "0:labels[0] 1:labels[1] ...". Its value in a row is the code as a double.
  // Throws std::logic_error (both declarations) once a row has been appended.
  void declare_history_code(const std::string& name, const std::vector<std::string>& labels);
  // One row, one value per declared column (else std::invalid_argument); on disk with the
  // next rewrite of the index.
  void append_history(std::span<const double> row);
  // Rewrites the index now: everything recorded so far is in run.h5.
  void flush_history();

  // /shells/<name> for each field, replacing what an earlier call wrote.
  void write_shells(const std::vector<Field>& fields);

  // The end of the run: run.h5 becomes one self-contained file (the snapshots copied into
  // it) and the parts are removed. Nothing may be written after it.
  void finish();

  [[nodiscard]] std::size_t snapshots_written() const;

  // Where the output stands, for a checkpoint: the index is rewritten first, so that
  // everything recorded so far is on disk.
  struct Position {
    std::size_t snapshots = 0;
    // History rows on disk: their sum counts (earlier versions kept one file per flush of
    // rows and listed each file's rows).
    std::vector<double> segment_rows;
  };
  Position checkpoint_position();
  // Reopens DIR for a run restarted from a checkpoint taken at `position`: keeps the
  // snapshots and history rows written up to it (from an index or a finished run.h5, of
  // this version or an earlier one), removes any written after it (by the run that was
  // killed) and rewrites the index. Throws InputError if something kept is missing or damaged.
  static RunOutput resume(const std::filesystem::path& dir, const std::string& config_toml,
                          std::string version, const Position& position);
  [[nodiscard]] std::filesystem::path file() const;  // DIR/run.h5

 private:
  RunOutput() = default;
  void declare_column(const std::string& name, const UnitOf& unit, const std::string& codes);
  void write_snapshot_file(const std::string& file, double t, std::optional<double> z,
                           const std::vector<FieldGroup>& groups) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace onion
